"""`projection:RUN_DIR` as a scorer (anyskill_cli.reward.base): image features predicted from states.

    s = load_scorer("projection:runs/finetune_projection/x")
    f = s.encode_states(qpos, eye)     # (N, 35) qpos, (N, 3) or (3,) eye -> (N, D) unit rows, no rendering
    t = s.encode_texts([...])          # the text tower of the scorer it was trained for
    f_true = s.encode_images(images)   # that scorer's own image features (drift checks, play-hlc)

`projection:default` is the projection shipped in the package (`DEFAULT_DIR`, made by `export`):
the shipped controller's states and motions seen through humanoid-clip:default.
`from_states` tells train-hlc to skip rendering. The projection records the scorer it was
trained for (name and version) and loads it for texts and images; when that scorer is not the
same any more (other weights: another version), loading is refused with one line.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import torch

from anyskill_cli.errors import AnyskillError

DEFAULT_DIR = Path(__file__).resolve().parent.parent / "data" / "projection_default"


class ProjectionScorer:
    from_states = True

    def __init__(self, name: str, version: str, net: Any, meta: dict[str, Any], base: Any, path: Path, device: str):
        self.name, self.version, self.net, self.meta, self.base, self.path = name, version, net, meta, base, path
        self.image_version = version
        self.device = device
        self.input = net.arch["input"]
        self.camera = dict(meta["camera"])
        self.image_size = int(meta["scorer"]["image_size"])
        self.feature_dim = int(net.arch["out_dim"])
        self.max_tokens = base.max_tokens
        self.is_random = bool(base.is_random)

    @torch.no_grad()
    def encode_states(self, qpos: np.ndarray, eye: np.ndarray) -> torch.Tensor:
        """(N, 35) qpos seen from `eye` ((N, 3) or (3,)) -> (N, D) unit predicted image features (CPU float32)."""
        from anyskill_cli.projection.inputs import state_inputs
        from anyskill_cli.projection.model import unit

        x = torch.from_numpy(state_inputs(self.input, qpos, eye)).to(self.device)
        return unit(self.net(x)).float().cpu()

    def encode_images(self, images: np.ndarray) -> torch.Tensor:
        return self.base.encode_images(images)

    def encode_texts(self, texts: list[str]) -> torch.Tensor:
        return self.base.encode_texts(texts)

    def count_tokens(self, text: str) -> int:
        return self.base.count_tokens(text)


def load_net(tensors: dict[str, Any], meta: dict[str, Any], device: str = "cpu") -> Any:
    """The network of a projection checkpoint, rebuilt from its JSON description (eval mode)."""
    from anyskill_cli.projection.model import ProjectionNet

    net = ProjectionNet(meta["arch"])
    net.load_state_dict(tensors["networks"]["projection"])
    return net.to(device).eval().requires_grad_(False)


def load_projection(spec: str, device: str = "cpu") -> ProjectionScorer:
    import hashlib

    from anyskill_cli.reward.base import load_scorer, same_image_features, scorer_record
    from anyskill_cli.runs import checkpoint

    if not spec:
        raise AnyskillError("--reward-model projection:RUN_DIR: name the finetune-projection run, e.g. "
                            "projection:runs/finetune_projection/x")
    where = DEFAULT_DIR if spec == "default" else spec
    try:
        tensors, meta = checkpoint.load(where, "projection")
    except AnyskillError as exc:
        raise AnyskillError(f"--reward-model projection:{spec}: {exc}") from None
    path = checkpoint.resolve(where, "projection")
    want = meta["scorer"]
    if str(want.get("name", "")).startswith("projection:"):
        raise AnyskillError(f"{path.with_suffix('.json')}: a projection of a projection; train it on data of an image scorer")
    base = load_scorer(want["name"], device)
    if not same_image_features(want, scorer_record(base)):
        raise AnyskillError(f"{path.with_suffix('.json')}: the projection was trained for {want['name']} version "
                            f"{want.get('version')} (image tower {want.get('image_version')}), but {base.name} is version "
                            f"{base.version} (image tower {base.image_version}) here; use the scorer it was trained "
                            "for, or collect data with this one and fine-tune (--init) on it")
    net = load_net(tensors, meta, device)
    version = f"{hashlib.sha256(path.read_bytes()).hexdigest()[:16]}+{base.version}"
    return ProjectionScorer(f"projection:{spec}", version, net, meta, base, path, device)


def export(run: str | Path, out: str | Path) -> Path:
    """Write a finetune-projection run's network as an inference-only folder (`out/latest.pt|json`,
    no optimizer or shuffling state, and a model card), loadable as `projection:OUT`."""
    import json

    from anyskill_cli.runs import checkpoint

    tensors, meta = checkpoint.load(run, "projection")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    keep = {k: tensors[k] for k in ("networks", "mean_feature", "schema") if k in tensors}
    tmp = out / "latest.pt.tmp"
    torch.save(keep, tmp)
    tmp.replace(out / "latest.pt")
    meta = _without_machine_paths(meta)
    (out / "latest.json").write_text(json.dumps(meta, indent=1) + "\n")
    cmd = checkpoint.resolve(run, "projection").parent.parent / "command.txt"
    (out / "README.md").write_text(model_card(meta, cmd.read_text().strip() if cmd.is_file() else ""))
    return out / "latest.pt"


def _without_machine_paths(meta: dict[str, Any]) -> dict[str, Any]:
    """A run's metadata with no absolute path of this machine: data folders by name, the init and
    output by their last two parts (`oldproj/latest.pt`), relative paths as they were."""
    def short(p: Any, parts: int) -> Any:
        return "/".join(Path(p).parts[-parts:]) if isinstance(p, str) and Path(p).is_absolute() else p

    meta = dict(meta)
    data = meta.get("data")
    if isinstance(data, dict) and data.get("paths"):
        meta["data"] = dict(data, paths=[Path(p).name for p in data["paths"]])
    meta["init"] = short(meta.get("init", ""), 2)
    if isinstance(meta.get("config"), dict):
        c = dict(meta["config"])
        c["data"] = [short(p, 1) for p in c.get("data", [])]
        for key in ("init", "resume", "out"):
            c[key] = short(c.get(key, ""), 2)
        meta["config"] = c
    return meta


def model_card(meta: dict[str, Any], command: str = "") -> str:
    """A short description of an exported projection: what it predicts, from what data, how well."""
    arch, sc, data, cnt = meta["arch"], meta["scorer"], meta.get("data", {}), meta.get("counters", {})
    held = meta.get("heldout") or {}
    lines = [
        "# State projection — model card", "",
        f"Predicts the image feature that {sc['name']} (version {sc.get('version')}, image tower "
        f"{sc.get('image_version')}) gives a rendered frame "
        f"of the humanoid, from the simulator state and the camera eye, so `train-hlc --reward-model "
        "projection:...` renders nothing.", "",
        f"- Network: input `{arch['input']}` ({arch['in_dim']} values), hidden {arch['hidden']}, "
        f"output {arch['out_dim']} (unit-normalised).",
        f"- Data: {data.get('train_records', '?')} training records, {data.get('heldout_records', '?')} held out "
        f"({len(data.get('heldout_groups', []))} whole clips or rollouts).",
        f"- Training: {cnt.get('update', '?')} updates, {float(cnt.get('seconds', 0)) / 60:.1f} minutes.",
    ]
    if held:
        lines.append(f"- Held out: cosine to the true feature {held.get('cosine', float('nan')):.3f}, within-batch "
                     f"top-1 {held.get('top1', float('nan')):.2f} (chance {held.get('top1_chance', float('nan')):.3f}), "
                     f"correlation of predicted and true text similarity {held.get('sim_corr', float('nan')):.2f}.")
    if command:
        lines += ["", "Trained with:", "", "    " + command]
    return "\n".join(lines) + "\n"
