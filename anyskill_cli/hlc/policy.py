"""A trained high-level policy for rollouts (play-hlc, eval): no optimiser, no training code.

    hlc = FrozenHLC.load("runs/hlc")        # a train-hlc run directory or checkpoint (final or best)
    z = hlc.latents(obs, text_id)           # (N, 223) observations -> (N, Z) unit latents (mean action)
The checkpoint records the low-level controller and scorer it was trained with, the texts and
their cached features.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch


@dataclass
class FrozenHLC:
    policy: torch.nn.Module
    obs_norm: torch.nn.Module
    text_features: torch.Tensor  # (T, D)
    meta: dict[str, Any]
    path: Path

    @classmethod
    def load(cls, path: str | Path, name: str = "latest") -> "FrozenHLC":
        from anyskill_cli.hlc.networks import build
        from anyskill_cli.rl.normalizer import RunningNorm
        from anyskill_cli.runs.checkpoint import load, resolve

        p = Path(path)
        ckpt = p / "checkpoints" / f"{name}.pt" if p.is_dir() and (p / "checkpoints" / f"{name}.pt").is_file() \
            else resolve(p, "hlc")
        tensors, meta = load(ckpt, "hlc")
        policy = build("policy", meta["arch"]["policy"])
        policy.load_state_dict(tensors["networks"]["policy"])
        obs_norm = RunningNorm(meta["env"]["obs_dim"])
        obs_norm.load_state_dict(tensors["normalizers"]["obs"])
        for m in (policy, obs_norm):
            m.eval().requires_grad_(False)
        return cls(policy, obs_norm, tensors["text_features"], meta, ckpt)

    @property
    def texts(self) -> list[str]:
        return list(self.meta["texts"])

    @torch.no_grad()
    def latents(self, obs: np.ndarray, text_id: torch.Tensor, stochastic: bool = False,
                generator: torch.Generator | None = None) -> torch.Tensor:
        x = self.obs_norm(torch.as_tensor(np.asarray(obs), dtype=torch.float32))
        if self.meta["config"].get("general"):
            x = torch.cat([x, self.text_features[text_id]], dim=-1)
        a = self.policy(x)
        if stochastic:
            a = a + torch.randn(a.shape, generator=generator) * self.policy.log_std.exp()
        return torch.nn.functional.normalize(a, dim=-1)
