"""Self-describing checkpoints: tensors in `<name>.pt`, architecture and config in `<name>.json`.

    <run>/checkpoints/latest.pt|json        resumable: networks, optimiser, normalisers, buffers,
                                            RNG states, counters, env state when the env has one
    <run>/checkpoints/policy_000500.pt|json snapshot: networks and normalisers only
The .pt file is `torch.save` of nested dicts of tensors and plain types (no pickled code) and
loads with `torch.load(weights_only=True)`: a file holding pickled code is refused. Each kind of
checkpoint (`KINDS`: llc, hlc, projection, reward_model) has its own schema name, so a checkpoint
of one kind handed where another is expected gets one line saying which it is and what to pass.
Networks are rebuilt from the JSON alone (`llc.policy.FrozenLLC`, `hlc.policy`), without training code.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import numpy as np
import torch

from anyskill_cli.errors import AnyskillError

# kind -> (schema name, the command that makes it)
KINDS: dict[str, tuple[str, str]] = {
    "llc": ("anyskill.llc_checkpoint/1", "anyskill train-llc"),
    "hlc": ("anyskill.hlc_checkpoint/1", "anyskill train-hlc"),
    "projection": ("anyskill.projection_checkpoint/1", "anyskill finetune-projection"),
    "reward_model": ("anyskill.reward_model_checkpoint/1", "anyskill reward-model train"),
}
SCHEMA = KINDS["llc"][0]


def _kind_of(schema: Any) -> str | None:
    return next((k for k, (s, _) in KINDS.items() if s == schema), None)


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


def learner_state(networks: dict, normalizers: dict, opt: Any, gen: torch.Generator, counters: dict,
                  env: Any) -> dict[str, Any]:
    """What every learner saves to continue bit for bit: module states, optimiser, RNGs, counters and,
    when the env can save it, its state. Learners add their own per-env state beside it."""
    state = {
        "networks": {k: m.state_dict() for k, m in networks.items()},
        "normalizers": {k: m.state_dict() for k, m in normalizers.items()},
        "optimizer": opt.state_dict(),
        "rng": {"trainer": gen.get_state(), "torch": torch.get_rng_state()},
        "counters": dict(counters),
    }
    get_state = getattr(env, "get_state", None)
    if callable(get_state):
        state["env_state"] = to_saveable(get_state())
    return state


def restore_modules(state: dict[str, Any], networks: dict, normalizers: dict, gen: torch.Generator) -> None:
    """Load the module states and RNGs of `learner_state` (the optimiser is the caller's: its errors differ)."""
    for k, m in networks.items():
        m.load_state_dict(state["networks"][k])
    for k, m in normalizers.items():
        m.load_state_dict(state["normalizers"][k])
    gen.set_state(state["rng"]["trainer"])
    torch.set_rng_state(state["rng"]["torch"])


def restore_env(env: Any, state: dict[str, Any]) -> bool:
    """Put the env back in its saved state; False when there is none or the env cannot take it."""
    set_state = getattr(env, "set_state", None)
    if "env_state" in state and callable(set_state):
        set_state(to_numpy(state["env_state"]))
        return True
    return False


def atomic_write(path: Path, write) -> None:
    tmp = path.with_name(path.name + ".tmp")
    write(tmp)
    os.replace(tmp, path)


def save(path: str | Path, tensors: dict[str, Any], meta: dict[str, Any], kind: str = "llc") -> Path:
    """Write `path` (.pt) and its JSON sibling atomically; returns the .pt path."""
    schema = KINDS[kind][0]
    p = Path(path).with_suffix(".pt")
    p.parent.mkdir(parents=True, exist_ok=True)
    payload = dict(tensors, schema=schema)
    atomic_write(p, lambda t: torch.save(payload, t))
    atomic_write(p.with_suffix(".json"), lambda t: t.write_text(json.dumps(dict(meta, schema=schema), indent=2)))
    return p


FIT_STATE = "teacher_fit.pt"  # train-llc's teacher fit after its last round: a run stopped before its first checkpoint


def resolve(path: str | Path, kind: str = "llc") -> Path:
    """A run directory, its checkpoints/ folder or a .pt/.json file -> the checkpoint's .pt path."""
    maker = KINDS[kind][1]
    p = Path(path)
    if p.is_dir():
        for cand in (p / "checkpoints" / "latest.pt", p / "latest.pt"):
            if cand.is_file():
                return cand
        if (p / FIT_STATE).is_file():
            raise AnyskillError(f"{p}: stopped during its teacher fit, before the first checkpoint; continue it with "
                                f"`anyskill train-llc --resume {p}`")
        raise AnyskillError(f"{p}: no checkpoint found (expected checkpoints/latest.pt); pass a run directory "
                            f"made by `{maker}`")
    if p.suffix == ".json":
        p = p.with_suffix(".pt")
    if not p.is_file():
        raise AnyskillError(f"{p}: checkpoint not found; pass a run directory made by `{maker}` or its .pt file")
    return p


def load(path: str | Path, kind: str = "llc") -> tuple[dict[str, Any], dict[str, Any]]:
    """Read (tensors, meta) of a checkpoint of `kind` and check its schema; tensors load with
    weights_only=True. One line for each failure: missing, damaged, of another kind, older schema."""
    p = resolve(path, kind)
    want, maker = KINDS[kind]
    meta_path = p.with_suffix(".json")
    if not meta_path.is_file():
        raise AnyskillError(f"{p}: its description {meta_path.name} is missing; checkpoints come in .pt + .json pairs")
    try:
        meta = json.loads(meta_path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise AnyskillError(f"{meta_path}: not valid JSON ({exc}); the checkpoint description is damaged, "
                            "use another checkpoint of the run") from None
    schema = meta.get("schema") if isinstance(meta, dict) else None
    if schema != want:
        other = _kind_of(schema)
        if other is not None:
            raise AnyskillError(f"{p}: this is a {other} checkpoint (made by `{KINDS[other][1]}`); "
                                f"pass one made by `{maker}`")
        raise AnyskillError(f"{meta_path}: checkpoint schema {schema!r} is not {want!r}; "
                            f"retrain with this version of `{maker}`")
    try:
        tensors = torch.load(p, map_location="cpu", weights_only=True)
    except Exception as exc:  # a truncated or foreign file, or one holding pickled code
        first = (str(exc).strip().splitlines() or [""])[0][:160]
        if "weights_only" in str(exc).lower() or "weights only" in str(exc).lower():
            raise AnyskillError(f"{p}: refused: the file holds pickled Python objects, and anyskill loads only "
                                "tensors and plain data from checkpoints; use a checkpoint written by anyskill") from None
        raise AnyskillError(f"{p}: cannot read this checkpoint ({type(exc).__name__}: {first}); the file is damaged "
                            "or not a checkpoint, use another checkpoint of the run") from None
    return tensors, meta
