"""Observation functions (docs/method.md section 4): small pure functions over batched numpy arrays.

Shapes use n = batch. Everything here works the same on simulator states and on reference motion
(`MotionState`), which is what makes policy windows and demo windows comparable.

Simulator state convention (both backends): MuJoCo's
    qpos (n, 35) = root position (3), root quaternion w, x, y, z (3..7), 28 hinge angles (7..35)
    qvel (n, 34) = root linear velocity, world frame (3), root angular velocity, ROOT frame (3),
                   28 hinge velocities

Layouts:
    policy observation (223) = root height (1) | positions of bodies 1..14 relative to the root (42)
        | tan-norm of all 15 body rotations (90) | linear velocities (45) | angular velocities (45)
    motion ("AMP") frame (125) = root height (1) | root rotation tan-norm (6) | root linear and
        angular velocity (3 + 3) | local rotations of the 12 jointed bodies, tan-norm (72)
        | 28 DoF velocities (28) | hand and foot positions relative to the root (12)
All vectors and rotations are expressed in the heading frame (the root's yaw-only frame).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from anyskill_cli.geometry.rotations import quat_to_matrix
from anyskill_cli.humanoid import kinematics, spec

OBS_DIM = 223
AMP_DIM = 125
AMP_KEY_POS = slice(113, 125)  # motion-frame dims: hands then feet (spec.KEY_BODIES) relative to the root
AMP_HANDS = slice(113, 119)  # ... the two hands only
AMP_VELOCITIES = (slice(7, 13), slice(85, 113))  # root linear and angular velocity, DoF velocities
NQ = 7 + spec.NUM_DOFS
NV = 6 + spec.NUM_DOFS

# --- constant tables for the batched forward kinematics -------------------------------------------
_AXES = np.eye(3)[spec.DOF_AXIS]  # (28, 3) hinge axis of each DoF in its own frame
_K = np.array([[[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]] for a in _AXES])  # [a]x (28, 3, 3)
_KK = _K @ _K
_BALL = np.array([(b, s) for b, s, n in spec.JOINT_BODIES if n == 3])  # (8, 2) body, first dof
_HINGE = np.array([(b, s) for b, s, n in spec.JOINT_BODIES if n == 1])  # (4, 2)
JOINT_BODY_IDS = np.array([b for b, _, _ in spec.JOINT_BODIES])  # 12 jointed bodies, table order
assert all(spec.BODIES[b].axes == "xyz" for b, _ in _BALL)


def _levels() -> list[np.ndarray]:
    depth = np.zeros(spec.NUM_BODIES, dtype=int)
    for i in range(1, spec.NUM_BODIES):
        depth[i] = depth[spec.PARENTS[i]] + 1
    return [np.flatnonzero(depth == d) for d in range(1, depth.max() + 1)]


_LEVELS = _levels()
_KEY = np.array(spec.KEY_BODY_IDS)


@dataclass
class BodyState:
    """World-frame kinematic state of n characters (float64)."""

    body_pos: np.ndarray  # (n, 15, 3)
    body_rot: np.ndarray  # (n, 15, 3, 3)
    body_lin_vel: np.ndarray  # (n, 15, 3)
    body_ang_vel: np.ndarray  # (n, 15, 3)
    joint_rot: np.ndarray  # (n, 12, 3, 3) local rotations of the jointed bodies (JOINT_BODY_IDS)
    dof_pos: np.ndarray  # (n, 28)
    dof_vel: np.ndarray  # (n, 28)


def dof_rotations(dof: np.ndarray) -> np.ndarray:
    """Rotation of every hinge (n, 28) -> (n, 28, 3, 3) (Rodrigues with the fixed hinge axes)."""
    s = np.sin(dof)[..., None, None]
    c = np.cos(dof)[..., None, None]
    return np.eye(3) + s * _K + (1.0 - c) * _KK


def body_state(qpos: np.ndarray, qvel: np.ndarray) -> BodyState:
    """Forward kinematics and body velocities from simulator coordinates (see module docstring)."""
    n = qpos.shape[0]
    dof, dq = qpos[:, 7:], qvel[:, 6:]
    r = dof_rotations(dof)
    bs = _BALL[:, 1]
    rx, ry, rz = r[:, bs], r[:, bs + 1], r[:, bs + 2]
    rxy = rx @ ry
    local = np.broadcast_to(np.eye(3), (n, spec.NUM_BODIES, 3, 3)).copy()
    local[:, _BALL[:, 0]] = rxy @ rz
    local[:, _HINGE[:, 0]] = r[:, _HINGE[:, 1]]
    # Angular velocity of each joint in its parent's frame: x axis, then y after Rx, z after Rx Ry.
    w_local = np.zeros((n, spec.NUM_BODIES, 3))
    w_local[:, _BALL[:, 0]] = (
        _AXES[bs] * dq[:, bs, None] + rx[..., :, 1] * dq[:, bs + 1, None] + rxy[..., :, 2] * dq[:, bs + 2, None]
    )
    w_local[:, _HINGE[:, 0]] = _AXES[_HINGE[:, 1]] * dq[:, _HINGE[:, 1], None]

    pos = np.zeros((n, spec.NUM_BODIES, 3))
    rot = np.zeros((n, spec.NUM_BODIES, 3, 3))
    lin = np.zeros((n, spec.NUM_BODIES, 3))
    ang = np.zeros((n, spec.NUM_BODIES, 3))
    pos[:, 0] = qpos[:, :3]
    rot[:, 0] = quat_to_matrix(qpos[:, 3:7])
    lin[:, 0] = qvel[:, :3]
    ang[:, 0] = np.einsum("nij,nj->ni", rot[:, 0], qvel[:, 3:6])
    for ids in _LEVELS:
        par = spec.PARENTS[ids]
        rp = rot[:, par]
        arm = np.einsum("nbij,bj->nbi", rp, spec.OFFSETS[ids])
        pos[:, ids] = pos[:, par] + arm
        rot[:, ids] = rp @ local[:, ids]
        lin[:, ids] = lin[:, par] + np.cross(ang[:, par], arm)
        ang[:, ids] = ang[:, par] + np.einsum("nbij,nbj->nbi", rp, w_local[:, ids])
    return BodyState(pos, rot, lin, ang, local[:, JOINT_BODY_IDS], dof, dq)


def heading_cos_sin(root_rot: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """cos and sin (n,) of the root's heading (yaw of its x axis on the ground plane)."""
    x = root_rot[:, 0, 0]
    y = root_rot[:, 1, 0]
    norm = np.maximum(np.hypot(x, y), 1e-9)
    return x / norm, y / norm


def to_heading(c: np.ndarray, s: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Rotate world vectors v (n, ..., 3) by minus the heading (c, s of shape (n,))."""
    shape = (-1,) + (1,) * (v.ndim - 2)
    c = c.reshape(shape)
    s = s.reshape(shape)
    out = np.empty_like(v)
    out[..., 0] = c * v[..., 0] + s * v[..., 1]
    out[..., 1] = -s * v[..., 0] + c * v[..., 1]
    out[..., 2] = v[..., 2]
    return out


def tan_norm_in_heading(c: np.ndarray, s: np.ndarray, rot: np.ndarray) -> np.ndarray:
    """6-D encoding (n, ..., 6) of world rotations (n, ..., 3, 3) seen from the heading frame."""
    return np.concatenate([to_heading(c, s, rot[..., :, 0]), to_heading(c, s, rot[..., :, 2])], axis=-1)


def _heading_into(out: np.ndarray, c: np.ndarray, s: np.ndarray, v: np.ndarray) -> None:
    """`to_heading` of v (n, k, 3) written into out (n, k, 3), e.g. a float32 view of a frame."""
    c = c[:, None]
    s = s[:, None]
    out[..., 0] = c * v[..., 0] + s * v[..., 1]
    out[..., 1] = -s * v[..., 0] + c * v[..., 1]
    out[..., 2] = v[..., 2]


def _tan_norm_vectors(out: np.ndarray, rot: np.ndarray) -> None:
    """The two columns of rotations (n, k, 3, 3) that the tan-norm keeps, into out (n, 2k, 3)."""
    pairs = out.reshape(out.shape[0], out.shape[1] // 2, 2, 3)
    pairs[:, :, 0] = rot[..., :, 0]
    pairs[:, :, 1] = rot[..., :, 2]


_NB = spec.NUM_BODIES


def policy_obs(body_pos: np.ndarray, body_rot: np.ndarray, body_lin_vel: np.ndarray, body_ang_vel: np.ndarray) -> np.ndarray:
    """The 223-d policy / critic observation (n, 223) from world body states (n, 15, ...).

    Everything after the root height is 74 vectors in the heading frame, so they are gathered
    into one (n, 74, 3) array and turned once, straight into the float32 output.
    """
    n = body_pos.shape[0]
    c, s = heading_cos_sin(body_rot[:, 0])
    v = np.empty((n, 74, 3))
    v[:, : _NB - 1] = body_pos[:, 1:] - body_pos[:, :1]
    _tan_norm_vectors(v[:, _NB - 1 : 3 * _NB - 1], body_rot)
    v[:, 3 * _NB - 1 : 4 * _NB - 1] = body_lin_vel
    v[:, 4 * _NB - 1 :] = body_ang_vel
    out = np.empty((n, OBS_DIM), np.float32)
    out[:, 0] = body_pos[:, 0, 2]
    _heading_into(out[:, 1:].reshape(n, 74, 3), c, s, v)
    return out


def joint_rotations(dof_pos: np.ndarray) -> np.ndarray:
    """Local rotations (n, 12, 3, 3) of the 12 jointed bodies from hinge angles (n, 28)."""
    return kinematics.local_rotations(dof_pos)[:, JOINT_BODY_IDS]


def amp_frame(
    root_pos: np.ndarray, root_rot: np.ndarray, root_lin_vel: np.ndarray, root_ang_vel: np.ndarray,
    joint_rot: np.ndarray, dof_vel: np.ndarray, key_pos: np.ndarray,
) -> np.ndarray:
    """The 125-d motion frame (n, 125).

    root_pos (n, 3), root_rot (n, 3, 3), root velocities (n, 3) world frame, joint_rot (n, 12, 3, 3)
    local, dof_vel (n, 28), key_pos (n, 4, 3) world positions of the hands and feet.
    """
    n = root_pos.shape[0]
    c, s = heading_cos_sin(root_rot)
    out = np.empty((n, AMP_DIM), np.float32)
    out[:, 0] = root_pos[:, 2]
    # The heading-frame parts, as vectors: root tan-norm (2), velocities (2), hands and feet (4).
    v = np.empty((n, 8, 3))
    _tan_norm_vectors(v[:, :2], root_rot[:, None])
    v[:, 2] = root_lin_vel
    v[:, 3] = root_ang_vel
    v[:, 4:] = key_pos - root_pos[:, None]
    h = np.empty((n, 8, 3))
    _heading_into(h, c, s, v)
    out[:, 1:13] = h[:, :4].reshape(n, 12)
    _tan_norm_vectors(out[:, 13:85].reshape(n, 24, 3), joint_rot)
    out[:, 85:113] = dof_vel
    out[:, AMP_KEY_POS] = h[:, 4:].reshape(n, 12)
    return out


def frames_from_body_state(st: BodyState) -> tuple[np.ndarray, np.ndarray]:
    """(policy obs (n, 223), motion frame (n, 125)) of simulator states."""
    obs = policy_obs(st.body_pos, st.body_rot, st.body_lin_vel, st.body_ang_vel)
    amp = amp_frame(
        st.body_pos[:, 0], st.body_rot[:, 0], st.body_lin_vel[:, 0], st.body_ang_vel[:, 0],
        st.joint_rot, st.dof_vel, st.body_pos[:, _KEY],
    )
    return obs, amp


def amp_frame_from_state(state) -> np.ndarray:
    """Motion frames (n, 125) of reference states (`motion.library.MotionState`)."""
    root_rot = quat_to_matrix(state.root_quat)
    return amp_frame(
        state.root_pos, root_rot, state.root_lin_vel, state.root_ang_vel,
        joint_rotations(state.dof_pos), state.dof_vel, state.body_pos[:, _KEY],
    )


def policy_obs_from_state(state) -> np.ndarray:
    """Policy observations (n, 223) of reference states (velocities are the clip's smoothed ones)."""
    return policy_obs(state.body_pos, quat_to_matrix(state.body_quat), state.body_lin_vel, state.body_ang_vel)


def window_times(end_times: np.ndarray, num_frames: int, dt: float) -> np.ndarray:
    """Times (n, K) of K consecutive frames ending at end_times (n,), oldest first."""
    return np.asarray(end_times, dtype=np.float64)[:, None] - dt * np.arange(num_frames - 1, -1, -1)


def demo_windows(lib, clip_ids: np.ndarray, end_times: np.ndarray, num_frames: int, dt: float | None = None) -> np.ndarray:
    """Windows (n, K, 125) of K consecutive reference frames ending at end_times, oldest first.

    Frames are `dt` apart (default: one control step = one library frame, 1 / lib.fps); times before
    a clip's start are clamped to it (the first frame repeats), exactly like an env's history after
    a reference-state reset.
    """
    clip_ids = np.asarray(clip_ids)
    dt = 1.0 / lib.fps if dt is None else dt
    times = window_times(end_times, num_frames, dt)
    st = lib.state(np.repeat(clip_ids, num_frames), times.reshape(-1))
    return amp_frame_from_state(st).reshape(len(clip_ids), num_frames, AMP_DIM)


def qpos_qvel_from_state(state) -> tuple[np.ndarray, np.ndarray]:
    """Simulator coordinates (n, 35), (n, 34) of reference states (root angular velocity to the root frame)."""
    root_rot = quat_to_matrix(state.root_quat)
    qpos = np.concatenate([state.root_pos, state.root_quat, state.dof_pos], axis=-1)
    local_w = np.einsum("nji,nj->ni", root_rot, state.root_ang_vel)
    qvel = np.concatenate([state.root_lin_vel, local_w, state.dof_vel], axis=-1)
    return qpos, qvel


lowest_points = kinematics.lowest_points  # (n, 15) heights of each body's lowest geometry point
