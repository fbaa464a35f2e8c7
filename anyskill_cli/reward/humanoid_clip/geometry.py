"""Pose measurements the captioner reads: heights, tilts and limb positions in body frames.

All functions are batched over frames: body positions (N, 15, 3) and rotations (N, 15, 3, 3) in
the world frame (z up, floor at z = 0), body order of `humanoid.spec`. Distances in metres,
angles in degrees.
"""

from __future__ import annotations

import numpy as np

from anyskill_cli.humanoid import kinematics, spec

B = {name: i for i, name in enumerate(spec.BODY_NAMES)}
HEAD_CENTER = np.array(spec.BODIES[B["head"]].geoms[0].pos)  # head sphere centre in the head frame
HEAD_RADIUS = spec.BODIES[B["head"]].geoms[0].size[0]
ARMS = {"right": (B["right_upper_arm"], B["right_lower_arm"], B["right_hand"], -1.0),
        "left": (B["left_upper_arm"], B["left_lower_arm"], B["left_hand"], 1.0)}
LEGS = {"right": (B["right_thigh"], B["right_shin"], B["right_foot"]),
        "left": (B["left_thigh"], B["left_shin"], B["left_foot"])}


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.maximum(np.linalg.norm(v, axis=-1, keepdims=True), 1e-9)


def _angle(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Angle in degrees between vectors a and b (..., 3)."""
    c = np.sum(_unit(a) * _unit(b), axis=-1)
    return np.degrees(np.arccos(np.clip(c, -1.0, 1.0)))


def heading_frame(pelvis_rot: np.ndarray, torso_rot: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Horizontal forward and left unit vectors (N, 3) of the body: the pelvis's x axis projected on
    the floor, or the torso's when the pelvis points straight up or down."""
    f = pelvis_rot[..., :, 0].copy()
    f[..., 2] = 0.0
    weak = np.linalg.norm(f, axis=-1) < 0.2
    alt = -torso_rot[..., :, 2].copy()  # lying: the spine direction stands in for "forward"
    alt[..., 2] = 0.0
    f = np.where(weak[..., None], alt, f)
    f = _unit(f)
    left = np.cross(np.array([0.0, 0.0, 1.0]), f)
    return f, left


def measure(body_pos: np.ndarray, body_rot: np.ndarray) -> dict[str, np.ndarray]:
    """Per-frame measurements (each (N,) or (N, k)) used by the caption rules."""
    pos = np.asarray(body_pos, dtype=np.float64).reshape(-1, spec.NUM_BODIES, 3)
    rot = np.asarray(body_rot, dtype=np.float64).reshape(-1, spec.NUM_BODIES, 3, 3)
    low = kinematics.lowest_points(pos, rot)
    torso = rot[:, B["torso"]]
    up = torso[:, :, 2]
    fwd, left = heading_frame(rot[:, B["pelvis"]], torso)
    head_c = pos[:, B["head"]] + np.einsum("nij,j->ni", rot[:, B["head"]], HEAD_CENTER)
    rel = np.einsum("nji,nj->ni", rot[:, B["pelvis"]], torso[:, :, 0])  # torso forward in the pelvis frame
    m: dict[str, np.ndarray] = {
        "ground": low.min(axis=1),
        "pelvis_z": pos[:, B["pelvis"], 2],
        "pelvis_low": low[:, B["pelvis"]],
        "head_z": head_c[:, 2],
        "tilt": np.degrees(np.arccos(np.clip(up[:, 2], -1.0, 1.0))),
        "lean_fwd": np.sum(up * fwd, axis=1),
        "lean_side": np.sum(up * left, axis=1),
        "chest_up": torso[:, 2, 0],  # z of the torso's forward axis: +1 face up, -1 face down
        "twist": np.degrees(np.arctan2(rel[:, 1], rel[:, 0])),
    }
    t_origin = pos[:, B["torso"]]
    to_torso = lambda p: np.einsum("nji,nj->ni", torso, p - t_origin)  # noqa: E731 world -> torso frame
    head_t = to_torso(head_c)
    for side, (upper, lower, hand, sign) in ARMS.items():
        h = to_torso(pos[:, hand])
        s = to_torso(pos[:, upper])
        e = to_torso(pos[:, lower])
        m[f"{side}_hand_over_head"] = h[:, 2] - head_t[:, 2]  # along the spine, above the head centre
        m[f"{side}_hand_fwd"] = h[:, 0] - s[:, 0]
        m[f"{side}_hand_out"] = sign * (h[:, 1] - s[:, 1])
        m[f"{side}_hand_rise"] = h[:, 2] - s[:, 2]
        m[f"{side}_hand_t"] = h
        m[f"{side}_elbow_out"] = sign * e[:, 1] - sign * h[:, 1]
        m[f"{side}_elbow_bend"] = _angle(pos[:, lower] - pos[:, upper], pos[:, hand] - pos[:, lower])
        m[f"{side}_hand_head"] = np.linalg.norm(pos[:, hand] - head_c, axis=1)
    for side, (thigh, shin, foot) in LEGS.items():
        m[f"{side}_foot_low"] = low[:, foot]
        m[f"{side}_knee_z"] = pos[:, shin, 2]
        m[f"{side}_knee_bend"] = _angle(pos[:, shin] - pos[:, thigh], pos[:, foot] - pos[:, shin])
        d = pos[:, foot] - pos[:, thigh]
        m[f"{side}_foot_reach"] = np.hypot(d[:, 0], d[:, 1])
        m[f"{side}_ankle"] = pos[:, foot]
    gap = m["left_ankle"] - m["right_ankle"]
    m["feet_gap"] = np.hypot(gap[:, 0], gap[:, 1])
    m["feet_gap_fwd"] = np.abs(np.sum(gap * fwd, axis=1))
    m["feet_gap_side"] = np.abs(np.sum(gap * left, axis=1))
    # Which foot is in front (+1 left, -1 right), for the lunge's front knee.
    m["left_in_front"] = np.sign(np.sum(gap * fwd, axis=1))
    return m


def qpos_bodies(qpos: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """World body positions (N, 15, 3) and rotations (N, 15, 3, 3) of MuJoCo qpos rows (N, 35)."""
    from anyskill_cli.geometry.rotations import quat_to_matrix

    q = np.asarray(qpos, dtype=np.float64).reshape(-1, 35)
    return kinematics.forward(q[:, :3], quat_to_matrix(q[:, 3:7]), q[:, 7:])


# What each caption family's wording is about, as points whose distance between two poses says
# how alike the poses are in that family (metres): the elbows and hands in the torso frame (arms),
# the knees and feet relative to the pelvis in the heading frame (legs), the head and shoulders
# relative to the pelvis in the heading frame (torso: leaning, bowing, twisting), and the pelvis
# and head heights with the chest's facing (whole body: standing, crouching, lying, in the air).
POSE_POINTS = {
    "arms": ("right_lower_arm", "right_hand", "left_lower_arm", "left_hand"),
    "legs": ("right_shin", "right_foot", "left_shin", "left_foot"),
    "torso": ("head", "right_upper_arm", "left_upper_arm"),
}


def _mirrored(name: str) -> str:
    side, _, part = name.partition("_")
    return {"right": "left_", "left": "right_"}[side] + part if side in ("right", "left") else name


def pose_descriptors(qpos: np.ndarray) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
    """Per caption family, (N, P, 3) points of each pose and of its mirror image (left and right
    swapped; captions name no side), for comparing poses the way a caption describes them."""
    pos, rot = qpos_bodies(qpos)
    torso = rot[:, B["torso"]]
    fwd, left = heading_frame(rot[:, B["pelvis"]], torso)
    heading = np.stack([fwd, left, np.broadcast_to([0.0, 0.0, 1.0], fwd.shape)], axis=2)  # columns: axes
    frames = {"arms": (torso, pos[:, B["torso"]]), "legs": (heading, pos[:, B["pelvis"]]),
              "torso": (heading, pos[:, B["pelvis"]])}
    out, mirror = {}, {}
    for fam, names in POSE_POINTS.items():
        axes, origin = frames[fam]
        local = lambda ns: np.einsum("nji,nkj->nki", axes, pos[:, [B[n] for n in ns]] - origin[:, None])  # noqa: E731
        out[fam] = local(names)
        swapped = local([_mirrored(n) for n in names])
        swapped[..., 1] *= -1.0
        mirror[fam] = swapped
    head_z = pos[:, B["head"], 2] + np.einsum("nj,j->n", rot[:, B["head"], 2], HEAD_CENTER)
    whole = np.stack([pos[:, B["pelvis"], 2], head_z, 0.3 * torso[:, 2, 0]], axis=1)[:, None, :]
    out["whole"] = mirror["whole"] = whole
    return out, mirror


def pose_distance(a: dict[str, np.ndarray], b: dict[str, np.ndarray], b_mirror: dict[str, np.ndarray],
                  family: str) -> np.ndarray:
    """(Na, Nb) root-mean-square distance (m) between the family's points of poses a and b, the
    nearer of b and its mirror image."""
    def rms(x, y):
        return np.sqrt(((x[:, None] - y[None]) ** 2).sum(-1).mean(-1))

    return np.minimum(rms(a[family], b[family]), rms(a[family], b_mirror[family]))
