"""Physics, motion-quality and CLIP_S metrics as pure numpy functions (docs/method.md section 8).

One trajectory is a recorded state sequence at `fps` frames per second:
    body_pos  (T, 15, 3)     world body positions, z up, metres (`humanoid.spec.BODY_NAMES` order)
    body_rot  (T, 15, 3, 3)  world body rotations
    dof_pos   (T, 28)        hinge angles, radians (`humanoid.spec.DOF_NAMES` order)
    torques   (T, 28)        applied joint torques, N m (rollouts only)
    fallen    (T,) bool      the env's fall rule per frame (`fallen_frames` for recorded states)
Rollouts and plain motion files (`clip_motion_metrics`) go through the same `motion_metrics`, so
reference clips and other methods' motions sit in the same table as policies.

Metrics that are undefined for a trajectory (jerk of fewer than four frames, skating without any
contact) are NaN; `motion_metrics` writes them as None so the JSON stays standard.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from anyskill_cli.eval import collision
from anyskill_cli.humanoid import kinematics, spec

CONTACT_HEIGHT = 0.02  # m: a foot whose lowest point is this close to the floor is in contact
LIMIT_MARGIN = math.radians(2.0)  # a DoF this close to an end of its range counts as a hit
SELF_PENETRATION_TOLERANCE = 0.01  # m: shallower overlaps are contact, not penetration


# ---------------------------------------------------------------- physics and motion quality

def fall_rate(fallen: np.ndarray) -> float:
    """Share of episodes that fell: `fallen` (E, T) or (T,) per-frame flags; any flagged frame is a fall."""
    f = np.asarray(fallen, dtype=bool)
    if f.ndim == 1:
        f = f[None]
    return float(f.any(axis=-1).mean()) if f.size else math.nan


def fallen_frames(body_pos: np.ndarray, body_rot: np.ndarray) -> np.ndarray:
    """(T,) bool: the env's termination rule (`envs.base.fallen`, default `EnvConfig`) per frame,
    so a motion file is judged exactly as a rollout is."""
    from anyskill_cli.envs import base
    from anyskill_cli.envs.config import EnvConfig
    from anyskill_cli.envs.observations import BodyState

    cfg = EnvConfig()
    # only positions and rotations are read by the rule; the other fields stay unset
    state = BodyState(np.asarray(body_pos, np.float64), np.asarray(body_rot, np.float64), *([None] * 5))
    return base.fallen(state, base.termination_heights(cfg), cfg.contact_tolerance)


def foot_contacts(body_pos: np.ndarray, body_rot: np.ndarray, height: float = CONTACT_HEIGHT) -> np.ndarray:
    """(T, 2) bool, right then left foot: the foot's lowest point is within `height` of the floor."""
    low = kinematics.lowest_points(body_pos, body_rot)
    return low[:, list(spec.FOOT_IDS)] < height


def foot_skating(body_pos: np.ndarray, body_rot: np.ndarray, fps: float, height: float = CONTACT_HEIGHT) -> float:
    """Mean horizontal speed (m/s) of the feet over the frames each is in contact (`foot_contacts`).

    The speed is that of the sole's centre (the foot box centre), by central differences; a planted
    foot should not move, so any speed here is sliding. NaN when no foot touches the floor.
    """
    if len(body_pos) < 2:
        return math.nan
    contact = foot_contacts(body_pos, body_rot, height)
    if not contact.any():
        return math.nan
    centres = np.stack([kinematics.foot_corners(body_pos, body_rot, f).mean(-2) for f in spec.FOOT_IDS], 1)
    speed = np.linalg.norm(np.gradient(centres[..., :2], 1.0 / fps, axis=0), axis=-1)  # (T, 2)
    return float(speed[contact].mean())


def ground_penetration(body_pos: np.ndarray, body_rot: np.ndarray) -> np.ndarray:
    """(T,) depth in metres of the lowest geometry point below the floor (0 when above it)."""
    return np.maximum(0.0, -kinematics.lowest_points(body_pos, body_rot).min(-1))


def self_penetration(body_pos: np.ndarray, body_rot: np.ndarray) -> np.ndarray:
    """(T,) deepest overlap in metres between collision shapes of non-adjacent bodies (`collision`)."""
    depth = collision.pair_depths(body_pos, body_rot)
    return depth.max(-1) if depth.shape[-1] else np.zeros(depth.shape[:-1])


def joint_limit_hits(dof_pos: np.ndarray, margin: float = LIMIT_MARGIN) -> float:
    """Share of frames in which some DoF is within `margin` radians of (or beyond) an end of its range.

    Range ends at the rest angle 0 (the straight knee and elbow stops) count only when passed by
    more than `margin`: standing straight would otherwise be a hit in every frame.
    """
    d = np.asarray(dof_pos)
    lower, upper = spec.DOF_LOWER + margin, spec.DOF_UPPER - margin
    hit = ((d <= lower) & (lower < 0)) | ((d >= upper) & (upper > 0))
    hit |= (d < spec.DOF_LOWER - margin) | (d > spec.DOF_UPPER + margin)
    return float(hit.any(-1).mean()) if len(d) else math.nan


def mean_jerk(body_pos: np.ndarray, fps: float) -> float:
    """Mean magnitude (m/s^3) of the third time derivative of the body positions (T, B, 3).

    Third forward differences times fps^3; averaged over bodies and frames. NaN below four frames.
    """
    p = np.asarray(body_pos, dtype=np.float64)
    if len(p) < 4:
        return math.nan
    jerk = np.diff(p, n=3, axis=0) * fps**3
    return float(np.linalg.norm(jerk, axis=-1).mean())


def torque_effort(torques: np.ndarray, limits: np.ndarray = spec.DOF_TORQUE) -> float:
    """Mean |torque| / torque limit over frames and DoFs, `torques` (T, 28): 1 is saturation."""
    t = np.asarray(torques, dtype=np.float64)
    return float(np.mean(np.abs(t) / limits)) if t.size else math.nan


def _finite(x: float) -> float | None:
    return None if x is None or not math.isfinite(x) else float(x)


def motion_metrics(body_pos: np.ndarray, body_rot: np.ndarray, dof_pos: np.ndarray, fps: float,
                   torques: np.ndarray | None = None, fallen: np.ndarray | None = None) -> dict[str, Any]:
    """Every physics and motion-quality metric of one trajectory (shapes in the module docstring).

    `fallen` defaults to `fallen_frames`; `torque_effort` is None without torques (motion files).
    """
    fallen = fallen_frames(body_pos, body_rot) if fallen is None else np.asarray(fallen, bool)
    ground = ground_penetration(body_pos, body_rot)
    self_pen = self_penetration(body_pos, body_rot)
    return {
        "frames": int(len(body_pos)),
        "fell": bool(fallen.any()),
        "fall_rate": _finite(fall_rate(fallen)),
        "foot_skating_mps": _finite(foot_skating(body_pos, body_rot, fps)),
        "ground_penetration_mean_m": _finite(float(ground.mean())) if len(ground) else None,
        "ground_penetration_max_m": _finite(float(ground.max())) if len(ground) else None,
        "self_penetration_max_m": _finite(float(self_pen.max())) if len(self_pen) else None,
        "self_penetration_frames": _finite(float((self_pen > SELF_PENETRATION_TOLERANCE).mean())) if len(self_pen) else None,
        "joint_limit_hits": _finite(joint_limit_hits(dof_pos)),
        "mean_jerk_mps3": _finite(mean_jerk(body_pos, fps)),
        "torque_effort": _finite(torque_effort(torques)) if torques is not None else None,
    }


def clip_motion_metrics(path: str | Path) -> dict[str, Any]:
    """`motion_metrics` of an `anyskill.motion/1` clip file (no torques: `torque_effort` is None)."""
    from anyskill_cli.geometry.rotations import quat_to_matrix
    from anyskill_cli.motion.clipfile import load_clip

    clip = load_clip(path)
    body_pos = clip.body_pos.astype(np.float64)
    body_rot = quat_to_matrix(clip.body_quat.astype(np.float64))
    return motion_metrics(body_pos, body_rot, clip.dof_pos.astype(np.float64), clip.fps)


# ---------------------------------------------------------------- CLIP_S and statistics

def cosines(frame_features: np.ndarray, text_feature: np.ndarray) -> np.ndarray:
    """(F,) cosine similarity of each frame feature (F, D) with the text feature (D,)."""
    f = np.asarray(frame_features, dtype=np.float64)
    t = np.asarray(text_feature, dtype=np.float64)
    f = f / np.linalg.norm(f, axis=-1, keepdims=True)
    return f @ (t / np.linalg.norm(t))


def clip_s(frame_features: np.ndarray, text_feature: np.ndarray) -> float:
    """CLIP_S: 100 x the mean cosine between frame features (F, D) and the text feature (D,)."""
    return 100.0 * float(cosines(frame_features, text_feature).mean())


def text_retrieval(frame_features: np.ndarray, text_features: np.ndarray, target: int, per_frame: bool = True) -> float:
    """How often text `target` of the evaluation set `text_features` (K, D) ranks first for the frames.

    per_frame: the share of frames (F, D) whose most similar text is the target; otherwise 1.0 or
    0.0 for the ranking of the mean cosine over frames. A scorer's constant offset cancels out.
    """
    f = np.asarray(frame_features, dtype=np.float64)
    t = np.asarray(text_features, dtype=np.float64)
    sims = (f / np.linalg.norm(f, axis=-1, keepdims=True)) @ (t / np.linalg.norm(t, axis=-1, keepdims=True)).T
    if per_frame:
        return float((sims.argmax(-1) == target).mean())
    return float(sims.mean(0).argmax() == target)


def bootstrap_ci(values: np.ndarray, confidence: float = 0.95, n_resamples: int = 2000, seed: int = 0,
                 groups: np.ndarray | None = None) -> tuple[float, float]:
    """Percentile bootstrap interval of the mean of `values` (N,).

    With `groups` (N,) the groups are resampled whole (a cluster bootstrap, e.g. raters or episodes),
    since values within a group are not independent. A single value gives a zero-width interval.
    """
    v = np.asarray(values, dtype=np.float64).ravel()
    if not len(v):
        return math.nan, math.nan
    rng = np.random.default_rng(seed)
    if groups is None:
        sums, counts = v, np.ones_like(v)
    else:
        _, inv = np.unique(np.asarray(groups).ravel(), return_inverse=True)
        sums, counts = np.bincount(inv, weights=v), np.bincount(inv).astype(np.float64)
    idx = rng.integers(0, len(sums), size=(n_resamples, len(sums)))
    means = sums[idx].sum(1) / counts[idx].sum(1)
    tail = 100.0 * (1.0 - confidence) / 2.0
    lo, hi = np.percentile(means, [tail, 100.0 - tail])
    return float(lo), float(hi)
