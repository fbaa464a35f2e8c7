"""The trained low-level controller as a frozen policy: no training code, no optimiser.

    llc = FrozenLLC.load("runs/llc")            # a train-llc run directory, checkpoint, or "default"
    z = llc.encode(windows)                     # (B, 60, 125) motion windows -> (B, Z) unit latents
    a = llc.act(obs, z)                         # (N, 223) observations, (N, Z) latents -> (N, 28) actions

Used by train-hlc (the high-level policy's actions are latents handed to this), play-llc, the
snapshot judge, crosscheck and eval. Networks are rebuilt from the checkpoint's JSON description.
`load("default")` loads the controller shipped with the package (see `DEFAULT_DIR`).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch

from anyskill_cli.errors import AnyskillError

DEFAULT_DIR = Path(__file__).resolve().parent.parent / "data" / "llc_default"


def resolve_llc(path: str | Path) -> Path:
    """'default' -> the shipped controller's checkpoint; anything else -> its .pt path."""
    from anyskill_cli.runs.checkpoint import resolve

    if str(path) == "default":
        ckpt = DEFAULT_DIR / "policy.pt"
        if not ckpt.is_file():
            raise AnyskillError(f"'default': this installation has no shipped controller ({ckpt} is missing); "
                                "train one with `anyskill train-llc` and pass its run directory")
        return ckpt
    return resolve(path, "llc")


@dataclass
class FrozenLLC:
    actor: torch.nn.Module
    encoder: torch.nn.Module
    obs_norm: torch.nn.Module
    amp_norm: torch.nn.Module
    meta: dict[str, Any]
    path: Path | None = None
    device: str = "cpu"

    @classmethod
    def load(cls, path: str | Path, device: str = "cpu") -> "FrozenLLC":
        """Rebuild actor, encoder and normalisers from a checkpoint; eval mode, no gradients."""
        from anyskill_cli.llc.networks import build
        from anyskill_cli.rl.normalizer import RunningNorm
        from anyskill_cli.runs.checkpoint import load

        ckpt = resolve_llc(path)
        tensors, meta = load(ckpt, "llc")
        arch = meta["arch"]
        actor, encoder = build("actor", arch["actor"]), build("encoder", arch["encoder"])
        actor.load_state_dict(tensors["networks"]["actor"])
        encoder.load_state_dict(tensors["networks"]["encoder"])
        obs_norm = RunningNorm(arch["actor"]["obs_dim"])
        amp_norm = RunningNorm(arch["encoder"]["amp_dim"])
        obs_norm.load_state_dict(tensors["normalizers"]["obs"])
        amp_norm.load_state_dict(tensors["normalizers"]["amp"])
        mods = [m.to(device).eval().requires_grad_(False) for m in (actor, encoder, obs_norm, amp_norm)]
        return cls(*mods, meta=meta, path=ckpt, device=device)

    @property
    def latent_dim(self) -> int:
        return int(self.meta["arch"]["encoder"]["latent_dim"])

    @property
    def config(self) -> dict[str, Any]:
        """The saved train-llc config of the run."""
        return self.meta["config"]

    @torch.no_grad()
    def encode(self, windows: np.ndarray | torch.Tensor) -> torch.Tensor:
        """(B, 60, 125) raw motion windows -> (B, Z) unit latents."""
        w = torch.as_tensor(np.asarray(windows), dtype=torch.float32, device=self.device)
        return self.encoder(self.amp_norm(w))

    @torch.no_grad()
    def act(self, obs: np.ndarray | torch.Tensor, z: torch.Tensor, stochastic: bool = False,
            generator: torch.Generator | None = None) -> np.ndarray:
        """(N, 223) observations and (N, Z) latents -> (N, 28) actions (means unless stochastic)."""
        o = self.obs_norm(torch.as_tensor(np.asarray(obs), dtype=torch.float32, device=self.device))
        mean = self.actor(o, z.to(self.device))
        if stochastic:
            mean = mean + torch.randn(mean.shape, generator=generator, device=self.device) * self.actor.log_std.exp()
        return mean.cpu().numpy()
