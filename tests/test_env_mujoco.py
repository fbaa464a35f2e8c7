"""The MuJoCo env: standing, falling, timeouts vs terminations, resets from real clips, kinematic replay."""

from __future__ import annotations

import numpy as np
import pytest

from anyskill_cli.envs import EnvConfig, make_env
from anyskill_cli.envs import observations as O
from anyskill_cli.envs.interface import AMP_DIM, OBS_DIM
from anyskill_cli.humanoid import spec
from anyskill_cli.motion.library import MotionLibrary


def _env(n=2, lib=None, **kw):
    base = dict(num_envs=n, num_threads=1, init_ref_prob=0.0, init_fall_prob=0.0, random_heading=False, recovery_episode_prob=0.0)
    base.update(kw)
    return make_env(EnvConfig(**base), lib)


def _stand_actions(env):
    return np.tile((0.0 - env.action_offset) / env.action_scale, (env.num_envs, 1))


@pytest.fixture(scope="module")
def lib(small_library):
    return MotionLibrary.load(small_library)


def test_interface_and_standing_for_5_seconds():
    env = _env(2)
    obs = env.reset()
    assert obs["obs"].shape == (2, OBS_DIM) and obs["amp"].shape == (2, AMP_DIM)
    assert obs["amp_hist10"].shape == (2, 10, AMP_DIM) and obs["amp_hist60"].shape == (2, 60, AMP_DIM)
    assert (env.num_actions, env.obs_dim, env.amp_dim, env.episode_length) == (28, 223, 125, 300)
    assert env.control_dt == pytest.approx(1 / 30)
    a = _stand_actions(env)
    for _ in range(150):
        obs, reward, done, info = env.step(a)
        assert not done.any()
    assert (env.backend.qpos[:, 2] > 0.8).all()
    np.testing.assert_allclose(obs["amp_hist60"][:, -1], obs["amp"])
    np.testing.assert_allclose(obs["amp_hist10"], obs["amp_hist60"][:, -10:])
    env.close()


def test_zero_torque_drop_terminates_within_1s():
    env = _env(2)
    env.model.actuator_gainprm[:, 0] = 0.0
    env.model.actuator_biasprm[:, 1:3] = 0.0
    env.model.dof_damping[6:] = 0.0  # the PD damping is joint damping
    env.reset()
    ended = np.zeros(2, bool)
    for _ in range(30):
        _, _, done, info = env.step(np.zeros((2, 28)))
        assert not info["timeout"].any()
        assert (done == info["terminated"]).all()
        ended |= info["terminated"]
    assert ended.all()
    env.close()


def test_timeout_is_not_termination_and_final_obs_is_kept():
    env = _env(2, episode_length=10)
    env.reset()
    a = _stand_actions(env)
    for k in range(10):
        obs, _, done, info = env.step(a)
    assert done.all() and info["timeout"].all() and not info["terminated"].any()
    assert (info["episode_length"] == 10).all()
    assert (env.progress == 0).all()
    # final_obs is the state before the auto-reset; the returned obs the new episode's first.
    assert info["final_obs"]["obs"].shape == (2, OBS_DIM)
    np.testing.assert_allclose(obs["amp_hist60"][:, 0], obs["amp_hist60"][:, -1])
    env.close()


def test_recovery_window_delays_termination():
    env = _env(1, recovery_episode_prob=1.0, recovery_steps=20)
    env.model.actuator_gainprm[:, 0] = 0.0
    env.model.actuator_biasprm[:, 1:3] = 0.0
    env.model.dof_damping[6:] = 0.0  # the PD damping is joint damping
    env.reset()
    first = None
    for k in range(60):
        _, _, done, info = env.step(np.zeros((1, 28)))
        if info["recovering"][0] and first is None:
            first = k
        if done[0]:
            break
    assert first is not None and info["terminated"][0] and k >= first + 20
    env.close()


def test_threads_give_the_same_trajectories():
    out = []
    for threads in (1, 2):
        env = _env(4, num_threads=threads, random_heading=True, seed=5)
        env.reset()
        rng = np.random.default_rng(0)
        for _ in range(5):
            obs, *_ = env.step(rng.uniform(-1, 1, (4, 28)))
        out.append(obs["obs"])
        env.close()
    np.testing.assert_array_equal(out[0], out[1])


def test_engine_kinematics_match_numpy_forward_kinematics():
    env = _env(3, random_heading=True)
    env.reset()
    rng = np.random.default_rng(1)
    for _ in range(4):
        env.step(rng.uniform(-1, 1, (3, 28)))
    st = env.backend.body_state()
    q, v = env.backend.qpos_qvel()
    ref = O.body_state(q, v)
    for name in ("body_pos", "body_rot", "body_lin_vel", "body_ang_vel", "joint_rot"):
        np.testing.assert_allclose(getattr(st, name), getattr(ref, name), atol=1e-9, err_msg=name)
    env.close()


@pytest.fixture(scope="module", params=["small", "all_shared_mocap"])
def any_lib(request, lib):
    if request.param == "small":
        return lib
    return MotionLibrary.load(request.getfixturevalue("full_library").out)


def test_reset_from_every_clip_is_valid(any_lib):
    lib = any_lib
    n = lib.num_clips * 3
    env = _env(n, lib)
    ids = np.repeat(np.arange(lib.num_clips), 3)
    times = np.stack([np.zeros(lib.num_clips), lib.durations / 2, lib.durations], 1).reshape(-1)
    qpos, qvel = O.qpos_qvel_from_state(lib.state(ids, times))
    env.reset()
    env.set_states(np.arange(n), qpos, qvel)
    q, v = env.backend.qpos_qvel()
    assert np.isfinite(q).all() and np.isfinite(v).all()
    assert (q[:, 7:] >= spec.DOF_LOWER - 1e-4).all() and (q[:, 7:] <= spec.DOF_UPPER + 1e-4).all()
    st = env.backend.body_state()
    assert O.lowest_points(st.body_pos, st.body_rot).min() > -0.01  # no initial penetration beyond 1 cm
    obs = env.observe()
    assert np.isfinite(obs["obs"]).all() and np.isfinite(obs["amp"]).all()
    env.close()


def test_reference_resets_fill_histories_from_the_clip(lib):
    env = _env(6, lib, init_ref_prob=1.0, seed=2)
    obs = env.reset()
    hist = obs["amp_hist60"]
    # Between frames the clip interpolates positions and angles separately: agreement to ~1 mm.
    np.testing.assert_allclose(hist[:, -1], obs["amp"], atol=2e-3)
    assert np.abs(hist[:, 0] - hist[:, -1]).max() > 1e-3  # the history moves
    obs, _, done, _ = env.step(np.zeros((6, 28)))
    assert np.isfinite(obs["obs"]).all()
    env.close()


def test_kinematic_replay_frames_equal_frames_from_the_file(lib):
    env = _env(lib.num_clips, lib)
    env.reset()
    for t in np.round(np.linspace(0.0, float(lib.durations.min()), 5) * lib.fps) / lib.fps:  # frame times
        state = lib.state(np.arange(lib.num_clips), np.full(lib.num_clips, t))
        qpos, qvel = O.qpos_qvel_from_state(state)
        env.set_states(np.arange(lib.num_clips), qpos, qvel)  # qpos / qvel set, then mj_step1 (forward)
        np.testing.assert_allclose(env.observe()["amp"], O.amp_frame_from_state(state), atol=1e-5)
        st = env.backend.body_state()
        np.testing.assert_allclose(st.body_pos, state.body_pos, atol=1e-5)
    env.close()


def test_demo_windows_match_single_frames(lib):
    ids = np.array([0, lib.num_clips - 1])
    ends = np.array([1.0, 0.05])
    w = O.demo_windows(lib, ids, ends, 10)
    assert w.shape == (2, 10, AMP_DIM)
    np.testing.assert_allclose(w[:, -1], O.amp_frame_from_state(lib.state(ids, ends)), atol=1e-6)
    np.testing.assert_allclose(w[1, 0], O.amp_frame_from_state(lib.state(ids[1:], np.zeros(1)))[0], atol=1e-6)


def test_fall_states_are_collected_and_used():
    env = _env(4, init_fall_prob=1.0, num_fall_states=4, fall_drop_steps=30)
    obs = env.reset()
    assert env.fall_states[0].shape == (4, O.NQ)
    assert (env.recovery == env.cfg.recovery_steps).all()
    assert (env.backend.qpos[:, 2] < 0.6).all()
    assert np.isfinite(obs["obs"]).all()
    env.close()


def test_saved_state_continues_bit_for_bit(small_library):
    from anyskill_cli.motion.library import MotionLibrary

    lib = MotionLibrary.load(small_library)
    env = make_env(EnvConfig(num_envs=3, seed=3, episode_length=20, init_fall_prob=0.0), lib)
    env.reset()
    rng = np.random.default_rng(0)
    acts = rng.uniform(-0.3, 0.3, (40, 3, 28))
    for a in acts[:7]:
        env.step(a)
    snap = env.get_state()
    first = [env.step(a) for a in acts[7:]]
    env.set_state(snap)
    second = [env.step(a) for a in acts[7:]]
    for (o1, _, d1, i1), (o2, _, d2, i2) in zip(first, second):
        np.testing.assert_array_equal(o1["obs"], o2["obs"])
        np.testing.assert_array_equal(o1["amp_hist60"], o2["amp_hist60"])
        np.testing.assert_array_equal(d1, d2)
        np.testing.assert_array_equal(i1["terminated"], i2["terminated"])
    assert any(d.any() for _, _, d, _ in first)  # the window covers resets too
    env.close()


def test_step_frames_and_histories_match_a_naive_recomputation(lib):
    # step computes the frames of the stepped and the restarted characters in one batch and builds
    # new history arrays each step; compare with frames computed afresh and a naively shifted history.
    env = _env(5, lib, init_ref_prob=0.4, init_fall_prob=0.2, num_fall_states=4, fall_drop_steps=20, episode_length=15,
               recovery_episode_prob=0.5, recovery_steps=5, random_heading=True, seed=7)
    obs = env.reset()
    hist = obs["amp_hist60"].copy()
    rng = np.random.default_rng(0)
    held, dones = [], 0
    for t in range(150):
        obs, _, done, info = env.step(rng.uniform(-1, 1, (5, 28)))
        fin = info["final_obs"]
        hist = np.concatenate([hist[:, 1:], fin["amp"][:, None]], axis=1)  # before the auto-reset
        assert set(fin) == {"obs", "amp", "amp_hist10"}
        np.testing.assert_array_equal(fin["amp_hist10"], hist[:, -10:])
        fresh_obs, fresh_amp = O.frames_from_body_state(env.backend.body_state())  # after it
        np.testing.assert_array_equal(obs["obs"], fresh_obs)
        np.testing.assert_array_equal(obs["amp"], fresh_amp)
        np.testing.assert_array_equal(obs["amp_hist60"][~done], hist[~done])
        np.testing.assert_array_equal(fin["obs"][~done], obs["obs"][~done])
        np.testing.assert_array_equal(obs["amp_hist10"], obs["amp_hist60"][:, -10:])
        hist = obs["amp_hist60"].copy()
        dones += int(done.sum())
        if t % 10 == 0 or done.any():
            held.append((obs, {k: v.copy() for k, v in obs.items()}))
            held.append((fin, {k: v.copy() for k, v in fin.items()}))
    assert dones > 20
    for handed_out, copy in held:  # arrays handed out earlier are never modified
        for key in copy:
            np.testing.assert_array_equal(handed_out[key], copy[key])
    env.close()


def test_bench_sim_runs_small_and_reports_alternating_repeats(capsys):
    """`anyskill bench sim` at toy size: positive rates, one speed-up per repeat, the JSON line last."""
    import json

    from anyskill_cli.cli import main

    assert main(["bench", "sim", "--envs", "4", "--steps", "3", "--repeats", "2", "--pybullet-envs", "0"]) == 0
    figures = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    (row,) = figures["rows"]
    assert row["envs"] == 4 and min(row["raw_physics"], row["env_1thread"], row["env_all_cores"]) > 0
    assert len(row["cores_speedup_per_repeat"]) == 2
