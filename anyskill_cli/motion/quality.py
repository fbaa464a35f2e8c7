"""Quality metrics of a retargeted clip against its (normalised, scaled) source.

All metrics are plain functions of arrays so they can be tested on hand-built motions:
- max_penetration_m: deepest point of any body geometry below the floor.
- foot_skate_mps: mean horizontal speed of a foot while it is flagged as planted; the source's
  value uses the same frames and the source's ankle joints, scaled to the humanoid's size.
- segment_angle_error_deg: angle between each limb / spine segment of the result and the same
  segment of the source, both in their own heading frame (mean and p95 over frames x segments).
- keypoint_error_m: hands, feet and head relative to the root, against the source with its limb
  lengths scaled to the humanoid's (mean over frames x keypoints).
- body / joint speed: the largest frame-to-frame speed of any body (m/s) and any hinge (rad/s),
  beside the source's on the same frames; a discontinuity is a frame step where the result's body
  speed exceeds the source's by more than DISCONTINUITY_RATIO x source + DISCONTINUITY_MARGIN.
- still_balance: on frames standing still on both feet (both planted, centre of mass moving under
  STILL_COM_MPS), the share whose centre of mass lies more than BALANCE_TOLERANCE_M outside the
  soles' support polygon, and the largest such distance. A person cannot stand still there, so a
  controller cannot hold such a frame in physics (a clip whose feet were tilted or whose hips sat
  too far back falls backwards).
"""

from __future__ import annotations

import numpy as np

from anyskill_cli.geometry.rotations import axis_rotation, frame_from_axes, heading_angle, normalize
from anyskill_cli.humanoid import kinematics, spec
from anyskill_cli.motion import support

B = {name: i for i, name in enumerate(spec.BODY_NAMES)}
# (result start body, result end body, source start role, source end role)
SEGMENTS = [
    ("pelvis", "torso", "mid_hip", "torso"),
    ("torso", "head", "torso", "head"),
] + [
    (f"{s}_{a}", f"{s}_{b}", f"{s}_{a}", f"{s}_{b}")
    for s in ("left", "right")
    for a, b in (("upper_arm", "lower_arm"), ("lower_arm", "hand"), ("thigh", "shin"), ("shin", "foot"))
]
KEYPOINTS = ("head", "left_hand", "right_hand", "left_foot", "right_foot")
# Source role whose joint each body's origin follows (the pelvis origin is the mid-hip point).
BODY_ROLES = tuple("mid_hip" if n == "pelvis" else n for n in spec.BODY_NAMES)
# A step counts as a discontinuity when the result moves this much faster than the source there:
# retargeting rescales limbs (up to about 1.3x) and foot locking slows feet, so a result at 1.5x
# the source plus 1.5 m/s is not a rescaled copy of the source's motion any more.
DISCONTINUITY_RATIO = 1.5
DISCONTINUITY_MARGIN = 1.5  # m/s
STILL_COM_MPS = 0.2  # a centre of mass slower than this (horizontally) is standing still
BALANCE_TOLERANCE_M = 0.01
OFF_BALANCE_SHARE = 0.05  # a clip with more of its still frames off balance is listed in the report


def _heading_inv(frames: np.ndarray) -> np.ndarray:
    return axis_rotation("z", -heading_angle(frames))


def max_penetration(body_pos: np.ndarray, body_rot: np.ndarray) -> float:
    return float(max(0.0, -kinematics.lowest_points(body_pos, body_rot).min()))


def horizontal_speed(points: np.ndarray, fps: float) -> np.ndarray:
    return np.linalg.norm(np.gradient(points[..., :2], 1.0 / fps, axis=0), axis=-1)


def foot_skate(feet: np.ndarray, contacts: np.ndarray, fps: float) -> float:
    """Mean horizontal speed (m/s) of feet (T, 2, 3) over the frames flagged in contacts (T, 2)."""
    if len(feet) < 2 or not contacts.any():
        return 0.0
    speed = horizontal_speed(feet, fps)
    return float(speed[contacts].mean())


def step_speeds(points: np.ndarray, fps: float) -> np.ndarray:
    """Largest frame-to-frame speed (T-1,) over the points (T, n, 3), in units per second."""
    if len(points) < 2:
        return np.zeros(0)
    return np.linalg.norm(np.diff(points, axis=0), axis=-1).max(-1) * fps


def dof_step_speeds(dof: np.ndarray, fps: float) -> np.ndarray:
    """Largest frame-to-frame hinge speed (T-1,) in rad/s over the DoFs (T, n)."""
    if len(dof) < 2:
        return np.zeros(0)
    return np.abs(np.diff(dof, axis=0)).max(-1) * fps


def rotation_step_speeds(rot: np.ndarray, fps: float) -> np.ndarray:
    """Largest frame-to-frame rotation speed (T-1,) in rad/s over the rotations (T, n, 3, 3)."""
    if len(rot) < 2:
        return np.zeros(0)
    rel = np.einsum("tjki,tjkl->tjil", rot[:-1], rot[1:])
    cos = (np.trace(rel, axis1=-2, axis2=-1) - 1) / 2
    return np.arccos(np.clip(cos, -1, 1)).max(-1) * fps


def discontinuities(result_speed: np.ndarray, source_speed: np.ndarray) -> np.ndarray:
    """Indices of the steps where the result moves much faster than the source (see module doc)."""
    return np.flatnonzero(result_speed > DISCONTINUITY_RATIO * source_speed + DISCONTINUITY_MARGIN)


def source_body_points(points: dict[str, np.ndarray]) -> np.ndarray:
    """The source joints (T, 15, 3) that the 15 bodies' origins follow."""
    return np.stack([points[r] for r in BODY_ROLES], 1)


def source_frames(points: dict[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    pelvis = frame_from_axes(points["torso"] - points["mid_hip"], points["left_thigh"] - points["right_thigh"], "zy")
    torso = frame_from_axes(points["head"] - points["torso"], points["left_upper_arm"] - points["right_upper_arm"], "zy")
    return pelvis, torso


def segment_errors(body_pos: np.ndarray, body_rot: np.ndarray, points: dict[str, np.ndarray]) -> np.ndarray:
    """Angles (T, n_segments) in degrees between result and source segments, heading frames."""
    pelvis_src, _ = source_frames(points)
    h_res = _heading_inv(body_rot[:, 0])
    h_src = _heading_inv(pelvis_src)
    out = []
    for rb, re, sb, se in SEGMENTS:
        a = normalize(np.einsum("tij,tj->ti", h_res, body_pos[:, B[re]] - body_pos[:, B[rb]]))
        b = normalize(np.einsum("tij,tj->ti", h_src, points[se] - points[sb]))
        out.append(np.degrees(np.arccos(np.clip(np.sum(a * b, -1), -1, 1))))
    return np.stack(out, -1)


def scaled_source_keypoints(points: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Source keypoints relative to its root, rebuilt along the source's segment directions with the
    humanoid's segment lengths and attachment offsets (world orientation, root at the origin)."""
    pelvis, torso_f = source_frames(points)
    d = lambda a, b: normalize(points[b] - points[a])  # noqa: E731
    off = spec.OFFSETS
    torso = d("mid_hip", "torso") * off[B["torso"], 2]
    out = {"head": torso + d("torso", "head") * off[B["head"], 2]}
    for s in ("left", "right"):
        ua = torso + np.einsum("tij,j->ti", torso_f, off[B[f"{s}_upper_arm"]])
        la = ua + d(f"{s}_upper_arm", f"{s}_lower_arm") * -off[B[f"{s}_lower_arm"], 2]
        out[f"{s}_hand"] = la + d(f"{s}_lower_arm", f"{s}_hand") * -off[B[f"{s}_hand"], 2]
        th = np.einsum("tij,j->ti", pelvis, off[B[f"{s}_thigh"]])
        sh = th + d(f"{s}_thigh", f"{s}_shin") * -off[B[f"{s}_shin"], 2]
        out[f"{s}_foot"] = sh + d(f"{s}_shin", f"{s}_foot") * -off[B[f"{s}_foot"], 2]
    return out


def keypoint_errors(body_pos: np.ndarray, body_rot: np.ndarray, points: dict[str, np.ndarray]) -> np.ndarray:
    """Distances (T, 5) between result and scaled-source keypoints, relative to the root, heading frames."""
    pelvis_src, _ = source_frames(points)
    src = scaled_source_keypoints(points)
    h_res = _heading_inv(body_rot[:, 0])
    h_src = _heading_inv(pelvis_src)
    out = []
    for k in KEYPOINTS:
        a = np.einsum("tij,tj->ti", h_res, body_pos[:, B[k]] - body_pos[:, 0])
        b = np.einsum("tij,tj->ti", h_src, src[k])
        out.append(np.linalg.norm(a - b, axis=-1))
    return np.stack(out, -1)


def still_balance(body_pos: np.ndarray, body_rot: np.ndarray, contacts: np.ndarray, fps: float) -> dict:
    """Centre of mass against the support polygon on still double-support frames (see module doc)."""
    com = kinematics.centre_of_mass(body_pos, body_rot)
    speed = np.linalg.norm(np.gradient(com[:, :2], 1.0 / fps, axis=0), axis=-1) if len(com) > 1 else np.zeros(1)
    still = np.flatnonzero(contacts.all(axis=1) & (speed < STILL_COM_MPS))
    out = np.array([kinematics.distance_outside(com[t, :2], kinematics.support_polygon(body_pos[t], body_rot[t], spec.FOOT_IDS))
                    for t in still])
    outside = out > BALANCE_TOLERANCE_M
    return {"still_frames": int(len(still)),
            "com_outside_support_fraction": round(float(outside.mean()), 4) if len(still) else 0.0,
            "com_outside_support_max_m": round(float(out.max()), 4) if len(still) else 0.0}


def clip_report(ret, source_name: str, convention: str) -> dict:
    """The per-clip quality record written to report.json."""
    seg = segment_errors(ret.body_pos, ret.body_rot, ret.source_points)
    key = keypoint_errors(ret.body_pos, ret.body_rot, ret.source_points)
    feet = ret.body_pos[:, list(spec.FOOT_IDS)]
    src_feet = np.stack([ret.source_points["right_foot"], ret.source_points["left_foot"]], 1)
    return {
        "source": source_name,
        "convention": convention,
        "frames": int(len(ret.root_pos)),
        "scale": round(float(ret.scale), 6),
        "up_axis": ret.up_axis,
        "max_penetration_m": round(max_penetration(ret.body_pos, ret.body_rot), 5),
        "foot_skate_mps": round(foot_skate(feet, ret.contacts, ret.fps), 5),
        "source_foot_skate_mps": round(foot_skate(src_feet, ret.contacts, ret.fps), 5),
        "contact_fraction": [round(float(x), 3) for x in ret.contacts.mean(0)],
        "segment_angle_error_deg": {"mean": round(float(seg.mean()), 3), "p95": round(float(np.percentile(seg, 95)), 3), "max": round(float(seg.max()), 3)},
        "segment_angle_histogram_deg": np.histogram(seg, bins=np.arange(0, 181))[0].tolist(),
        "keypoint_error_m": {"mean": round(float(key.mean()), 4), "p95": round(float(np.percentile(key, 95)), 4)},
        "limit_clamps": int(ret.limit_clamps),
        "still_balance": still_balance(ret.body_pos, ret.body_rot, ret.contacts, ret.fps),
        **continuity_report(ret),
        **{k: v for k, v in ret.info.items()},
        "flight_frames": {"result": support.flight_frames(ret.body_pos), "source": support.flight_frames(source_body_points(ret.source_points))},
        "notes": ret.notes,
    }


def continuity_report(ret) -> dict:
    """Largest body and joint speeds beside the source's on the same frames, and discontinuities."""
    out_speed = step_speeds(ret.body_pos, ret.fps)
    src_speed = step_speeds(source_body_points(ret.source_points), ret.fps)
    jumps = discontinuities(out_speed, src_speed)
    rec = {
        "body_speed_max_mps": {"result": _r(out_speed), "source": _r(src_speed),
                               "source_at_result_max": _r(src_speed[out_speed.argmax()]) if len(out_speed) else 0.0},
        "joint_speed_max_rad_s": {"result": _r(dof_step_speeds(ret.dof_pos, ret.fps))},
        "discontinuities": {"frames": int(len(jumps)), "first": [int(t) for t in jumps[:10]],
                            "rule": f"result body speed > {DISCONTINUITY_RATIO} x source + {DISCONTINUITY_MARGIN} m/s"},
    }
    if ret.source_turn_speed is not None:
        rec["joint_speed_max_rad_s"]["source"] = _r(ret.source_turn_speed)
    return rec


def _r(x) -> float:
    x = np.asarray(x, dtype=np.float64)
    return round(float(x.max()), 3) if x.size else 0.0
