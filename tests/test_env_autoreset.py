"""The env's auto-reset, as learners rely on it: what info["final_obs"] holds, and fall vs timeout."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("mujoco")

from anyskill_cli.envs import EnvConfig, make_env  # noqa: E402
from anyskill_cli.envs import observations as O  # noqa: E402


def env_of(n: int = 2, **kw):
    base = dict(num_envs=n, num_threads=1, init_ref_prob=0.0, init_fall_prob=0.0, random_heading=False,
                recovery_episode_prob=0.0)
    base.update(kw)
    return make_env(EnvConfig(**base))


def stand(env) -> np.ndarray:
    return np.tile((0.0 - env.action_offset) / env.action_scale, (env.num_envs, 1))


def limp(env) -> None:
    """No PD: the characters collapse."""
    env.model.actuator_gainprm[:, 0] = 0.0
    env.model.actuator_biasprm[:, 1:3] = 0.0
    env.model.dof_damping[6:] = 0.0


def record_stepped_states(env) -> list:
    """Spy on the backend: the full-batch body states read right after each physics step, before resets."""
    seen = []
    original = env.backend.body_state

    def body_state(ids=None):
        st = original(ids)
        if ids is None:
            seen.append(st)
        return st

    env.backend.body_state = body_state
    return seen


def test_final_obs_is_the_state_before_the_reset():
    env = env_of(2, episode_length=6)
    try:
        env.reset()
        a = stand(env)
        a[1] += 0.4  # the two characters move differently, so rows cannot be confused
        seen = record_stepped_states(env)
        prev = None
        for t in range(6):
            prev_hist = None if prev is None else prev["amp_hist60"]
            obs, _, done, info = env.step(a)
            prev = obs
        assert done.all() and info["timeout"].all() and not info["terminated"].any()
        want_obs, want_amp = O.frames_from_body_state(seen[-1])
        final = info["final_obs"]
        np.testing.assert_allclose(final["obs"], want_obs, rtol=1e-6, atol=1e-6)
        np.testing.assert_allclose(final["amp"], want_amp, rtol=1e-6, atol=1e-6)
        # the discriminator's window ends on that frame and continues the episode's own history
        np.testing.assert_allclose(final["amp_hist10"][:, -1], want_amp, rtol=1e-6, atol=1e-6)
        np.testing.assert_allclose(final["amp_hist10"][:, :-1], prev_hist[:, -9:], rtol=1e-6, atol=1e-6)
        # the returned observation is the new episode's: a standing start, its first frame repeated
        assert not np.allclose(obs["obs"], final["obs"])
        np.testing.assert_allclose(obs["amp_hist60"], np.repeat(obs["amp"][:, None], 60, axis=1))
        assert (env.progress == 0).all()
    finally:
        env.close()


def first_fall_step(**kw) -> int:
    env = env_of(1, episode_length=300, **kw)
    try:
        limp(env)
        env.reset()
        for t in range(1, 120):
            _, _, done, info = env.step(np.zeros((1, 28)))
            if done[0]:
                assert info["terminated"][0] and not info["timeout"][0]
                return t
    finally:
        env.close()
    raise AssertionError("a limp character did not fall within 4 s")


def test_a_fall_on_the_timeout_step_counts_as_a_fall():
    t_fall = first_fall_step()
    env = env_of(1, episode_length=t_fall)
    try:
        limp(env)
        env.reset()
        for t in range(1, t_fall + 1):
            _, _, done, info = env.step(np.zeros((1, 28)))
            assert done[0] == (t == t_fall)
        # both rules hold on this step; the episode ended by falling, so no bootstrap from final_obs
        assert info["fallen"][0] and info["terminated"][0] and not info["timeout"][0]
        assert info["episode_length"][0] == t_fall
    finally:
        env.close()
