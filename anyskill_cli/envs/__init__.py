"""Simulation backends behind one small vectorised interface (`interface.VecEnv`).

    from anyskill_cli.envs import EnvConfig, make_env
    env = make_env(EnvConfig(num_envs=64), motion_lib)   # MuJoCo; backend="pybullet" for PyBullet
    obs = env.reset()
    obs, reward, done, info = env.step(actions)           # actions (N, 28) in [-1, 1]

Reference-motion frames come from the same functions as the env's: `observations.amp_frame_from_state`
and `observations.demo_windows(lib, clip_ids, end_times, K)`.
"""

from __future__ import annotations

from anyskill_cli.envs.config import EnvConfig


def make_env(cfg: EnvConfig, motion_lib=None):
    """Build the vectorised env named by cfg.backend ("mujoco" or "pybullet")."""
    cfg.validate()
    if cfg.backend == "pybullet":
        from anyskill_cli.envs.pybullet_env import make_pybullet_env

        return make_pybullet_env(cfg, motion_lib)
    from anyskill_cli.envs.mujoco_env import make_mujoco_env

    return make_mujoco_env(cfg, motion_lib)


__all__ = ["EnvConfig", "make_env"]
