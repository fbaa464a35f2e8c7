"""Poses as qpos rows: named canonical poses and a procedural sampler with physical filters.

A pose is MuJoCo qpos (35,): root position, root quaternion (w, x, y, z), 28 hinge angles in
`spec.DOF_NAMES` order. The sampler draws a mode per body part (arms, torso, legs/whole body)
around a prototype plus noise, or uniformly within the joint ranges for a share of parts, so every
caption label is common in the data while the poses between them are covered too. Each draw is
placed on the floor (lowest point at z = 0, or lifted for "in the air"), then kept only if it
balances (centre of mass over the support polygon, for poses on their feet) and its limbs do not
intersect (self-collision).
"""

from __future__ import annotations

import numpy as np

from anyskill_cli.geometry.rotations import matrix_to_quat, quat_to_matrix
from anyskill_cli.humanoid import kinematics, spec

D = {name: i for i, name in enumerate(spec.DOF_NAMES)}


def _rot(axis: str, deg: float | np.ndarray) -> np.ndarray:
    from anyskill_cli.geometry.rotations import axis_rotation

    return axis_rotation(axis, np.deg2rad(deg))


# Right-arm prototypes (shoulder x, y, z, elbow) in degrees; the left arm mirrors them.
ARM_MODES = {
    "down": (-8, 0, 0, -10),
    "overhead": (-172, 0, 0, -8),
    "forward": (0, -90, 0, -5),
    "side": (-90, 0, 0, -5),
    "hip": (-40, 10, 80, -115),
    "head": (-140, -30, -60, -140),
}
TORSO_MODES = {  # abdomen x, y, z
    "upright": (0, 0, 0),
    "lean_forward": (0, 32, 0),
    "bow": (0, 78, 0),
    "lean_back": (0, -32, 0),
    "lean_side": (32, 0, 0),
    "twisted": (0, 0, 42),
}
# Leg prototypes: (root pitch deg, right hip x, y, z, knee, left hip x, y, z, knee); ankles are
# solved afterwards so the soles lie flat where a foot is planted.
LEG_MODES = {
    "stand": (0, 0, 0, 0, 0, 0, 0, 0, 0),
    "apart": (0, -22, 0, 0, 0, 22, 0, 0, 0),
    "together": (0, 2.5, 0, 0, 0, -2.5, 0, 0, 0),
    "lunge": (0, 0, 30, 0, 45, 0, -80, 0, 100),
    "knee_up": (0, 0, -100, 0, 100, 0, 0, 0, 0),
    "kick": (0, 0, -75, 0, 3, 0, 0, 0, 0),
    "squat": (25, -12, -105, 0, 125, 12, -105, 0, 125),
    "crouch": (30, -8, -80, 0, 95, 8, -80, 0, 95),
    "kneel": (0, 0, 0, 0, 90, 0, 0, 0, 90),
    "kneel_one": (0, 0, -80, 0, 85, 0, 10, 0, 100),
    "sit": (-10, -10, -85, 0, 5, 10, -85, 0, 5),
    "lie_up": (-90, 0, 0, 0, 0, 0, 0, 0, 0),
    "lie_down": (90, 0, 0, 0, 0, 0, 0, 0, 0),
    "air": (0, 0, -30, 0, 60, 0, -30, 0, 60),
}
PLANTED = {"stand", "apart", "together", "lunge", "knee_up", "kick", "squat", "crouch"}
BOTH_FEET = {"stand", "apart", "together", "lunge", "squat", "crouch"}


def build(arms: tuple[str, str] | str = "down", torso: str = "upright", legs: str = "stand",
          yaw: float = 0.0, lift: float = 0.0) -> np.ndarray:
    """One canonical pose (35,) from mode names (no noise), placed on the floor facing `yaw` deg."""
    dof, pitch = _mode_dof(arms, torso, legs)
    return settle(dof, _rot("z", yaw) @ _rot("y", pitch), legs, lift)


def blend(t: float, arms: tuple[str, str] | str = "down", torso: str = "upright", legs: str = "stand") -> np.ndarray:
    """The pose a fraction `t` of the way (joint angles and root pitch, linearly) from standing
    with the arms down to the canonical pose of these modes, placed as its leg mode says (35,)."""
    dof0, pitch0 = _mode_dof("down", "upright", "stand")
    dof1, pitch1 = _mode_dof(arms, torso, legs)
    return settle((1 - t) * dof0 + t * dof1, _rot("y", (1 - t) * pitch0 + t * pitch1), legs)


def _mode_dof(arms: tuple[str, str] | str, torso: str, legs: str) -> tuple[np.ndarray, float]:
    """Joint angles (28,) of the modes, before settling, and the leg mode's root pitch (deg)."""
    dof = np.zeros(spec.NUM_DOFS)
    ra, la = (arms, arms) if isinstance(arms, str) else arms
    _set_arm(dof, "right", np.array(ARM_MODES[ra], float))
    _set_arm(dof, "left", np.array(ARM_MODES[la], float))
    dof[[D["abdomen_x"], D["abdomen_y"], D["abdomen_z"]]] = np.deg2rad(TORSO_MODES[torso])
    return dof, _set_legs(dof, np.array(LEG_MODES[legs], float))


def settle(dof: np.ndarray, root: np.ndarray, legs: str, lift: float = 0.0) -> np.ndarray:
    """Make a drawn pose stand the way its leg mode says, then place it: soles flat, both feet
    on the floor for two-footed modes (the longer leg's knee bends), and the whole body tilted
    about its support so the centre of mass moves over it (people lean over a standing leg)."""
    dof = np.clip(dof, spec.DOF_LOWER, spec.DOF_UPPER)
    planted = legs in PLANTED
    for attempt in range(4):
        if legs in BOTH_FEET:
            _plant_both(dof, root)
        _flatten_feet(dof, root, planted)
        if not planted or attempt == 3:
            break
        q = place(dof, root)
        tilt = _balance_tilt(*kinematics.forward(q[:3], root, dof))
        if tilt is None:
            break
        root = tilt @ root
    return place(np.clip(dof, spec.DOF_LOWER, spec.DOF_UPPER), root, lift)


def _foot_lows(dof: np.ndarray, root: np.ndarray) -> np.ndarray:
    """(..., 2) lowest points of the right and left foot, for dof (..., 28) under root rotation (3, 3)."""
    pos, rot = kinematics.forward(np.zeros(3), root, dof)
    return kinematics.lowest_points(pos, rot)[..., list(spec.FOOT_IDS)]


def _plant_both(dof: np.ndarray, root: np.ndarray) -> None:
    """Bend the knee of the longer leg until both soles are at one height (a coarse then a fine
    grid of knee angles, each evaluated in one batched kinematics call)."""
    lows = _foot_lows(dof, root)
    if abs(lows[0] - lows[1]) < 0.005:
        return
    side = int(np.argmin(lows))
    k = D[("right_knee_y", "left_knee_y")[side]]
    lo, hi = dof[k], min(dof[k] + np.deg2rad(90), spec.DOF_UPPER[k])
    for width in (None, np.deg2rad(2.5)):
        grid = np.linspace(lo, hi, 37) if width is None else np.clip(dof[k] + np.linspace(-width, width, 26), lo, hi)
        cand = np.repeat(dof[None], len(grid), axis=0)
        cand[:, k] = grid
        _flatten_feet(cand, root, True)
        low = _foot_lows(cand, root)
        best = int(np.argmin(np.abs(low[:, 0] - low[:, 1])))
        dof[:] = cand[best]


def _balance_tilt(pos: np.ndarray, rot: np.ndarray) -> np.ndarray | None:
    """World rotation that puts the centre of mass over the centre of the planted feet, or None
    when it is already inside the support polygon."""
    if balanced(pos[None], rot[None], margin=0.03)[0]:
        return None
    com = centre_of_mass(pos[None], rot[None])[0]
    lows = kinematics.lowest_points(pos, rot)
    feet = [f for f in spec.FOOT_IDS if lows[f] < 0.02]
    if not feet:
        return None
    support = np.mean([kinematics.foot_corners(pos, rot, f).mean(axis=0) for f in feet], axis=0)
    d = com[:2] - support[:2]
    if np.linalg.norm(d) < 0.02:
        return None
    h = max(com[2], 0.2)
    axis = np.array([d[1], -d[0], 0.0]) / np.linalg.norm(d)  # tipping the top towards -d
    angle = np.arctan2(np.linalg.norm(d), h)
    from anyskill_cli.geometry.rotations import axis_angle_to_quat

    return quat_to_matrix(axis_angle_to_quat(axis, np.array(angle)))


def _set_arm(dof: np.ndarray, side: str, v: np.ndarray) -> None:
    sx, sy, sz, el = v
    if side == "left":  # mirror across the body's sagittal plane: x and z rotations flip sign
        sx, sz = -sx, -sz
    dof[[D[f"{side}_shoulder_x"], D[f"{side}_shoulder_y"], D[f"{side}_shoulder_z"], D[f"{side}_elbow_y"]]] = np.deg2rad([sx, sy, sz, el])


def _set_legs(dof: np.ndarray, v: np.ndarray) -> float:
    pitch, *rest = v
    for k, side in enumerate(("right", "left")):
        hx, hy, hz, kn = rest[4 * k: 4 * k + 4]
        dof[[D[f"{side}_hip_x"], D[f"{side}_hip_y"], D[f"{side}_hip_z"], D[f"{side}_knee_y"]]] = np.deg2rad([hx, hy, hz, kn])
    return float(pitch)


def _flatten_feet(dof: np.ndarray, root: np.ndarray, planted: bool) -> None:
    """Set the ankles of dof (..., 28) in place so each sole is parallel to the floor (as far as
    the ankle's range allows; past it the foot stays on its toes or heel)."""
    if not planted:
        return
    from anyskill_cli.geometry.rotations import matrix_to_euler_xyz

    _, rot = kinematics.forward(np.zeros(3), root, dof)
    for side, foot in (("right", spec.FOOT_IDS[0]), ("left", spec.FOOT_IDS[1])):
        shin = rot[..., spec.PARENTS[foot], :, :]
        # The foot rotation wanted is yaw-only (sole flat); local = shin^T @ wanted, as x-y-z Euler angles.
        yaw = np.arctan2(shin[..., 1, 0], shin[..., 0, 0])
        c, s_ = np.cos(yaw), np.sin(yaw)
        want = np.zeros(yaw.shape + (3, 3))
        want[..., 0, 0], want[..., 0, 1], want[..., 1, 0], want[..., 1, 1], want[..., 2, 2] = c, -s_, s_, c, 1.0
        local = np.swapaxes(shin, -1, -2) @ want
        angles, _ = matrix_to_euler_xyz(local)
        idx = [D[f"{side}_ankle_x"], D[f"{side}_ankle_y"], D[f"{side}_ankle_z"]]
        dof[..., idx] = np.clip(angles, spec.DOF_LOWER[idx], spec.DOF_UPPER[idx])


def place(dof: np.ndarray, root_rot: np.ndarray, lift: float = 0.0) -> np.ndarray:
    """qpos (35,) with the root put so the lowest point of the body is `lift` above the floor."""
    pos, rot = kinematics.forward(np.zeros(3), root_rot, dof)
    low = kinematics.lowest_points(pos, rot).min()
    q = np.zeros(35)
    q[2] = lift - low
    q[3:7] = matrix_to_quat(root_rot)
    q[7:] = dof
    return q


# ----------------------------------------------------------------------------- physical filters

def _segments() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Every geom as a segment (body, end a, end b, radius) in its body frame; a foot box as a
    capsule along its length."""
    body, a, b, r = [], [], [], []
    for i, bd in enumerate(spec.BODIES):
        for g in bd.geoms:
            if g.kind == "sphere":
                p = np.array(g.pos)
                body.append(i), a.append(p), b.append(p), r.append(g.size[0])
            elif g.kind == "capsule":
                body.append(i), a.append(np.array(g.fromto[:3])), b.append(np.array(g.fromto[3:])), r.append(g.size[0])
            else:
                c, h = np.array(g.pos), np.array(g.size)
                body.append(i), a.append(c - [h[0] - h[2], 0, 0]), b.append(c + [h[0] - h[2], 0, 0]), r.append(h[2] + 0.01)
    return np.array(body), np.array(a), np.array(b), np.array(r)


_SEG_BODY, _SEG_A, _SEG_B, _SEG_R = _segments()


def _pairs() -> np.ndarray:
    """Geom pairs that may not touch: different bodies that are neither parent and child nor
    siblings on the torso or pelvis (shoulders and hips sit against their neighbours by design)."""
    near = {(i, int(spec.PARENTS[i])) for i in range(1, spec.NUM_BODIES)}
    near |= {(3, 6), (9, 12), (0, 3), (0, 6), (2, 3), (2, 6), (1, 9), (1, 12)}
    near |= {(b, a) for a, b in near}
    out = [(i, j) for i in range(len(_SEG_BODY)) for j in range(i + 1, len(_SEG_BODY))
           if _SEG_BODY[i] != _SEG_BODY[j] and (int(_SEG_BODY[i]), int(_SEG_BODY[j])) not in near]
    return np.array(out)


_PAIRS = _pairs()
_T = np.linspace(0.0, 1.0, 6)


def self_collision(body_pos: np.ndarray, body_rot: np.ndarray, slack: float = 0.01) -> np.ndarray:
    """(N,) bool: some pair of non-adjacent geoms overlaps by more than `slack` metres
    (segments sampled at 6 points each; the error is a few millimetres at these lengths)."""
    a = body_pos[:, _SEG_BODY] + np.einsum("nsij,sj->nsi", body_rot[:, _SEG_BODY], _SEG_A)
    b = body_pos[:, _SEG_BODY] + np.einsum("nsij,sj->nsi", body_rot[:, _SEG_BODY], _SEG_B)
    pts = a[:, :, None] + (b - a)[:, :, None] * _T[None, None, :, None]  # (N, S, 6, 3)
    p, q = pts[:, _PAIRS[:, 0]], pts[:, _PAIRS[:, 1]]  # (N, P, 6, 3)
    d = np.linalg.norm(p[:, :, :, None] - q[:, :, None, :], axis=-1).min(axis=(2, 3))
    return (d < _SEG_R[_PAIRS[:, 0]] + _SEG_R[_PAIRS[:, 1]] - slack).any(axis=1)


def centre_of_mass(body_pos: np.ndarray, body_rot: np.ndarray) -> np.ndarray:
    """(N, 3) whole-body centre of mass, each body's mass at the centre of its geoms."""
    centre = np.array([np.mean([(np.array(g.fromto[:3]) + g.fromto[3:]) / 2 if g.fromto else np.array(g.pos)
                                for g in b.geoms], axis=0) for b in spec.BODIES])
    mass = np.array([b.mass for b in spec.BODIES])
    c = body_pos + np.einsum("nbij,bj->nbi", body_rot, centre)
    return np.einsum("nbi,b->ni", c, mass) / mass.sum()


def balanced(body_pos: np.ndarray, body_rot: np.ndarray, margin: float = 0.02) -> np.ndarray:
    """(N,) bool: the centre of mass projects inside the support polygon (the hull of geometry
    points within 2 cm of the floor), shrunk by `margin`."""
    from anyskill_cli.humanoid.kinematics import GEOM_POINTS

    com = centre_of_mass(body_pos, body_rot)[:, :2]
    pts = []
    for body, local, radius in GEOM_POINTS:
        p = body_pos[:, body, None] + np.einsum("nij,kj->nki", body_rot[:, body], local)
        p[..., 2] -= radius
        pts.append(p)
    pts = np.concatenate(pts, axis=1)  # (N, K, 3)
    out = np.zeros(len(com), dtype=bool)
    for n in range(len(com)):
        support = pts[n, pts[n, :, 2] < 0.02, :2]
        out[n] = len(support) >= 3 and _inside_hull(com[n], support, margin)
    return out


def _inside_hull(p: np.ndarray, pts: np.ndarray, margin: float) -> bool:
    """Whether p lies inside the convex hull of pts (2-D), at least `margin` from its edges."""
    hull = _hull(pts)
    if len(hull) < 3:
        return False
    for i in range(len(hull)):
        a, b = hull[i], hull[(i + 1) % len(hull)]
        e = b - a
        n = np.array([-e[1], e[0]]) / max(np.linalg.norm(e), 1e-9)  # inward normal (counter-clockwise hull)
        if np.dot(p - a, n) < margin:
            return False
    return True


def _hull(pts: np.ndarray) -> np.ndarray:
    """Counter-clockwise convex hull (monotone chain)."""
    pts = np.unique(np.round(pts, 6), axis=0)
    if len(pts) < 3:
        return pts
    cross = lambda o, a, b: (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])  # noqa: E731
    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in pts[::-1]:
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1])


# ----------------------------------------------------------------------------- the sampler

# Mode weights: labels whose rules are narrow (lunge, feet together, hands on hips) get more draws.
ARM_WEIGHTS = {"down": 1.5, "overhead": 1.0, "forward": 1.0, "side": 1.0, "hip": 1.5, "head": 1.0}
LEG_WEIGHTS = {"stand": 3, "apart": 2, "together": 2.5, "lunge": 2.5, "knee_up": 1.5, "kick": 1.5, "squat": 2.5,
               "crouch": 1.5, "kneel": 1, "kneel_one": 1, "sit": 1.5, "lie_up": 1.5, "lie_down": 1.5, "air": 1.5}


def sample_pose(rng: np.random.Generator, noise_deg: float = 12.0, uniform_share: float = 0.15,
                max_tries: int = 50) -> np.ndarray:
    """One procedural pose (35,) that passes the filters (balance only for planted modes)."""
    names = list(LEG_WEIGHTS)
    w = np.array([LEG_WEIGHTS[n] for n in names])
    for _ in range(max_tries):
        legs = names[rng.choice(len(names), p=w / w.sum())]
        q = _draw(rng, legs, noise_deg, uniform_share)
        pos, rot = kinematics.forward(q[:3], quat_to_matrix(q[3:7]), q[7:])
        if self_collision(pos[None], rot[None])[0]:
            continue
        if legs in PLANTED and not balanced(pos[None], rot[None])[0]:
            continue
        return q
    return build()  # practically unreachable: the standing prototype passes both filters


def _draw(rng: np.random.Generator, legs: str, noise: float, uniform_share: float) -> np.ndarray:
    dof = np.zeros(spec.NUM_DOFS)
    arm_names = list(ARM_MODES)
    aw = np.array([ARM_WEIGHTS[a] for a in arm_names]) / sum(ARM_WEIGHTS.values())
    ra = arm_names[rng.choice(len(arm_names), p=aw)]
    la = ra if rng.random() < 0.6 else arm_names[rng.choice(len(arm_names), p=aw)]
    for side, mode in (("right", ra), ("left", la)):
        _set_arm(dof, side, np.array(ARM_MODES[mode], float) + rng.normal(0, noise, 4))
    if legs in ("lie_up", "lie_down", "sit"):
        torso = "upright"
    else:
        torso = list(TORSO_MODES)[rng.integers(len(TORSO_MODES))]
    t = np.array(TORSO_MODES[torso], float) * rng.uniform(0.7, 1.25)
    if torso in ("lean_side", "twisted") and rng.random() < 0.5:
        t = -t
    dof[[D["abdomen_x"], D["abdomen_y"], D["abdomen_z"]]] = np.deg2rad(t + rng.normal(0, noise / 2, 3))
    dof[[D["neck_x"], D["neck_y"], D["neck_z"]]] = np.deg2rad(rng.normal(0, 10, 3))
    v = np.array(LEG_MODES[legs], float)
    if legs in ("knee_up", "kick", "lunge", "kneel_one") and rng.random() < 0.5:
        v = np.concatenate([v[:1], v[5:], v[1:5]]) * np.array([1, -1, 1, -1, 1, -1, 1, -1, 1])  # mirror
    jitter = rng.normal(0, noise / 1.5, 8)
    if legs == "together":  # the rule allows 13 cm between the ankles: keep the hips nearly closed
        jitter[[0, 4]] *= 0.15
    pitch = _set_legs(dof, v + np.concatenate([[0], jitter]))
    # A share of body parts drawn uniformly within the joint ranges keeps odd poses in the data.
    for prefixes in (("right_shoulder", "right_elbow"), ("left_shoulder", "left_elbow"), ("abdomen",)):
        if rng.random() < uniform_share:
            idx = [i for i, n in enumerate(spec.DOF_NAMES) if n.startswith(prefixes)]
            dof[idx] = rng.uniform(spec.DOF_LOWER[idx], spec.DOF_UPPER[idx])
    root = _rot("z", rng.uniform(-180, 180)) @ _rot("y", pitch + rng.normal(0, 4)) @ _rot("x", rng.normal(0, 3))
    lift = rng.uniform(0.12, 0.5) if legs == "air" else 0.0
    return settle(dof, root, legs, lift)
