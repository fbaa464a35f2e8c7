"""Batched rotation maths in numpy. Quaternions are (w, x, y, z) everywhere (MuJoCo's order).

Matrices are (..., 3, 3) and act on column vectors. Euler helpers use intrinsic rotations in the
order given ("xyz" means R = Rx @ Ry @ Rz, which is the chain of three MuJoCo hinges x -> y -> z and
also BVH's meaning of a channel order).
"""

from __future__ import annotations

import numpy as np

EPS = 1e-9


def normalize(v: np.ndarray, axis: int = -1) -> np.ndarray:
    n = np.linalg.norm(v, axis=axis, keepdims=True)
    return v / np.maximum(n, EPS)


def quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    aw, ax, ay, az = np.moveaxis(a, -1, 0)
    bw, bx, by, bz = np.moveaxis(b, -1, 0)
    return np.stack(
        [
            aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
        ],
        axis=-1,
    )


def quat_conj(q: np.ndarray) -> np.ndarray:
    return q * np.array([1.0, -1.0, -1.0, -1.0])


def quat_rotate(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Rotate vectors v (..., 3) by unit quaternions q (..., 4)."""
    w = q[..., :1]
    u = q[..., 1:]
    t = 2.0 * np.cross(u, v)
    return v + w * t + np.cross(u, t)


def quat_to_matrix(q: np.ndarray) -> np.ndarray:
    q = normalize(q)
    w, x, y, z = np.moveaxis(q, -1, 0)
    m = np.stack(
        [
            1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),
            2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
            2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y),
        ],
        axis=-1,
    )
    return m.reshape(q.shape[:-1] + (3, 3))


def matrix_to_quat(m: np.ndarray) -> np.ndarray:
    """Rotation matrices to unit quaternions with w >= 0 (numerically stable branch per element)."""
    m = np.asarray(m, dtype=np.float64)
    shape = m.shape[:-2]
    m = m.reshape(-1, 3, 3)
    tr = m[:, 0, 0] + m[:, 1, 1] + m[:, 2, 2]
    cand = np.stack(
        [
            np.stack([1 + tr, m[:, 2, 1] - m[:, 1, 2], m[:, 0, 2] - m[:, 2, 0], m[:, 1, 0] - m[:, 0, 1]], -1),
            np.stack([m[:, 2, 1] - m[:, 1, 2], 1 + 2 * m[:, 0, 0] - tr, m[:, 0, 1] + m[:, 1, 0], m[:, 0, 2] + m[:, 2, 0]], -1),
            np.stack([m[:, 0, 2] - m[:, 2, 0], m[:, 0, 1] + m[:, 1, 0], 1 + 2 * m[:, 1, 1] - tr, m[:, 1, 2] + m[:, 2, 1]], -1),
            np.stack([m[:, 1, 0] - m[:, 0, 1], m[:, 0, 2] + m[:, 2, 0], m[:, 1, 2] + m[:, 2, 1], 1 + 2 * m[:, 2, 2] - tr], -1),
        ],
        axis=1,
    )
    diag = np.stack([tr, m[:, 0, 0], m[:, 1, 1], m[:, 2, 2]], -1)
    q = cand[np.arange(len(m)), diag.argmax(-1)]
    q = normalize(q)
    q = np.where(q[:, :1] < 0, -q, q)
    return q.reshape(shape + (4,))


def axis_angle_to_quat(axis: np.ndarray, angle: np.ndarray) -> np.ndarray:
    axis = normalize(np.asarray(axis, dtype=np.float64))
    half = 0.5 * np.asarray(angle)[..., None]
    return np.concatenate([np.cos(half), np.sin(half) * axis], axis=-1)


def quat_to_axis_angle(q: np.ndarray) -> np.ndarray:
    """Rotation vector (axis * angle, angle in [0, pi]) of unit quaternions."""
    q = np.where(q[..., :1] < 0, -q, q)
    s = np.linalg.norm(q[..., 1:], axis=-1)
    angle = 2.0 * np.arctan2(s, q[..., 0])
    scale = np.where(s > EPS, angle / np.maximum(s, EPS), 2.0)
    return q[..., 1:] * scale[..., None]


def axis_rotation(axis: str, angle: np.ndarray) -> np.ndarray:
    """Matrices of rotations by `angle` (radians, any shape) about 'x', 'y' or 'z'."""
    angle = np.asarray(angle, dtype=np.float64)
    c, s = np.cos(angle), np.sin(angle)
    o, z = np.ones_like(angle), np.zeros_like(angle)
    if axis == "x":
        rows = [o, z, z, z, c, -s, z, s, c]
    elif axis == "y":
        rows = [c, z, s, z, o, z, -s, z, c]
    elif axis == "z":
        rows = [c, -s, z, s, c, z, z, z, o]
    else:
        raise ValueError(f"axis must be x, y or z, not {axis!r}")
    return np.stack(rows, axis=-1).reshape(angle.shape + (3, 3))


def euler_to_matrix(angles: np.ndarray, order: str) -> np.ndarray:
    """Intrinsic Euler angles (..., len(order)) in radians: R = R_order[0] @ R_order[1] @ ..."""
    angles = np.asarray(angles, dtype=np.float64)
    m = np.broadcast_to(np.eye(3), angles.shape[:-1] + (3, 3)).copy()
    for k, ax in enumerate(order):
        m = m @ axis_rotation(ax, angles[..., k])
    return m


def matrix_to_euler_xyz(m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Both solutions (a, b, c) of R = Rx(a) Ry(b) Rz(c); the second has b' = pi - b."""
    sb = np.clip(m[..., 0, 2], -1.0, 1.0)
    b = np.arcsin(sb)
    a = np.arctan2(-m[..., 1, 2], m[..., 2, 2])
    c = np.arctan2(-m[..., 0, 1], m[..., 0, 0])
    # Near gimbal lock (|b| ~ 90 deg) a and c are coupled; keep c from the well-conditioned terms.
    lock = np.abs(sb) > 1 - 1e-9
    if np.any(lock):
        c = np.where(lock, 0.0, c)
        a = np.where(lock, np.arctan2(m[..., 2, 1], m[..., 1, 1]), a)
    first = np.stack([a, b, c], axis=-1)
    second = np.stack([wrap(a + np.pi), wrap(np.pi - b), wrap(c + np.pi)], axis=-1)
    return first, second


def wrap(x: np.ndarray) -> np.ndarray:
    """Wrap angles to (-pi, pi]."""
    return np.pi - np.mod(np.pi - x, 2 * np.pi)


def quat_slerp(q0: np.ndarray, q1: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Spherical interpolation between unit quaternions, t in [0, 1] broadcast over (...)."""
    t = np.asarray(t, dtype=np.float64)[..., None]
    dot = np.sum(q0 * q1, axis=-1, keepdims=True)
    q1 = np.where(dot < 0, -q1, q1)
    dot = np.abs(dot)
    theta = np.arccos(np.clip(dot, -1.0, 1.0))
    sin = np.sin(theta)
    small = sin < 1e-6
    w0 = np.where(small, 1.0 - t, np.sin((1.0 - t) * theta) / np.where(small, 1.0, sin))
    w1 = np.where(small, t, np.sin(t * theta) / np.where(small, 1.0, sin))
    return normalize(w0 * q0 + w1 * q1)


def quat_continuous(q: np.ndarray, axis: int = 0) -> np.ndarray:
    """Flip signs along `axis` (time) so consecutive quaternions lie in the same hemisphere."""
    q = np.moveaxis(np.array(q, dtype=np.float64), axis, 0)
    for t in range(1, len(q)):
        flip = np.sum(q[t] * q[t - 1], axis=-1) < 0
        q[t][flip] *= -1
    return np.moveaxis(q, 0, axis)


def heading_angle(m: np.ndarray) -> np.ndarray:
    """Yaw of a rotation (angle of its x axis projected on the ground plane)."""
    return np.arctan2(m[..., 1, 0], m[..., 0, 0])


def tan_norm(m: np.ndarray) -> np.ndarray:
    """The 6-D rotation encoding: the rotated x axis and z axis (columns 0 and 2), (..., 6)."""
    return np.concatenate([m[..., :, 0], m[..., :, 2]], axis=-1)


def minimal_rotation(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Matrices of the smallest rotations taking unit vectors a to unit vectors b (..., 3)."""
    a = normalize(a)
    b = normalize(b)
    v = np.cross(a, b)
    c = np.sum(a * b, axis=-1)
    # Opposite vectors: rotate by pi about any axis orthogonal to a.
    anti = c < -1 + 1e-8
    if np.any(anti):
        other = np.where(np.abs(a[..., :1]) < 0.9, np.array([1.0, 0, 0]), np.array([0, 1.0, 0]))
        perp = normalize(np.cross(a, other))
        v = np.where(anti[..., None], perp, v)
    angle = np.arctan2(np.linalg.norm(v, axis=-1), c)
    angle = np.where(anti, np.pi, angle)
    return quat_to_matrix(axis_angle_to_quat(np.where(np.linalg.norm(v, axis=-1, keepdims=True) > EPS, v, np.array([1.0, 0, 0])), angle))


def frame_from_axes(primary: np.ndarray, secondary: np.ndarray, order: str) -> np.ndarray:
    """Rotation whose axis order[0] is along `primary` and order[1] lies in the plane of `secondary`.

    `order` names two of 'x', 'y', 'z', for example "zy": z = primary, y = secondary made orthogonal.
    """
    p = normalize(primary)
    s = normalize(secondary - np.sum(secondary * p, axis=-1, keepdims=True) * p)
    cols = {order[0]: p, order[1]: s}
    missing = ({"x", "y", "z"} - set(order)).pop()
    if missing == "x":
        cols["x"] = np.cross(cols["y"], cols["z"])
    elif missing == "y":
        cols["y"] = np.cross(cols["z"], cols["x"])
    else:
        cols["z"] = np.cross(cols["x"], cols["y"])
    return np.stack([cols["x"], cols["y"], cols["z"]], axis=-1)


def gaussian_smooth(x: np.ndarray, sigma: float, axis: int = 0) -> np.ndarray:
    """Gaussian filter along `axis` with edge padding (sigma in samples; 0 returns x)."""
    if sigma <= 0 or x.shape[axis] < 2:
        return x
    radius = int(np.ceil(3 * sigma))
    k = np.exp(-0.5 * (np.arange(-radius, radius + 1) / sigma) ** 2)
    k /= k.sum()
    x = np.moveaxis(x, axis, 0)
    pad = np.concatenate([np.repeat(x[:1], radius, 0), x, np.repeat(x[-1:], radius, 0)], 0)
    out = np.zeros_like(x, dtype=np.float64)
    for i, w in enumerate(k):
        out += w * pad[i : i + len(x)]
    return np.moveaxis(out, 0, axis)


def angular_velocity(m: np.ndarray, dt: float) -> np.ndarray:
    """World-frame angular velocity (T, ..., 3) of a rotation trajectory (T, ..., 3, 3), central differences."""
    q = quat_continuous(matrix_to_quat(m))
    dq = np.gradient(q, dt, axis=0)
    # omega = 2 * dq * q^-1 (vector part)
    return 2.0 * quat_mul(dq, quat_conj(q))[..., 1:]
