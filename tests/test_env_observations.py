"""Observation functions on hand-built inputs: layout, and invariance to turning and moving the character."""

from __future__ import annotations

import numpy as np

from anyskill_cli.envs import observations as O
from anyskill_cli.envs.resets import rotate_about_z
from anyskill_cli.geometry.rotations import matrix_to_quat
from anyskill_cli.humanoid import spec
from anyskill_cli.motion.library import MotionState


def _random_states(n: int, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    qpos = np.zeros((n, O.NQ))
    qpos[:, :3] = rng.normal(size=(n, 3)) + [0, 0, 1]
    q = rng.normal(size=(n, 4))
    qpos[:, 3:7] = q / np.linalg.norm(q, axis=1, keepdims=True)
    qpos[:, 7:] = rng.uniform(spec.DOF_LOWER, spec.DOF_UPPER, (n, spec.NUM_DOFS))
    return qpos, rng.normal(size=(n, O.NV))


def _motion_state(qpos: np.ndarray, qvel: np.ndarray) -> MotionState:
    st = O.body_state(qpos, qvel)
    return MotionState(
        root_pos=qpos[:, :3], root_quat=qpos[:, 3:7], root_lin_vel=st.body_lin_vel[:, 0], root_ang_vel=st.body_ang_vel[:, 0],
        dof_pos=qpos[:, 7:], dof_vel=qvel[:, 6:], body_pos=st.body_pos, body_quat=matrix_to_quat(st.body_rot),
        body_lin_vel=st.body_lin_vel, body_ang_vel=st.body_ang_vel, contacts=np.zeros((len(qpos), 2), bool),
    )


def test_shapes_and_layout():
    qpos, qvel = _random_states(5)
    obs, amp = O.frames_from_body_state(O.body_state(qpos, qvel))
    assert obs.shape == (5, O.OBS_DIM) and amp.shape == (5, O.AMP_DIM)
    assert obs.dtype == np.float32 and amp.dtype == np.float32
    np.testing.assert_allclose(obs[:, 0], qpos[:, 2], rtol=1e-6)
    np.testing.assert_allclose(amp[:, 0], qpos[:, 2], rtol=1e-6)
    np.testing.assert_allclose(amp[:, 85:113], qvel[:, 6:], rtol=1e-5, atol=1e-6)  # DoF velocities


def test_standing_pose_values():
    qpos = np.zeros((1, O.NQ))
    qpos[0, 2], qpos[0, 3] = 0.9, 1.0
    obs, amp = O.frames_from_body_state(O.body_state(qpos, np.zeros((1, O.NV))))
    # The head sits straight above the root; every body rotation is the identity.
    head = 1 + 3 * (spec.HEAD_ID - 1)
    assert abs(obs[0, head]) < 1e-6 and abs(obs[0, head + 1]) < 1e-6 and obs[0, head + 2] > 0.4
    np.testing.assert_allclose(obs[0, 43:49], [1, 0, 0, 0, 0, 1], atol=1e-6)
    np.testing.assert_allclose(amp[0, 1:7], [1, 0, 0, 0, 0, 1], atol=1e-6)
    assert np.abs(obs[0, 133:]).max() == 0 and np.abs(amp[0, 7:13]).max() == 0


def test_invariant_to_yaw_and_translation():
    qpos, qvel = _random_states(6, seed=1)
    yaw = np.linspace(-3, 3, 6)
    q2, v2 = rotate_about_z(qpos, qvel, yaw)
    q2[:, :2] += [[3.0, -7.0]]
    a = O.frames_from_body_state(O.body_state(qpos, qvel))
    b = O.frames_from_body_state(O.body_state(q2, v2))
    for x, y in zip(a, b):
        np.testing.assert_allclose(x, y, atol=2e-5)
    # The same holds for frames of reference motion built from the same states.
    np.testing.assert_allclose(O.amp_frame_from_state(_motion_state(qpos, qvel)), O.amp_frame_from_state(_motion_state(q2, v2)), atol=2e-5)
    np.testing.assert_allclose(O.policy_obs_from_state(_motion_state(qpos, qvel)), O.policy_obs_from_state(_motion_state(q2, v2)), atol=2e-5)


def test_not_invariant_to_tilt():
    qpos, qvel = _random_states(1, seed=2)
    tilted = qpos.copy()
    tilted[:, 3:7] = [[np.cos(0.2), np.sin(0.2), 0, 0]]
    qpos[:, 3:7] = [[1, 0, 0, 0]]
    a = O.frames_from_body_state(O.body_state(qpos, qvel))[1]
    b = O.frames_from_body_state(O.body_state(tilted, qvel))[1]
    assert np.abs(a[:, 1:7] - b[:, 1:7]).max() > 0.1


def test_motion_frames_equal_sim_frames():
    qpos, qvel = _random_states(4, seed=3)
    sim = O.frames_from_body_state(O.body_state(qpos, qvel))[1]
    np.testing.assert_allclose(O.amp_frame_from_state(_motion_state(qpos, qvel)), sim, atol=1e-5)
    qp2, qv2 = O.qpos_qvel_from_state(_motion_state(qpos, qvel))
    np.testing.assert_allclose(qp2, qpos, atol=1e-12)
    np.testing.assert_allclose(qv2, qvel, atol=1e-12)


def test_lowest_points_match_kinematics():
    from anyskill_cli.humanoid import kinematics

    qpos, qvel = _random_states(3, seed=4)
    st = O.body_state(qpos, qvel)
    np.testing.assert_allclose(O.lowest_points(st.body_pos, st.body_rot), kinematics.lowest_points(st.body_pos, st.body_rot))


def test_window_times_oldest_first():
    t = O.window_times(np.array([1.0, 0.1]), 4, 0.1)
    np.testing.assert_allclose(t, [[0.7, 0.8, 0.9, 1.0], [-0.2, -0.1, 0.0, 0.1]])


def test_hand_speed_of_a_real_wave_matches_body_positions(small_library):
    """play-llc's hand speed, from motion-frame dims, equals the speed of the hands' positions
    relative to the pelvis in the heading frame, computed here from the clip's body positions."""
    import pytest

    from anyskill_cli.geometry.rotations import quat_to_matrix
    from anyskill_cli.humanoid.spec import KEY_BODY_IDS
    from anyskill_cli.llc.evaluation import hand_speed
    from anyskill_cli.motion.library import MotionLibrary

    lib = MotionLibrary.load(small_library)
    k = next(i for i, n in enumerate(lib.names) if "wave" in n)
    dt = 1.0 / 30.0
    t = np.arange(0.0, float(lib.durations[k]), dt)
    st = lib.state(np.full(len(t), k), t)
    frames = O.amp_frame_from_state(st)
    rel = st.body_pos[:, list(KEY_BODY_IDS[:2])] - st.body_pos[:, None, 0]
    c, s = O.heading_cos_sin(quat_to_matrix(st.root_quat))
    x = c[:, None] * rel[..., 0] + s[:, None] * rel[..., 1]  # rotate by -heading
    y = -s[:, None] * rel[..., 0] + c[:, None] * rel[..., 1]
    local = np.stack([x, y, rel[..., 2]], -1)
    lag = 5
    expected = np.linalg.norm(local[lag:] - local[:-lag], axis=-1).mean() / (lag * dt)
    assert hand_speed(frames[:, O.AMP_HANDS], dt, lag) == pytest.approx(expected, rel=1e-4)
    # A tremor of 1 cm at 15 Hz on a held pose: per-frame differences see 0.6 m/s, 5-frame ones far less.
    held = np.repeat(frames[:1, O.AMP_HANDS], 60, axis=0) + 0.01 * (np.arange(60) % 2)[:, None]
    assert hand_speed(held, dt, 1) > 0.5 and hand_speed(held, dt, lag) < 0.15
    assert expected > 0.3  # the clip's hands do move
    assert hand_speed(np.repeat(frames[:1, O.AMP_HANDS], 20, axis=0), dt) == 0.0  # a held pose does not
