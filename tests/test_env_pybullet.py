"""The PyBullet backend: loads the same MJCF, same interface, stands, agrees with MuJoCo on states."""

from __future__ import annotations

import numpy as np

from anyskill_cli.envs import EnvConfig, make_env
from anyskill_cli.envs import observations as O
from anyskill_cli.envs.resets import drop_states


def _env(backend, n=2):
    return make_env(EnvConfig(backend=backend, num_envs=n, num_threads=1, init_ref_prob=0.0, init_fall_prob=0.0, random_heading=False), None)


def test_same_interface_and_standing():
    env = _env("pybullet")
    obs = env.reset()
    assert {k: v.shape for k, v in obs.items()} == {"obs": (2, 223), "amp": (2, 125), "amp_hist10": (2, 10, 125), "amp_hist60": (2, 60, 125)}
    a = np.tile((0.0 - env.action_offset) / env.action_scale, (2, 1))
    for _ in range(45):  # 1.5 s
        obs, reward, done, info = env.step(a)
        assert not done.any()
        assert set(info) >= {"terminated", "timeout", "final_obs", "episode_length"}
    assert (env.backend.qpos[:, 2] > 0.8).all()
    env.close()


def test_states_round_trip_and_match_mujoco_observations():
    q, v = drop_states(3, np.random.default_rng(0))
    v = np.random.default_rng(1).normal(size=v.shape)
    obs = {}
    for backend in ("mujoco", "pybullet"):
        env = _env(backend, 3)
        env.reset()
        env.set_states(np.arange(3), q, v)
        q2, v2 = env.backend.qpos_qvel()
        np.testing.assert_allclose(q2[:, :3], q[:, :3], atol=1e-6)
        np.testing.assert_allclose(np.abs(np.sum(q2[:, 3:7] * q[:, 3:7], 1)), 1.0, atol=1e-6)
        np.testing.assert_allclose(v2, v, atol=1e-5)
        obs[backend] = env.observe()
        env.close()
    np.testing.assert_allclose(obs["mujoco"]["obs"], obs["pybullet"]["obs"], atol=1e-4)
    np.testing.assert_allclose(obs["mujoco"]["amp"], obs["pybullet"]["amp"], atol=1e-4)
    assert O.OBS_DIM == 223
