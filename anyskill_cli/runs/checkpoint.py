"""Self-describing checkpoints: tensors in `<name>.pt`, architecture and config in `<name>.json`.

    <run>/checkpoints/latest.pt|json        resumable: networks, optimiser, normalisers, buffers,
                                            RNG states, counters, env state when the env has one
    <run>/checkpoints/policy_000500.pt|json snapshot: networks and normalisers only
The .pt file is `torch.save` of nested dicts of tensors and plain types (no pickled code) and
loads with `torch.load(weights_only=True)`. `load_policy` rebuilds the actor, encoder and
normalisers from the JSON alone, without any training code.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch

from anyskill_cli.errors import AnyskillError

SCHEMA = "anyskill.llc_checkpoint/1"


def to_saveable(x: Any) -> Any:
    """numpy arrays -> tensors, recursively (torch.save with weights_only-safe types only)."""
    if isinstance(x, np.ndarray):
        return torch.from_numpy(np.ascontiguousarray(x))
    if isinstance(x, np.generic):
        return x.item()
    if isinstance(x, dict):
        return {k: to_saveable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [to_saveable(v) for v in x]
    return x


def to_numpy(x: Any) -> Any:
    """Inverse of `to_saveable` for env states: tensors -> numpy arrays, recursively."""
    if isinstance(x, torch.Tensor):
        return x.numpy()
    if isinstance(x, dict):
        return {k: to_numpy(v) for k, v in x.items()}
    if isinstance(x, list):
        return [to_numpy(v) for v in x]
    return x


def _atomic(path: Path, write) -> None:
    tmp = path.with_name(path.name + ".tmp")
    write(tmp)
    os.replace(tmp, path)


def save(path: str | Path, tensors: dict[str, Any], meta: dict[str, Any]) -> Path:
    """Write `path` (.pt) and its JSON sibling atomically; returns the .pt path."""
    p = Path(path).with_suffix(".pt")
    p.parent.mkdir(parents=True, exist_ok=True)
    payload = dict(tensors, schema=SCHEMA)
    _atomic(p, lambda t: torch.save(payload, t))
    _atomic(p.with_suffix(".json"), lambda t: t.write_text(json.dumps(dict(meta, schema=SCHEMA), indent=2)))
    return p


def resolve(path: str | Path) -> Path:
    """A run directory, its checkpoints/ folder or a .pt/.json file -> the checkpoint's .pt path."""
    p = Path(path)
    if p.is_dir():
        for cand in (p / "checkpoints" / "latest.pt", p / "latest.pt"):
            if cand.is_file():
                return cand
        raise AnyskillError(f"{p}: no checkpoint found (expected checkpoints/latest.pt); pass a train-llc run directory")
    if p.suffix == ".json":
        p = p.with_suffix(".pt")
    if not p.is_file():
        raise AnyskillError(f"{p}: checkpoint not found; pass a train-llc run directory or a .pt file")
    return p


def load(path: str | Path) -> tuple[dict[str, Any], dict[str, Any]]:
    """Read (tensors, meta) and check the schema; tensors load with weights_only=True."""
    p = resolve(path)
    meta_path = p.with_suffix(".json")
    if not meta_path.is_file():
        raise AnyskillError(f"{p}: its description {meta_path.name} is missing; checkpoints come in .pt + .json pairs")
    try:
        meta = json.loads(meta_path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise AnyskillError(f"{meta_path}: not valid JSON ({exc}); the checkpoint description is damaged, "
                            "use another checkpoint of the run") from None
    schema = meta.get("schema") if isinstance(meta, dict) else None
    if schema != SCHEMA:
        raise AnyskillError(f"{meta_path}: checkpoint schema {schema!r} is not {SCHEMA!r}; "
                            "retrain with this version of `anyskill train-llc`")
    try:
        tensors = torch.load(p, map_location="cpu", weights_only=True)
    except Exception as exc:  # a truncated or foreign file
        raise AnyskillError(f"{p}: cannot read this checkpoint ({type(exc).__name__}: {exc})") from None
    return tensors, meta


@dataclass
class Policy:
    """A trained low-level controller for inference: z = encode(window), a = act(obs, z)."""

    actor: torch.nn.Module
    encoder: torch.nn.Module
    obs_norm: torch.nn.Module
    amp_norm: torch.nn.Module
    meta: dict[str, Any]

    @torch.no_grad()
    def encode(self, windows: np.ndarray | torch.Tensor) -> torch.Tensor:
        """(B, 60, 125) raw motion windows -> (B, Z) unit latents."""
        w = torch.as_tensor(np.asarray(windows), dtype=torch.float32)
        return self.encoder(self.amp_norm(w))

    @torch.no_grad()
    def act(self, obs: np.ndarray | torch.Tensor, z: torch.Tensor, stochastic: bool = False) -> np.ndarray:
        """(N, 223) observations and (N, Z) latents -> (N, 28) actions (mean unless stochastic)."""
        o = self.obs_norm(torch.as_tensor(np.asarray(obs), dtype=torch.float32))
        mean = self.actor(o, z)
        if stochastic:
            mean = mean + torch.randn_like(mean) * self.actor.log_std.exp()
        return mean.numpy()


def load_policy(path: str | Path) -> Policy:
    """Rebuild actor, encoder and normalisers from a checkpoint (run dir or file); eval mode."""
    from anyskill_cli.llc.networks import build
    from anyskill_cli.llc.normalizer import RunningNorm

    tensors, meta = load(path)
    arch = meta["arch"]
    actor = build("actor", arch["actor"])
    encoder = build("encoder", arch["encoder"])
    actor.load_state_dict(tensors["networks"]["actor"])
    encoder.load_state_dict(tensors["networks"]["encoder"])
    obs_norm = RunningNorm(arch["actor"]["obs_dim"])
    amp_norm = RunningNorm(arch["encoder"]["amp_dim"])
    obs_norm.load_state_dict(tensors["normalizers"]["obs"])
    amp_norm.load_state_dict(tensors["normalizers"]["amp"])
    for m in (actor, encoder, obs_norm, amp_norm):
        m.eval()
    return Policy(actor, encoder, obs_norm, amp_norm, meta)
