"""What a state projection reads: pure functions from a pose and the camera to one input vector.

Every input is computed from MuJoCo qpos rows (N, 35) and the camera eye of each row (N, 3)
(world frame, z up; the training camera is a look-at camera aimed at the pelvis):

    paper    (45)  the 15 body positions in the world frame, as the published checkpoint reads them;
                   it cannot know where the camera is, so it only fits the camera it was trained with
    heading  (138) the root's heading frame (yaw of the pelvis removed, origin under the pelvis):
                   body positions (45), body rotations in 6-number form (90), the eye (3)
    camera   (137) the camera's horizontal viewing frame (x from the eye towards the pelvis, z up,
                   origin under the pelvis): body positions (45), rotations (90), and the eye's
                   horizontal distance and height (2). The image of a look-at camera depends on the
                   pose only through these, so equal images give equal inputs (the default)
"""

from __future__ import annotations

import numpy as np

from anyskill_cli.geometry.rotations import quat_to_matrix
from anyskill_cli.humanoid import kinematics, spec

ARCHS: dict[str, int] = {"paper": 3 * spec.NUM_BODIES, "heading": 9 * spec.NUM_BODIES + 3,
                         "camera": 9 * spec.NUM_BODIES + 2}
DEFAULT_ARCH = "camera"


def bodies(qpos: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """World body positions (N, 15, 3) and rotations (N, 15, 3, 3) of qpos rows (N, 35)."""
    q = np.asarray(qpos, dtype=np.float64).reshape(-1, 35)
    return kinematics.forward(q[:, :3], quat_to_matrix(q[:, 3:7]), q[:, 7:])


def _rotate_in(c: np.ndarray, s: np.ndarray, v: np.ndarray) -> np.ndarray:
    """World vectors v (N, ..., 3) seen from a frame turned by yaw (cos c, sin s), each (N,)."""
    shape = (-1,) + (1,) * (v.ndim - 2)
    c, s = c.reshape(shape), s.reshape(shape)
    out = np.empty_like(v)
    out[..., 0] = c * v[..., 0] + s * v[..., 1]
    out[..., 1] = -s * v[..., 0] + c * v[..., 1]
    out[..., 2] = v[..., 2]
    return out


def _in_frame(pos: np.ndarray, rot: np.ndarray, c: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Positions relative to the pelvis's ground point and 6-number rotations, in a yaw frame (N, 135)."""
    rel = pos.copy()
    rel[..., :2] -= pos[:, :1, :2]  # heights stay absolute: the floor is in the picture
    p = _rotate_in(c, s, rel)
    r = np.concatenate([_rotate_in(c, s, rot[..., :, 0]), _rotate_in(c, s, rot[..., :, 2])], axis=-1)
    return np.concatenate([p.reshape(len(p), -1), r.reshape(len(r), -1)], axis=1)


def _unit_yaw(x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    norm = np.hypot(x, y)
    ok = norm > 1e-9
    return np.where(ok, x / np.where(ok, norm, 1.0), 1.0), np.where(ok, y / np.where(ok, norm, 1.0), 0.0)


def state_inputs(arch: str, qpos: np.ndarray, eye: np.ndarray) -> np.ndarray:
    """The projection input (N, ARCHS[arch]) float32 of qpos rows (N, 35) seen from `eye` (N, 3) or (3,)."""
    if arch not in ARCHS:
        raise ValueError(f"projection input {arch!r} is not one of {', '.join(ARCHS)}")
    pos, rot = bodies(qpos)
    n = len(pos)
    eye = np.broadcast_to(np.asarray(eye, dtype=np.float64), (n, 3))
    if arch == "paper":
        return pos.reshape(n, -1).astype(np.float32)
    pelvis = pos[:, 0]
    if arch == "heading":
        c, s = _unit_yaw(rot[:, 0, 0, 0], rot[:, 0, 1, 0])
        rel_eye = eye - pelvis * np.array([1.0, 1.0, 0.0])
        return np.concatenate([_in_frame(pos, rot, c, s), _rotate_in(c, s, rel_eye)], axis=1).astype(np.float32)
    look = pelvis - eye
    c, s = _unit_yaw(look[:, 0], look[:, 1])
    view = np.stack([np.hypot(look[:, 0], look[:, 1]), eye[:, 2]], axis=1)
    return np.concatenate([_in_frame(pos, rot, c, s), view], axis=1).astype(np.float32)
