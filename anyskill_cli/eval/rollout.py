"""One evaluation rollout for every evaluator (play-llc, the snapshot judge, crosscheck, play-hlc, eval).

`rollout(env, act, steps)` resets the env and steps it `steps` times with actions from
`act(t, obs)`, recording what metrics are computed from: qpos (for rendering and motion files),
the motion frames, the applied joint torques, and the env's own fall rule on every step (`info["fallen"]`: a non-foot body
touching the floor below its termination height; envs made by `llc.setup.make_play_env` report it
without resetting). `on_step(t, obs, info)` lets a caller look at each step (e.g. encode windows).
Metrics are pure functions of the recorded `Trajectory`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable

import numpy as np

Act = Callable[[int, dict[str, np.ndarray]], np.ndarray]


@dataclass
class Trajectory:
    """Recorded states after each step, (T, N, ...): T steps, N envs."""

    qpos: np.ndarray | None  # (T, N, 35) float64, or None when not recorded
    amp: np.ndarray  # (T, N, 125) motion frames
    fallen: np.ndarray  # (T, N) bool: the env's fall rule held at that step
    dt: float  # control step (s)
    torques: np.ndarray | None = None  # (T, N, 28) applied joint torques (N m), where the env reports them

    @property
    def fell(self) -> np.ndarray:
        """(N,) bool: fell at some step."""
        return self.fallen.any(axis=0)

    @property
    def upright_share(self) -> np.ndarray:
        """(N,) share of steps on which the fall rule did not hold."""
        return 1.0 - self.fallen.mean(axis=0)

    def first_fall_time(self) -> np.ndarray:
        """(N,) seconds to the first fall, NaN for envs that never fell."""
        hit = self.fallen.argmax(axis=0).astype(float)
        hit[~self.fell] = np.nan
        return (hit + 1.0) * self.dt


def rollout(env: Any, act: Act, steps: int, record_qpos: bool = True,
            on_step: Callable[[int, dict[str, np.ndarray], dict[str, Any]], None] | None = None,
            progress: Any = None) -> Trajectory:
    """Reset `env`, step it `steps` times with `act(t, obs)`; see the module docstring."""
    obs = env.reset()
    n = env.num_envs
    qpos = np.empty((steps, n, 35)) if record_qpos else None
    amp = np.empty((steps, n, env.amp_dim), np.float32)
    fallen = np.zeros((steps, n), dtype=bool)
    backend = getattr(env, "backend", None)
    tau = np.empty((steps, n, env.num_actions), np.float32) if hasattr(backend, "torques") else None
    for t in range(steps):
        obs, _, _, info = env.step(act(t, obs))
        if qpos is not None:
            qpos[t] = env.qpos()
        amp[t] = obs["amp"]
        fallen[t] = info["fallen"]
        if tau is not None:
            tau[t] = backend.torques()
        if on_step is not None:
            on_step(t, obs, info)
        if progress is not None:
            progress.update(1)
    return Trajectory(qpos, amp, fallen, float(env.control_dt), tau)


def latent_policy(llc: Any, z: Any, stochastic: bool = False) -> Act:
    """Actions of a frozen low-level controller holding latents z (N, Z)."""
    return lambda t, obs: llc.act(obs["obs"], z, stochastic)
