"""The CPU's cores between torch and the simulator while a rollout alternates between them.

torch's OpenMP worker threads keep spinning for a while after each operator, waiting for the next
one, and on a small machine they take the cores from the simulator's threads, which step the envs
right after the policy's forward: on 2 cores the envs stepped at 6,100-6,800 control steps/s
inside train-llc's rollouts against 10,700-11,900 alone. A rollout's forwards are small (one row
per env), so the rollout gives torch one thread and the physics the cores; the update gets them
back. Measured on 2 cores (docs/results/2026-12-24, session 37): train-llc's envs step at
10,500-11,700 control steps/s in its rollouts, and train-hlc's quickstart config runs 1.10x the
control steps per second.
"""

from __future__ import annotations

import contextlib
from typing import Iterator

import torch


@contextlib.contextmanager
def rollout_threads(device: torch.device | str) -> Iterator[None]:
    """torch on one intra-op thread inside (on a CPU device; elsewhere nothing changes), the
    previous count restored after."""
    if torch.device(device).type != "cpu" or torch.get_num_threads() == 1:
        yield
        return
    before = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        yield
    finally:
        torch.set_num_threads(before)
