"""Turning desired local rotations into the humanoid's hinge angles, inside the joint ranges."""

from __future__ import annotations

import numpy as np

from anyskill_cli.geometry.rotations import axis_rotation, matrix_to_euler_xyz
from anyskill_cli.humanoid import spec

CLAMP_TOL = np.deg2rad(0.5)  # a DoF counts as clamped when the limit moved it by more than this


def _violation(x: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    return np.maximum(lo - x, 0) + np.maximum(x - hi, 0)


def _nearest_to_range(x: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Shift each angle by a multiple of 2 pi to the representative closest to [lo, hi]."""
    best = x.copy()
    best_v = _violation(x, lo, hi)
    for k in (-1, 1):
        y = x + 2 * np.pi * k
        v = _violation(y, lo, hi)
        take = v < best_v - 1e-12
        best = np.where(take, y, best)
        best_v = np.where(take, v, best_v)
    return best


def euler_in_range(local: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> tuple[np.ndarray, int]:
    """Hinge angles (T, 3) for R = Rx Ry Rz closest to `local` (T, 3, 3) inside [lo, hi].

    Of the two Euler solutions, each frame takes the one needing less clamping; where both fit,
    the one nearer the previous frame (continuity through gimbal lock). Returns the clamped angles
    and how many values the limits changed by more than CLAMP_TOL.
    """
    s1, s2 = matrix_to_euler_xyz(local)
    s1 = _nearest_to_range(s1, lo, hi)
    s2 = _nearest_to_range(s2, lo, hi)
    v1 = _violation(s1, lo, hi).sum(-1)
    v2 = _violation(s2, lo, hi).sum(-1)
    pick2 = v2 < v1 - 1e-9
    both = (v1 < 1e-9) & (v2 < 1e-9)
    out = np.where(pick2[:, None], s2, s1)
    if np.any(both):
        for t in np.flatnonzero(both):
            prev = out[t - 1] if t > 0 else np.zeros(3)
            d1 = np.abs(s1[t] - prev).sum()
            d2 = np.abs(s2[t] - prev).sum()
            out[t] = s2[t] if d2 < d1 else s1[t]
    clamped = np.clip(out, lo, hi)
    return clamped, int((np.abs(clamped - out) > CLAMP_TOL).sum())


# Body-frame direction of each 3-DoF body's segment (towards its child); None: match the full rotation.
SEGMENT_AXIS = {
    "torso": (0.0, 0.0, 1.0), "head": (0.0, 0.0, 1.0),
    "right_upper_arm": (0.0, 0.0, -1.0), "left_upper_arm": (0.0, 0.0, -1.0),
    "right_thigh": (0.0, 0.0, -1.0), "left_thigh": (0.0, 0.0, -1.0),
}


def _xyz(ang: np.ndarray) -> np.ndarray:
    return axis_rotation("x", ang[..., 0]) @ axis_rotation("y", ang[..., 1]) @ axis_rotation("z", ang[..., 2])


def refine_clamped(local: np.ndarray, ang: np.ndarray, lo: np.ndarray, hi: np.ndarray, axis=None, iters: int = 40) -> np.ndarray:
    """Improve clamped angles: inside the box, point the segment axis along the desired one.

    Independent per-angle clamping of Euler angles can land far from the best reachable pose;
    this runs projected gradient descent on |R(a) v - R_des v|^2 + 0.05 |R(a) - R_des|^2, with v
    the segment axis in the body frame, (3,) or per frame (n, 3), or None for the full rotation.
    """
    v = None if axis is None else np.broadcast_to(np.asarray(axis, dtype=np.float64), (len(local), 3))
    target = None if v is None else np.einsum("tij,tj->ti", local, v)

    def cost(a: np.ndarray) -> np.ndarray:
        r = _xyz(a)
        c = 0.05 * ((r - local) ** 2).sum((-1, -2))
        if v is not None:
            c = c + ((np.einsum("tij,tj->ti", r, v) - target) ** 2).sum(-1)
        return c

    a = ang.copy()
    step = 0.3
    for _ in range(iters):
        base = cost(a)
        grad = np.zeros_like(a)
        for k in range(3):
            e = np.zeros(3)
            e[k] = 1e-4
            grad[:, k] = (cost(a + e) - base) / 1e-4
        cand = np.clip(a - step * grad, lo, hi)
        better = cost(cand) < base
        a = np.where(better[:, None], cand, a)
        step = step * (1.1 if better.mean() > 0.5 else 0.6)
    return a


def solve_local(frames_desired: np.ndarray, hinge_dirs: dict[int, np.ndarray]) -> tuple[np.ndarray, np.ndarray, int]:
    """DoF positions (T, 28) from desired world frames of the bodies (T, 15, 3, 3).

    Goes down the tree so that a clamped parent is accounted for in its children. For the
    single-axis joints (elbows, knees) `hinge_dirs[body]` (T, 3) is the desired world direction of
    the body's segment; its angle is measured in the *achieved* parent frame (so a clamped shoulder
    or hip is partly made up for at the elbow or knee), then clamped.
    Returns dof positions, the achieved world frames, and the number of clamped values.
    """
    T = frames_desired.shape[0]
    dof = np.zeros((T, spec.NUM_DOFS))
    actual = frames_desired.copy()
    clamps = 0
    for body, start, n in spec.JOINT_BODIES:
        parent = spec.PARENTS[body]
        lo, hi = spec.DOF_LOWER[start : start + n], spec.DOF_UPPER[start : start + n]
        if n == 3:
            local = np.swapaxes(actual[:, parent], -1, -2) @ frames_desired[:, body]
            ang, c = euler_in_range(local, lo, hi)
            at_limit = np.any((ang <= lo + 1e-9) | (ang >= hi - 1e-9), axis=-1)
            if np.any(at_limit):
                axis = SEGMENT_AXIS.get(spec.BODY_NAMES[body])
                ang[at_limit] = refine_clamped(local[at_limit], ang[at_limit], lo, hi, axis)
            dof[:, start : start + 3] = ang
            rot = _xyz(ang)
        else:
            d = np.einsum("tji,tj->ti", actual[:, parent], hinge_dirs[body])
            raw = np.arctan2(-d[:, 0], -d[:, 2])  # hinge about y; the segment hangs along -z at 0
            ang = np.clip(raw, lo[0], hi[0])
            c = int((np.abs(ang - raw) > CLAMP_TOL).sum())
            dof[:, start] = ang
            rot = axis_rotation(spec.BODIES[body].axes, ang)
        clamps += c
        actual[:, body] = actual[:, parent] @ rot
        # Welded children (hands) follow their parent.
        for child in np.flatnonzero(spec.PARENTS == body):
            if not spec.BODIES[child].axes:
                actual[:, child] = actual[:, body]
    return dof, actual, clamps
