"""What every user of a low-level controller builds from a run: its demo table and its environment.

`build_demo_table` gives every clip's motion frames at the control rate (from the env's own frame
function); `llc_env_config` / `make_llc_env` the run's EnvConfig and env; `make_play_env` the env
for evaluation rollouts (standing starts, no resets inside a rollout, falls reported, not acted on).
Shared by train-llc, play-llc, the snapshot judge, crosscheck, bench llc and train-hlc.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np
import torch

from anyskill_cli.llc.buffers import DemoTable
from anyskill_cli.llc.config import TrainLLCConfig


def build_demo_table(lib: Any, control_dt: float) -> DemoTable:
    """Every clip's motion frames at the control rate, from the env's own frame function."""
    from anyskill_cli.envs.observations import demo_windows

    frames = []
    for k in range(lib.num_clips):
        times = np.arange(int(np.floor(lib.durations[k] / control_dt + 1e-6)) + 1) * control_dt
        w = demo_windows(lib, np.full(len(times), k), times, 1, dt=control_dt)
        frames.append(torch.from_numpy(np.ascontiguousarray(w[:, 0], dtype=np.float32)))
    return DemoTable(frames, torch.as_tensor(lib.weights), list(lib.names))


def llc_env_config(cfg: TrainLLCConfig, num_envs: int | None = None, **overrides: Any) -> Any:
    """The run's EnvConfig: its [env] settings, the trainer's num_envs, seed and backend, `overrides` last."""
    return dataclasses.replace(cfg.env, num_envs=num_envs or cfg.num_envs, seed=cfg.seed, backend=cfg.backend,
                               **overrides)


def make_llc_env(cfg: TrainLLCConfig, lib: Any, num_envs: int | None = None, **overrides: Any) -> Any:
    """The run's environment through the package factory."""
    from anyskill_cli.envs import make_env

    return make_env(llc_env_config(cfg, num_envs, **overrides), lib)


def make_play_env(saved: dict[str, Any], lib: Any, num_envs: int, steps: int, seed: int, **overrides: Any) -> Any:
    """The run's env for evaluation rollouts: standing starts, no fall states, and no resets inside
    a rollout: a fallen character keeps moving (and keeps being encoded), and the env reports each
    step's falls by its termination rule in info["fallen"] without ending the episode."""
    tcfg = TrainLLCConfig.from_saved(saved)
    tcfg = dataclasses.replace(tcfg, seed=seed).with_env(init_ref_prob=0.0, init_fall_prob=0.0,
                                                         episode_length=steps + 1, recovery_episode_prob=0.0)
    return make_llc_env(tcfg, lib, num_envs=num_envs, terminate=False, **overrides)
