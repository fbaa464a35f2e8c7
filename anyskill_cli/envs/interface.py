"""The vectorised environment interface that learners see (they never import a simulator).

Shapes use N = number of environments. Arrays are numpy float32 unless stated.

    obs = env.reset()                       # dict, see OBS_SPEC; resets all N envs
    obs, reward, done, info = env.step(a)   # a: (N, 28) in [-1, 1]
        reward: (N,) float32 (the env's own task reward; 0 for pure imitation)
        done:   (N,) bool  episode ended this step (termination OR timeout); those envs are
                already reset and `obs` holds their first observation of the new episode
        info["terminated"]: (N,) bool  fell (no bootstrap)
        info["timeout"]:    (N,) bool  hit the episode length (bootstrap from info["final_obs"])
        info["final_obs"]:  "obs", "amp" and "amp_hist10" (N, ...) before the auto-reset (no
                            60-frame history: nothing bootstraps from it, and leaving it out saves
                            a full copy of it on each step with a reset)
        info["episode_length"]: (N,) int  steps taken in the episode that just ended (valid where done)
    env.reset_idx(ids)                      # reset a subset; returns nothing (obs via env.observe())
    env.observe() -> dict                   # current observation dict

OBS_SPEC (key: shape):
    "obs":            (N, 223)      policy / critic observation (heading frame)
    "amp":            (N, 125)      current motion frame
    "amp_hist10":     (N, 10, 125)  last 10 motion frames, oldest first (discriminator input)
    "amp_hist60":     (N, 60, 125)  last 60 motion frames, oldest first (encoder input)

Attributes: num_envs, num_actions (28), obs_dim (223), amp_dim (125), control_dt (1/30 s),
episode_length (control steps).
"""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np

OBS_DIM = 223
AMP_DIM = 125
NUM_ACTIONS = 28
DISC_FRAMES = 10
ENC_FRAMES = 60


class VecEnv(Protocol):
    num_envs: int
    num_actions: int
    obs_dim: int
    amp_dim: int
    control_dt: float
    episode_length: int

    def reset(self) -> dict[str, np.ndarray]: ...

    def reset_idx(self, ids: np.ndarray) -> None: ...

    def observe(self) -> dict[str, np.ndarray]: ...

    def step(self, actions: np.ndarray) -> tuple[dict[str, np.ndarray], np.ndarray, np.ndarray, dict[str, Any]]: ...

    def close(self) -> None: ...
