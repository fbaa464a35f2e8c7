"""Initial states for resets, as simulator coordinates (qpos (n, 35), qvel (n, 34); see observations).

Three kinds (docs/method.md section 4): the default standing pose, reference-state initialisation from a
random clip and time of a motion library, and fall states (collected by the env from random drops,
whose starting states come from `drop_states`).
"""

from __future__ import annotations

import numpy as np

from anyskill_cli.envs.observations import NQ, NV, body_state, lowest_points, qpos_qvel_from_state
from anyskill_cli.humanoid import spec


def yaw_quat(yaw: np.ndarray) -> np.ndarray:
    """Quaternions (n, 4) w, x, y, z of rotations by `yaw` (n,) about the vertical axis."""
    half = 0.5 * np.asarray(yaw, dtype=np.float64)
    return np.stack([np.cos(half), np.zeros_like(half), np.zeros_like(half), np.sin(half)], axis=-1)


def rotate_about_z(qpos: np.ndarray, qvel: np.ndarray, yaw: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Turn whole states by yaw (n,) about the world vertical through the origin."""
    from anyskill_cli.geometry.rotations import quat_mul

    c, s = np.cos(yaw), np.sin(yaw)
    qpos = qpos.copy()
    qvel = qvel.copy()
    x, y = qpos[:, 0].copy(), qpos[:, 1].copy()
    qpos[:, 0], qpos[:, 1] = c * x - s * y, s * x + c * y
    qpos[:, 3:7] = quat_mul(yaw_quat(yaw), qpos[:, 3:7])
    vx, vy = qvel[:, 0].copy(), qvel[:, 1].copy()
    qvel[:, 0], qvel[:, 1] = c * vx - s * vy, s * vx + c * vy  # root angular velocity is local: unchanged
    return qpos, qvel


def standing_states(n: int, rng: np.random.Generator, random_heading: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """The default pose (all hinges 0, the root at spec.SPAWN_HEIGHT) at rest."""
    qpos = np.zeros((n, NQ))
    qpos[:, 2] = spec.SPAWN_HEIGHT
    yaw = rng.uniform(-np.pi, np.pi, n) if random_heading else np.zeros(n)
    qpos[:, 3:7] = yaw_quat(yaw)
    return qpos, np.zeros((n, NV))


def reference_states(lib, n: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(qpos, qvel, clip ids, times) of n random reference states (clip by weight, time uniform)."""
    ids = lib.sample_clips(n, rng)
    times = lib.sample_times(ids, rng)
    qpos, qvel = qpos_qvel_from_state(lib.state(ids, times))
    return qpos, qvel, ids, times


def drop_states(n: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Starts of random drops: random orientation, 5 to 50 cm above the floor, hinges at random within half their range."""
    qpos = np.zeros((n, NQ))
    q = rng.normal(size=(n, 4))
    qpos[:, 3:7] = q / np.linalg.norm(q, axis=1, keepdims=True)
    mid = 0.5 * (spec.DOF_LOWER + spec.DOF_UPPER)
    half = 0.25 * (spec.DOF_UPPER - spec.DOF_LOWER)
    qpos[:, 7:] = mid + half * rng.uniform(-1.0, 1.0, (n, spec.NUM_DOFS))
    # Lift each so that its lowest point starts 5 cm to 0.5 m above the floor (no penetration).
    st = body_state(qpos, np.zeros((n, NV)))
    qpos[:, 2] += rng.uniform(0.05, 0.5, n) - lowest_points(st.body_pos, st.body_rot).min(axis=1)
    return qpos, np.zeros((n, NV))
