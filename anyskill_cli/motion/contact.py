"""Grounding from the body geometry, foot-contact detection and contact-aware foot locking."""

from __future__ import annotations

import numpy as np

from anyskill_cli.geometry.rotations import gaussian_smooth, minimal_rotation, normalize
from anyskill_cli.humanoid import kinematics, spec
from anyskill_cli.motion.joints import euler_in_range, refine_clamped

THIGH = {"right": spec.BODY_NAMES.index("right_thigh"), "left": spec.BODY_NAMES.index("left_thigh")}
FEET = {"right": spec.FOOT_IDS[0], "left": spec.FOOT_IDS[1]}
L1 = float(-spec.OFFSETS[spec.BODY_NAMES.index("right_shin"), 2])
L2 = float(-spec.OFFSETS[spec.BODY_NAMES.index("right_foot"), 2])


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """[start, end) index pairs of the True runs of a 1-D mask."""
    d = np.diff(np.concatenate([[0], mask.astype(int), [0]]))
    return list(zip(np.flatnonzero(d == 1), np.flatnonzero(d == -1)))


def _clean(mask: np.ndarray, min_run: int, max_gap: int) -> np.ndarray:
    """Fill gaps shorter than max_gap, then drop runs shorter than min_run."""
    out = mask.copy()
    for a, b in _runs(~out):
        if a > 0 and b < len(out) and b - a <= max_gap:
            out[a:b] = True
    for a, b in _runs(out):
        if b - a < min_run:
            out[a:b] = False
    return out


def ground(root_pos: np.ndarray, body_pos: np.ndarray, body_rot: np.ndarray, fps: float, supported: np.ndarray | None = None) -> np.ndarray:
    """Per-frame vertical offset so the supporting body rests on the floor.

    `supported` (T,) bool marks the frames that stand on something (from the source's heights,
    `support.py`); without it, a frame is supported when its lowest body (a foot, or a hand or knee
    when crawling) is nearly still for at least four frames. The offset puts the lowest body's
    geometry on the floor in supported frames and is interpolated across the others (flight, or a
    support above the floor kept at its height) so jumps keep their height. Returns the new root
    positions.
    """
    low = kinematics.lowest_points(body_pos, body_rot)  # (T, 15)
    lowest_body = low.argmin(-1)
    T = len(low)
    if supported is None:
        vel = np.gradient(body_pos, 1.0 / fps, axis=0) if T > 1 else np.zeros_like(body_pos)
        speed = np.linalg.norm(vel[np.arange(T), lowest_body], axis=-1)
        supported = _clean(speed < 0.3, min_run=4, max_gap=0)
    if supported.sum() == 0:
        supported = low.min(-1) <= np.percentile(low.min(-1), 10)
    offset_at = -low.min(-1)
    t = np.arange(T)
    offset = np.interp(t, t[supported], offset_at[supported])
    offset = gaussian_smooth(offset, 2.0)
    out = root_pos.copy()
    out[:, 2] += offset
    return out


def detect_contacts(body_pos: np.ndarray, body_rot: np.ndarray, fps: float, height: float, speed: float) -> np.ndarray:
    """(T, 2) bool: a foot is planted when its lowest point is near the floor and it barely moves."""
    low = kinematics.lowest_points(body_pos, body_rot)
    out = np.zeros((len(body_pos), 2), bool)
    for k, foot in enumerate(spec.FOOT_IDS):
        v = np.gradient(body_pos[:, foot, :2], 1.0 / fps, axis=0) if len(body_pos) > 1 else np.zeros((1, 2))
        m = (low[:, foot] < height) & (np.linalg.norm(v, axis=-1) < speed)
        out[:, k] = _clean(m, min_run=3, max_gap=2)
    return out


def _lock_offsets(ankle: np.ndarray, foot_low: np.ndarray, planted: np.ndarray, blend: int) -> np.ndarray:
    """Per-frame ankle corrections (T, 3): planted runs pinned to their mean position with the sole
    on the floor; corrections fade linearly to zero over `blend` frames outside each run."""
    T = len(ankle)
    delta = np.zeros((T, 3))
    weight = np.zeros(T)
    for a, b in _runs(planted):
        target = ankle[a:b].copy()
        target[:, :2] = ankle[a:b, :2].mean(0)
        target[:, 2] = ankle[a:b, 2] - foot_low[a:b]
        d = target - ankle[a:b]
        delta[a:b] = d
        weight[a:b] = 1.0
        for k in range(1, blend + 1):
            w = 1.0 - k / (blend + 1)
            for t, edge in ((a - k, a), (b - 1 + k, b - 1)):
                if 0 <= t < T and w > weight[t]:
                    delta[t] = w * delta[edge]
                    weight[t] = w
    return delta


def lock_feet(root_pos: np.ndarray, root_rot: np.ndarray, dof: np.ndarray, contacts: np.ndarray, blend: int) -> tuple[np.ndarray, int]:
    """Move planted feet to fixed floor positions with two-bone leg IK, keeping foot orientation."""
    dof = dof.copy()
    body_pos, body_rot = kinematics.forward(root_pos, root_rot, dof)
    low = kinematics.lowest_points(body_pos, body_rot)
    clamps = 0
    for k, side in enumerate(("right", "left")):
        foot, thigh = FEET[side], THIGH[side]
        shin = thigh + 1
        delta = _lock_offsets(body_pos[:, foot], low[:, foot], contacts[:, k], blend)
        frames = np.flatnonzero(np.linalg.norm(delta, axis=-1) > 1e-6)
        if len(frames) == 0:
            continue
        hip = body_pos[frames, thigh]
        target = body_pos[frames, foot] + delta[frames]
        reach = target - hip
        dist = np.clip(np.linalg.norm(reach, axis=-1), abs(L1 - L2) + 1e-3, L1 + L2 - 1e-4)
        knee = np.pi - np.arccos(np.clip((L1**2 + L2**2 - dist**2) / (2 * L1 * L2), -1, 1))
        knee_dof = int(np.flatnonzero(spec.DOF_BODY == shin)[0])
        knee = np.clip(knee, spec.DOF_LOWER[knee_dof], spec.DOF_UPPER[knee_dof])
        ankle_local = np.stack([-L2 * np.sin(knee), np.zeros_like(knee), -L1 - L2 * np.cos(knee)], -1)
        thigh_rot = body_rot[frames, thigh]
        current = np.einsum("tij,tj->ti", thigh_rot, ankle_local)
        new_thigh = minimal_rotation(current, normalize(reach)) @ thigh_rot
        hs = int(np.flatnonzero(spec.DOF_BODY == thigh)[0])
        local = np.swapaxes(body_rot[frames, 0], -1, -2) @ new_thigh
        lo, hi = spec.DOF_LOWER[hs : hs + 3], spec.DOF_UPPER[hs : hs + 3]
        hip_ang, c1 = euler_in_range(local, lo, hi)
        at = np.any((hip_ang <= lo + 1e-9) | (hip_ang >= hi - 1e-9), axis=-1)
        if np.any(at):  # a hip limit moved the foot: aim the hip-to-ankle line instead
            hip_ang[at] = refine_clamped(local[at], hip_ang[at], lo, hi, normalize(ankle_local[at]))
        dof[frames, hs : hs + 3] = hip_ang
        dof[frames, knee_dof] = knee
        # Keep the foot's world orientation: re-solve the ankle under the new shin.
        p2, r2 = kinematics.forward(root_pos[frames], root_rot[frames], dof[frames])
        fs = int(np.flatnonzero(spec.DOF_BODY == foot)[0])
        local = np.swapaxes(r2[:, shin], -1, -2) @ body_rot[frames, foot]
        ank, c2 = euler_in_range(local, spec.DOF_LOWER[fs : fs + 3], spec.DOF_UPPER[fs : fs + 3])
        dof[frames, fs : fs + 3] = ank
        clamps += c1 + c2
    return dof, clamps


def lift_out_of_floor(root_pos: np.ndarray, body_pos: np.ndarray, body_rot: np.ndarray) -> np.ndarray:
    """Raise any frame whose geometry is below the floor by exactly its penetration."""
    low = kinematics.lowest_points(body_pos, body_rot).min(-1)
    out = root_pos.copy()
    out[:, 2] += np.maximum(-low, 0.0)
    return out
