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
    """'default' -> the shipped controller's checkpoint; an exported controller's folder -> its
    policy.pt; anything else (a run directory, a checkpoint) -> its .pt path."""
    from anyskill_cli.runs.checkpoint import resolve

    if str(path) == "default":
        ckpt = DEFAULT_DIR / "policy.pt"
        if not ckpt.is_file():
            raise AnyskillError(f"'default': this installation has no shipped controller ({ckpt} is missing); "
                                "train one with `anyskill train-llc` and pass its run directory")
        return ckpt
    if Path(path).is_dir() and (Path(path) / "policy.pt").is_file() and not (Path(path) / "checkpoints").is_dir():
        return Path(path) / "policy.pt"  # an exported controller (`export`)
    return resolve(path, "llc")


def export(ckpt: str | Path, out: str | Path, motions: str | Path, card: str) -> Path:
    """Write a controller as a self-contained package: `out`/policy.pt|json with the actor, encoder
    and normalisers only (what `FrozenLLC` loads; not resumable), `out`/motions (a copy of its motion
    library, which train-hlc's latent bank and play-llc read) and `out`/README.md (`card`)."""
    import shutil

    from anyskill_cli.runs.checkpoint import load, save

    tensors, meta = load(resolve_llc(ckpt), "llc")
    out = Path(out)
    tmp = out.with_name(out.name + ".partial")
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir(parents=True)
    keep = {"networks": {k: tensors["networks"][k] for k in ("actor", "encoder")},
            "normalizers": {k: tensors["normalizers"][k] for k in ("obs", "amp")}}
    meta = dict(meta, kind="policy", config=dict(meta["config"], motions="motions", out="", resume=""),
                arch={k: meta["arch"][k] for k in ("actor", "encoder")},
                exported_from={"checkpoint": str(ckpt), "motions": str(motions)})
    save(tmp / "policy.pt", keep, meta, kind="llc")
    shutil.copytree(motions, tmp / "motions", ignore=shutil.ignore_patterns("report.json"))
    (tmp / "README.md").write_text(card)
    if out.exists():
        shutil.rmtree(out)
    tmp.rename(out)
    return out / "policy.pt"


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

    @property
    def motions(self) -> str:
        """The motion library it was trained on: as recorded, or beside the checkpoint (an export's)."""
        m = str(self.config.get("motions", ""))
        if m and not Path(m).is_absolute() and self.path is not None and (self.path.parent / m).is_dir():
            return str(self.path.parent / m)
        return m

    @property
    def is_default(self) -> bool:
        return self.path is not None and self.path.resolve().parent == DEFAULT_DIR.resolve()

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
