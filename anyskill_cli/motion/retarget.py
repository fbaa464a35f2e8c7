"""Retarget a source motion onto the 15-body humanoid (pure functions, no file I/O).

Method (improving on the poselib recipe, docs/method.md section 3):
1. Axes and scale from the data: up is the mean feet-to-head direction; scale is the ratio of the
   humanoid's leg length (hip-knee-ankle) to the source's, not a unit constant.
2. Target body frames are built from source joint *positions* (so limb and spine directions are
   reproduced exactly and any rest pose works, T-pose or not); what positions cannot give (the
   head's yaw, the foot's roll and the upper limbs' twist when straight) comes from the source
   joint rotations through a per-clip calibration: the constant offset between the source joint
   frame and the target frame, averaged over the frames where it is well defined (bent elbows and
   knees, feet planted flat).
3. Elbows and knees are single hinges: the bend plane fixes the twist of the upper limb
   (swing/twist), blended with the calibrated twist as the limb straightens.
4. Hinge angles are solved down the tree inside the joint ranges, choosing among solutions with
   temporal continuity (`joints.solve_local`).
5. Per-frame grounding, contact detection and foot locking (`contact.py`), then velocities; what
   supports the body (floor, flight, a support above the floor) comes from the source's heights
   (`support.py`).
Before all this, calibration frames at either end are dropped (`calibration.py`) and the frame
rate may be overridden; afterwards the timing is checked against gravity (`timing.py`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from anyskill_cli.errors import InputFileError
from anyskill_cli.geometry.rotations import (
    axis_rotation,
    frame_from_axes,
    heading_angle,
    minimal_rotation,
    normalize,
)
from anyskill_cli.humanoid import kinematics, spec
from anyskill_cli.motion import calibration, contact, quality, support, timing
from anyskill_cli.motion.conventions import JointMap
from anyskill_cli.motion.joints import solve_local
from anyskill_cli.motion.source import SourceMotion

THIGH_LEN = float(-spec.OFFSETS[spec.BODY_NAMES.index("right_shin"), 2])
SHIN_LEN = float(-spec.OFFSETS[spec.BODY_NAMES.index("right_foot"), 2])
TARGET_LEG = THIGH_LEN + SHIN_LEN
B = {name: i for i, name in enumerate(spec.BODY_NAMES)}


@dataclass
class RetargetOptions:
    fps: float = 30.0
    contact_height: float = 0.04  # m above the floor for a foot to count as planted
    contact_speed: float = 0.35  # m/s horizontal ankle speed below which a low foot is planted
    lock_blend_frames: int = 5  # frames over which foot-lock corrections fade in and out
    velocity_sigma: float = 2.0  # Gaussian smoothing of finite-difference velocities (frames)
    source_fps: float | None = None  # the source's true frame rate when its header is wrong
    raised_support: str = "floor"  # frames on a support above the floor: floor | keep | drop (support.py)


@dataclass
class Retargeted:
    """A retargeted clip plus the source quantities its quality is measured against."""

    fps: float
    root_pos: np.ndarray  # (T, 3)
    root_rot: np.ndarray  # (T, 3, 3)
    dof_pos: np.ndarray  # (T, 28)
    body_pos: np.ndarray  # (T, 15, 3)
    body_rot: np.ndarray  # (T, 15, 3, 3)
    contacts: np.ndarray  # (T, 2) bool, (right_foot, left_foot)
    limit_clamps: int
    source_points: dict[str, np.ndarray]  # normalised, scaled source joints per role (T, 3)
    scale: float
    up_axis: str
    notes: list[str] = field(default_factory=list)
    info: dict = field(default_factory=dict)  # calibration frames, support and flight (report.json)
    source_turn_speed: np.ndarray | None = None  # (T-1,) fastest source joint rotation, rad/s


def _leg_length(P: np.ndarray, jm: JointMap) -> float:
    j = jm.joints
    legs = [
        np.linalg.norm(P[:, j[f"{s}_thigh"]] - P[:, j[f"{s}_shin"]], axis=-1)
        + np.linalg.norm(P[:, j[f"{s}_shin"]] - P[:, j[f"{s}_foot"]], axis=-1)
        for s in ("left", "right")
    ]
    return float(np.median(np.concatenate(legs)))


def detect_calibration(src: SourceMotion, jm: JointMap) -> tuple[int, int]:
    """Leading and trailing calibration frames (`calibration.py`), from the clip's two ends only."""
    n = int(round(2 * calibration.WINDOW_S * src.fps))
    T = src.num_frames
    if T < 2 * n + 8:
        P, _ = src.global_transforms()
        ends = [P, P]
    else:
        ends = [src.trimmed(0, T - n).global_transforms()[0], src.trimmed(T - n, 0).global_transforms()[0]]
    leg = _leg_length(ends[0], jm)
    if leg <= 1e-6:
        return 0, 0
    roles = sorted(set(jm.joints.values()))
    start, _ = calibration.calibration_frames(ends[0][:, roles] * (TARGET_LEG / leg), src.fps)
    _, end = calibration.calibration_frames(ends[1][:, roles] * (TARGET_LEG / leg), src.fps)
    return start, end


def _up_axis(P: np.ndarray, jm: JointMap) -> tuple[np.ndarray, str]:
    j = jm.joints
    feet = 0.5 * (P[:, j["left_foot"]] + P[:, j["right_foot"]])
    v = (P[:, j["head"]] - feet).mean(0)
    k = int(np.argmax(np.abs(v)))
    sign = 1.0 if v[k] > 0 else -1.0
    up = np.zeros(3)
    up[k] = sign
    return up, ("+" if sign > 0 else "-") + "xyz"[k]


def _mean_rotation(ms: np.ndarray) -> np.ndarray:
    """Closest rotation to the mean of rotation matrices (n, 3, 3)."""
    u, _, vt = np.linalg.svd(ms.mean(0))
    r = u @ vt
    if np.linalg.det(r) < 0:
        u[:, -1] *= -1
        r = u @ vt
    return r


def _calibrated_frames(R_src: np.ndarray, F_ref: np.ndarray, use: np.ndarray) -> np.ndarray:
    """R_src @ O with O the average offset R_src^T F_ref over frames `use` (T,) bool."""
    if use.sum() < 1:
        use = np.ones(len(R_src), bool)
    O = _mean_rotation(np.swapaxes(R_src[use], -1, -2) @ F_ref[use])
    return R_src @ O


def _smoothstep(x: np.ndarray, a: float, b: float) -> np.ndarray:
    t = np.clip((x - a) / (b - a), 0, 1)
    return t * t * (3 - 2 * t)


def _limb(
    d_upper: np.ndarray, d_lower: np.ndarray, R_upper: np.ndarray, parent_frame: np.ndarray, is_knee: bool
) -> np.ndarray:
    """World frame of an upper limb (swing/twist).

    The hinge axis is the bend-plane normal when the limb is bent; as it straightens, the twist
    comes from the source upper-limb rotation through the calibrated hinge axis.
    """
    d_upper = normalize(d_upper)
    d_lower = normalize(d_lower)
    bend = np.arccos(np.clip(np.sum(d_upper * d_lower, -1), -1, 1))
    n = np.cross(d_upper, d_lower) if is_knee else np.cross(d_lower, d_upper)
    n = normalize(n)
    bent = bend > np.deg2rad(25)
    if bent.sum() >= 5:
        a_local = normalize((np.swapaxes(R_upper[bent], -1, -2) @ n[bent][..., None])[..., 0].sum(0))
        y_ref = R_upper @ a_local
    else:  # never bent: swing the parent's lateral axis from the hanging pose
        hang = parent_frame @ np.array([0.0, 0.0, -1.0])
        y_ref = (minimal_rotation(hang, d_upper) @ parent_frame)[..., :, 1]
    y_ref = normalize(y_ref - np.sum(y_ref * d_upper, -1, keepdims=True) * d_upper)
    w = _smoothstep(bend, np.deg2rad(8), np.deg2rad(25))
    w = np.where((np.sum(n * y_ref, -1) < 0) & (bend < np.deg2rad(45)), 0.0, w)
    y = w[:, None] * n + (1 - w[:, None]) * y_ref
    return frame_from_axes(-d_upper, y, "zy")


def retarget(src: SourceMotion, jm: JointMap, opts: RetargetOptions | None = None) -> Retargeted:
    """Retarget `src` (any fps; resampled here) with joint map `jm`."""
    opts = opts or RetargetOptions()
    if opts.raised_support not in support.MODES:
        raise ValueError(f"raised_support {opts.raised_support!r}: use one of {', '.join(support.MODES)}")
    notes = list(src.notes)
    if opts.source_fps is not None:
        if abs(opts.source_fps - src.fps) > 1e-6:
            notes.append(f"frame rate {opts.source_fps:g} fps overrides the file's {src.fps:g}")
        src = SourceMotion(src.path, src.format, src.names, src.parents, src.offsets, src.rotations,
                           src.translations, float(opts.source_fps), src.end_sites, src.unit_hint, src.notes)
    calib = detect_calibration(src, jm)
    if sum(calib):
        src = src.trimmed(*calib)
        notes.append(f"dropped calibration frames: {calib[0]} at the start, {calib[1]} at the end (source frames)")
    src = src.resampled(opts.fps)
    if src.num_frames < 2:
        raise InputFileError(src.path, "clip shorter than two frames at the target frame rate")
    P, R = src.global_transforms()
    j = jm.joints
    up, up_name = _up_axis(P, jm)
    A = minimal_rotation(up, np.array([0.0, 0.0, 1.0]))
    src_leg = _leg_length(P, jm)
    if src_leg <= 1e-6:
        raise InputFileError(src.path, "the skeleton's legs have zero length; check the joint map")
    s = TARGET_LEG / src_leg
    P = s * np.einsum("ij,tkj->tki", A, P)
    R = np.einsum("ij,tkjl->tkil", A, R)

    # Support from the source's heights: flight, and supports above the floor (`support.py`).
    sup_points = _support_points(src, jm, P, R, s)
    sup = support.analyse(sup_points, opts.fps)
    dropped = 0
    if opts.raised_support == "drop" and sup.raised.any():
        a, b = support.longest_unraised(sup.raised)
        if b - a < 2:
            raise InputFileError(src.path, "every frame stands on a support above the floor; use --raised-support floor or keep")
        dropped = src.num_frames - (b - a)
        src, P, R, sup_points = src.trimmed(a, src.num_frames - b), P[a:b], R[a:b], sup_points[a:b]
        sup = support.Support(sup.floor, sup.height[a:b], sup.flight[a:b], sup.raised[a:b])
        notes.append(f"dropped {dropped} frames standing on a support above the floor (kept frames {a}-{b - 1})")
    supported = ~sup.flight & (~sup.raised if opts.raised_support == "keep" else True)

    def pt(role: str) -> np.ndarray:
        return P[:, j[role]]

    # Facing: rotate about z so the pelvis faces +x at frame 0, and start at the origin.
    mid_hip = 0.5 * (pt("left_thigh") + pt("right_thigh"))
    pelvis = frame_from_axes(pt("torso") - mid_hip, pt("left_thigh") - pt("right_thigh"), "zy")
    yaw0 = heading_angle(pelvis[0])
    Z = axis_rotation("z", -yaw0)
    origin = np.array([mid_hip[0, 0], mid_hip[0, 1], 0.0])
    P = np.einsum("ij,tkj->tki", Z, P - origin)
    R = np.einsum("ij,tkjl->tkil", Z, R)
    mid_hip = 0.5 * (pt("left_thigh") + pt("right_thigh"))
    pelvis = frame_from_axes(pt("torso") - mid_hip, pt("left_thigh") - pt("right_thigh"), "zy")
    torso = frame_from_axes(pt("head") - pt("torso"), pt("left_upper_arm") - pt("right_upper_arm"), "zy")

    T = src.num_frames
    F = np.zeros((T, spec.NUM_BODIES, 3, 3))
    F[:, B["pelvis"]] = pelvis
    F[:, B["torso"]] = torso

    # Head: direction from its end site (or from the neck), yaw from the source head rotation.
    head_j = j["head"]
    end = src.end_sites.get(head_j)
    if end is not None and np.linalg.norm(end) > 1e-6:
        head_dir = s * np.einsum("tij,j->ti", R[:, head_j], end)
    else:
        head_dir = pt("head") - P[:, src.parents[head_j]]
    head_ref = frame_from_axes(head_dir, torso[:, :, 1], "zy")
    head_cal = _calibrated_frames(R[:, head_j], head_ref, np.ones(T, bool))
    F[:, B["head"]] = frame_from_axes(head_dir, head_cal[:, :, 1], "zy")

    hinge: dict[int, np.ndarray] = {}
    points = {"mid_hip": mid_hip}
    for role in ("torso", "head"):
        points[role] = pt(role)
    for side in ("left", "right"):
        up_, lo_, ha_ = (pt(f"{side}_{p}") for p in ("upper_arm", "lower_arm", "hand"))
        F[:, B[f"{side}_upper_arm"]] = _limb(lo_ - up_, ha_ - lo_, R[:, j[f"{side}_upper_arm"]], torso, is_knee=False)
        hinge[B[f"{side}_lower_arm"]] = ha_ - lo_
        th_, sh_, ft_ = (pt(f"{side}_{p}") for p in ("thigh", "shin", "foot"))
        F[:, B[f"{side}_thigh"]] = _limb(sh_ - th_, ft_ - sh_, R[:, j[f"{side}_thigh"]], pelvis, is_knee=True)
        hinge[B[f"{side}_shin"]] = ft_ - sh_
        F[:, B[f"{side}_foot"]] = _foot_frames(src, jm, side, P, R, s, pelvis, opts)
        for p in ("upper_arm", "lower_arm", "hand", "thigh", "shin", "foot"):
            points[f"{side}_{p}"] = pt(f"{side}_{p}")

    dof, actual, clamps = solve_local(F, hinge)
    root_rot = actual[:, 0]
    root_pos = mid_hip.copy()
    body_pos, body_rot = kinematics.forward(root_pos, root_rot, dof)

    # Grounding, contacts and foot locking.
    root_pos = contact.ground(root_pos, body_pos, body_rot, opts.fps, supported)
    body_pos, body_rot = kinematics.forward(root_pos, root_rot, dof)
    contacts = contact.detect_contacts(body_pos, body_rot, opts.fps, opts.contact_height, opts.contact_speed)
    dof, ik_clamps = contact.lock_feet(root_pos, root_rot, dof, contacts, opts.lock_blend_frames)
    clamps += ik_clamps
    body_pos, body_rot = kinematics.forward(root_pos, root_rot, dof)
    root_pos = contact.lift_out_of_floor(root_pos, body_pos, body_rot)
    body_pos, body_rot = kinematics.forward(root_pos, root_rot, dof)
    mapped = sorted({v for k, v in j.items() if k != "pelvis"})
    src_turn = quality.rotation_step_speeds(src.rotations[:, mapped], opts.fps)
    timing_info = timing.check(opts.fps, mid_hip[:, 2], sup, mid_hip[:, :2], sup_points)
    notes += timing_info["flags"]
    info = {"calibration_frames": list(calib), "raised_support_mode": opts.raised_support,
            "raised_dropped_frames": dropped, **sup.summary(), "timing": timing_info}
    return Retargeted(opts.fps, root_pos, root_rot, dof, body_pos, body_rot, contacts, clamps, points, s, up_name,
                      notes, info, src_turn)


def _support_points(src: SourceMotion, jm: JointMap, P: np.ndarray, R: np.ndarray, s: float) -> np.ndarray:
    """The mapped source joints plus the toes (T, n, 3): what the performer can stand on."""
    pts = [P[:, sorted(set(jm.joints.values()))]]
    for kind, j in jm.toes.values():
        if kind == "joint":
            pts.append(P[:, [j]])
        else:
            pts.append((P[:, j] + s * np.einsum("tij,j->ti", R[:, j], src.end_sites[j]))[:, None])
    return np.concatenate(pts, 1)


def _foot_frames(
    src: SourceMotion, jm: JointMap, side: str, P: np.ndarray, R: np.ndarray, s: float, pelvis: np.ndarray,
    opts: RetargetOptions,
) -> np.ndarray:
    """Foot frames: the source foot rotation with a calibrated offset that makes it flat when planted."""
    fj = jm.joints[f"{side}_foot"]
    ankle = P[:, fj]
    toe = jm.toes.get(side)
    if toe is not None and toe[0] == "joint":
        fwd = P[:, toe[1]] - ankle
    elif toe is not None:
        fwd = s * np.einsum("tij,j->ti", R[:, toe[1]], src.end_sites[toe[1]])
    else:
        fwd = pelvis[:, :, 0]
    if np.median(np.linalg.norm(fwd, axis=-1)) < 1e-6:
        fwd = pelvis[:, :, 0]
    flat = frame_from_axes(np.broadcast_to([0.0, 0.0, 1.0], fwd.shape), fwd, "zx")
    speed = np.linalg.norm(np.gradient(ankle[:, :2], 1.0 / opts.fps, axis=0), axis=-1)
    low = ankle[:, 2] < np.percentile(ankle[:, 2], 5) + 0.04
    planted = low & (speed < opts.contact_speed)
    if planted.sum() < 3:
        planted = low
    return _calibrated_frames(R[:, fj], flat, planted)
