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


# Weight of the squared hinge-angle step (rad^2) against the pose cost of a candidate solution.
# A 3 rad flip between the two Euler branches then costs about what 40 degrees of segment error
# for one frame does, so a branch is left only when the other is better for several frames.
CONTINUITY_WEIGHT = 0.2


def continuous_path(cands: np.ndarray, cost: np.ndarray, weight: float = CONTINUITY_WEIGHT) -> np.ndarray:
    """Per-frame candidate index (T,) minimising sum(cost) + weight * sum |a_t - a_{t-1}|^2.

    cands (K, T, n) candidate angle vectors, cost (K, T) their pose costs; solved exactly by
    dynamic programming over the K candidates (Viterbi), so one frame's marginally better branch
    does not make the joint jump there and back.
    """
    K, T = cost.shape
    if K == 1 or T == 1:
        return np.zeros(T, int) if K == 1 else np.array([int(cost[:, 0].argmin())])
    step = weight * ((cands[:, None, 1:] - cands[None, :, :-1]) ** 2).sum(-1)  # (K now, K prev, T-1)
    step = np.moveaxis(step, -1, 0).tolist()
    cost_t = cost.T.tolist()
    if K == 2:
        return _path2(step, cost_t)
    acc = cost_t[0]
    back = []
    for t in range(1, T):
        row, prev_best = [], []
        for k in range(K):
            vals = [acc[j] + step[t - 1][k][j] for j in range(K)]
            j = min(range(K), key=vals.__getitem__)
            prev_best.append(j)
            row.append(vals[j] + cost_t[t][k])
        back.append(prev_best)
        acc = row
    idx = np.empty(T, int)
    idx[-1] = min(range(K), key=acc.__getitem__)
    for t in range(T - 1, 0, -1):
        idx[t - 1] = back[t - 1][idx[t]]
    return idx


def _path2(step: list, cost_t: list) -> np.ndarray:
    """`continuous_path` for two candidates, unrolled (plain floats: the loop runs every frame)."""
    T = len(cost_t)
    a0, a1 = cost_t[0]
    back0 = [0] * T
    back1 = [0] * T
    for t in range(1, T):
        (s00, s01), (s10, s11) = step[t - 1]
        c0, c1 = cost_t[t]
        v0, v1 = a0 + s00, a1 + s01
        back0[t], n0 = (0, v0) if v0 <= v1 else (1, v1)
        v0, v1 = a0 + s10, a1 + s11
        back1[t], n1 = (0, v0) if v0 <= v1 else (1, v1)
        a0, a1 = n0 + c0, n1 + c1
    idx = np.empty(T, int)
    k = 0 if a0 <= a1 else 1
    for t in range(T - 1, -1, -1):
        idx[t] = k
        k = back0[t] if k == 0 else back1[t]
    return idx


def euler_candidates(local: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """The two Euler solutions (2, T, 3) of R = Rx Ry Rz = `local`, each shifted nearest the range."""
    s1, s2 = matrix_to_euler_xyz(local)
    return np.stack([_nearest_to_range(s1, lo, hi), _nearest_to_range(s2, lo, hi)])


def euler_in_range(local: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> tuple[np.ndarray, int]:
    """Hinge angles (T, 3) for R = Rx Ry Rz closest to `local` (T, 3, 3) inside [lo, hi].

    Of the two Euler solutions, the sequence is chosen that needs the least clamping (radians)
    while moving continuously (`continuous_path`), which also settles gimbal lock. Returns the
    clamped angles and how many values the limits changed by more than CLAMP_TOL.
    """
    cands = euler_candidates(local, lo, hi)
    viol = _violation(cands, lo, hi).sum(-1)
    clamped = np.clip(cands, lo, hi)
    idx = continuous_path(clamped, viol)
    out = cands[idx, np.arange(len(idx))]
    best = clamped[idx, np.arange(len(idx))]
    return best, int((np.abs(best - out) > CLAMP_TOL).sum())


# Body-frame direction of each 3-DoF body's segment (towards its child); None: match the full rotation.
SEGMENT_AXIS = {
    "torso": (0.0, 0.0, 1.0), "head": (0.0, 0.0, 1.0),
    "right_upper_arm": (0.0, 0.0, -1.0), "left_upper_arm": (0.0, 0.0, -1.0),
    "right_thigh": (0.0, 0.0, -1.0), "left_thigh": (0.0, 0.0, -1.0),
}


def _xyz(ang: np.ndarray) -> np.ndarray:
    """R = Rx(a) Ry(b) Rz(c) (n, 3, 3) in closed form (this is the solver's inner loop)."""
    ca, sa = np.cos(ang[..., 0]), np.sin(ang[..., 0])
    cb, sb = np.cos(ang[..., 1]), np.sin(ang[..., 1])
    cc, sc = np.cos(ang[..., 2]), np.sin(ang[..., 2])
    return np.stack([
        cb * cc, -cb * sc, sb,
        sa * sb * cc + ca * sc, -sa * sb * sc + ca * cc, -sa * cb,
        -ca * sb * cc + sa * sc, ca * sb * sc + sa * cc, ca * cb,
    ], -1).reshape(ang.shape[:-1] + (3, 3))


def _xyz_grad(ang: np.ndarray) -> tuple[np.ndarray, list[np.ndarray]]:
    """R = Rx Ry Rz (n, 3, 3) and its three partial derivatives, in closed form."""
    ca, sa = np.cos(ang[..., 0]), np.sin(ang[..., 0])
    cb, sb = np.cos(ang[..., 1]), np.sin(ang[..., 1])
    cc, sc = np.cos(ang[..., 2]), np.sin(ang[..., 2])
    z = np.zeros_like(ca)
    shape = ang.shape[:-1] + (3, 3)
    m = lambda *e: np.stack(e, -1).reshape(shape)  # noqa: E731
    r = m(cb * cc, -cb * sc, sb,
          sa * sb * cc + ca * sc, -sa * sb * sc + ca * cc, -sa * cb,
          -ca * sb * cc + sa * sc, ca * sb * sc + sa * cc, ca * cb)
    da = m(z, z, z,
           ca * sb * cc - sa * sc, -ca * sb * sc - sa * cc, -ca * cb,
           sa * sb * cc + ca * sc, -sa * sb * sc + ca * cc, -sa * cb)
    db = m(-sb * cc, sb * sc, cb,
           sa * cb * cc, -sa * cb * sc, sa * sb,
           -ca * cb * cc, ca * cb * sc, -ca * sb)
    dc = m(-cb * sc, -cb * cc, z,
           -sa * sb * sc + ca * cc, -sa * sb * cc - ca * sc, z,
           ca * sb * sc + sa * cc, ca * sb * cc - sa * sc, z)
    return r, [da, db, dc]


def pose_cost(local: np.ndarray, ang: np.ndarray, axis=None) -> np.ndarray:
    """|R(a) v - R_des v|^2 + 0.05 |R(a) - R_des|_F^2 per frame (T,): the segment axis v (body
    frame, (3,) or (T, 3), or None for the full rotation) first, the twist a little."""
    r = _xyz(ang)
    c = 0.05 * ((r - local) ** 2).sum((-1, -2))
    if axis is not None:
        v = np.broadcast_to(np.asarray(axis, dtype=np.float64), (len(local), 3))
        c = c + ((np.einsum("tij,tj->ti", r - local, v)) ** 2).sum(-1)
    return c


def refine_clamped(local: np.ndarray, ang: np.ndarray, lo: np.ndarray, hi: np.ndarray, axis=None, iters: int = 40) -> np.ndarray:
    """Improve clamped angles: inside the box, point the segment axis along the desired one.

    Independent per-angle clamping of Euler angles can land far from the best reachable pose;
    this runs projected gradient descent (analytic gradient) on `pose_cost` from `ang`.
    """
    v = None if axis is None else np.broadcast_to(np.asarray(axis, dtype=np.float64), (len(local), 3))
    a = ang.copy()
    step = np.full(len(a), 0.3)
    base = pose_cost(local, a, v)
    for _ in range(iters):
        r, dr = _xyz_grad(a)
        e = r - local
        grad = np.stack([0.1 * (e * d).sum((-1, -2)) for d in dr], -1)
        if v is not None:
            ev = np.einsum("tij,tj->ti", e, v)
            grad += np.stack([2 * (ev * np.einsum("tij,tj->ti", d, v)).sum(-1) for d in dr], -1)
        cand = np.clip(a - step[:, None] * grad, lo, hi)
        c = pose_cost(local, cand, v)
        better = c < base
        a = np.where(better[:, None], cand, a)
        base = np.where(better, c, base)
        step = np.where(better, step * 1.2, step * 0.5)  # per-frame step size control
        if step.max() < 1e-4:  # every frame has converged
            break
    return a


def _rows(axis, frames: np.ndarray):
    """The segment axis for a subset of frames: a shared (3,) axis or None stays as it is."""
    return axis if axis is None or np.ndim(axis) == 1 else np.asarray(axis)[frames]


STEP_JUMP = 0.35  # rad per frame (10 rad/s at 30 fps): a larger step is checked for a jump


def solve_ball(local: np.ndarray, lo: np.ndarray, hi: np.ndarray, axis=None) -> tuple[np.ndarray, int]:
    """Angles (T, 3) of a 3-DoF joint reaching `local` (T, 3, 3) as well as its range allows.

    Both Euler branches are clamped and, where a limit is hit, refined (`refine_clamped`) so the
    segment still points where it should; the branch sequence is then chosen for low pose cost
    with temporal continuity (`continuous_path`), and a jump the limits still force (one branch
    becoming reachable, gimbal lock) is spread over the frames around it (`_ease_jumps`).
    Re-solving the frames beside such a jump from their neighbour's solution was tried: on the
    eight clips with the most jumps it doubled the solver's time and left more discontinuities
    (29 against 26) and a larger segment error than easing alone.
    """
    cands = euler_candidates(local, lo, hi)
    raw = cands.copy()
    cands = np.clip(cands, lo, hi)
    at = np.any((cands <= lo + 1e-9) | (cands >= hi - 1e-9), axis=-1)  # (2, T)
    # Refine both branches where neither reaches the pose (one call: the cost is per call).
    need = at & at.all(0)
    if need.any():
        k, t = np.nonzero(need)
        cands[k, t] = refine_clamped(local[t], cands[k, t], lo, hi, _rows(axis, t))
    cost = np.stack([pose_cost(local, c, axis) for c in cands])
    idx = continuous_path(cands, cost)
    T = len(local)
    out = cands[idx, np.arange(T)]
    late = at[idx, np.arange(T)] & ~need[idx, np.arange(T)]  # chosen for continuity, not yet refined
    if late.any():
        out[late] = refine_clamped(local[late], out[late], lo, hi, _rows(axis, np.flatnonzero(late)))
    near = raw[np.abs(raw - out).sum(-1).argmin(0), np.arange(T)]  # the unclamped branch it came from
    clamped = int((np.abs(out - near) > CLAMP_TOL).sum())
    return _ease_jumps(out, local), clamped


MAX_EASE_FRAMES = 8  # frames on each side of a jump over which it is spread, at most


def _ease_jumps(ang: np.ndarray, local: np.ndarray) -> np.ndarray:
    """Spread the steps that are still jumps over the frames around them.

    A step counts when the angles move more than STEP_JUMP and more than twice what the desired
    rotation does there (+0.2 rad): the limits, not the motion, made it (one branch became
    reachable, or gimbal lock). Such a step is replaced by a linear blend across a window wide
    enough that no frame steps more than STEP_JUMP; the box of ranges is convex, so the blend
    stays inside it. The pose is off by part of the jump for those frames instead of the joint
    snapping in one frame, which a controller cannot follow.
    """
    T = len(ang)
    if T < 3:
        return ang
    step = np.abs(np.diff(ang, axis=0)).max(-1)
    rel = np.einsum("tki,tkl->til", local[:-1], local[1:])
    want = np.arccos(np.clip((np.trace(rel, axis1=-2, axis2=-1) - 1) / 2, -1, 1))
    jumps = np.flatnonzero((step > STEP_JUMP) & (step > 2 * want + 0.2))
    if not len(jumps):
        return ang
    out = ang.copy()
    windows = []
    for j in jumps:  # step j is between frames j and j + 1
        w = min(MAX_EASE_FRAMES, int(np.ceil(step[j] / STEP_JUMP / 2)))
        a, b = max(j - w + 1, 0), min(j + w, T - 1)  # blend between anchor frames a and b
        if windows and a <= windows[-1][1]:
            windows[-1] = (windows[-1][0], max(b, windows[-1][1]))
        else:
            windows.append((a, b))
    for a, b in windows:
        if b - a < 2:
            continue
        w = np.linspace(0.0, 1.0, b - a + 1)[:, None]
        out[a : b + 1] = (1 - w) * ang[a] + w * ang[b]
    return out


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
            ang, c = solve_ball(local, lo, hi, SEGMENT_AXIS.get(spec.BODY_NAMES[body]))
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
