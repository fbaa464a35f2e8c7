"""humanoid-clip as a `Scorer` (anyskill_cli.reward.base): `humanoid-clip:default` or `humanoid-clip:RUN`.

SPEC is "default" (the model shipped in anyskill_cli/data/humanoid_clip/), a train run directory
(its checkpoints/latest.pt), an exported model folder (model.pt + model.json), or a .pt file
with its .json beside it. The weights are tensors loaded with weights_only=True; the JSON says
how to build the network, so no training code or pickled objects are needed.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import numpy as np

from anyskill_cli.errors import AnyskillError

DEFAULT_DIR = Path(__file__).resolve().parent.parent.parent / "data" / "humanoid_clip"
MODEL_SCHEMA = "anyskill.humanoid_clip.model/1"


def resolve(spec: str) -> tuple[Path, Path]:
    """(weights .pt, description .json) of a model spec; a one-line error for anything else."""
    p = DEFAULT_DIR if spec in ("", "default") else Path(spec)
    hint = ("pass a `anyskill reward-model train` run directory, its checkpoints/latest.pt, or "
            "humanoid-clip:default")
    if p.is_dir():
        for pt in (p / "model.pt", p / "checkpoints" / "latest.pt"):
            if pt.is_file() and pt.with_suffix(".json").is_file():
                return pt, pt.with_suffix(".json")
        raise AnyskillError(f"humanoid-clip:{spec}: {p} is not a reward-model run (no model.pt or checkpoints/latest.pt "
                            f"with its .json); {hint}")
    if p.suffix == ".pt" and p.is_file() and p.with_suffix(".json").is_file():
        return p, p.with_suffix(".json")
    raise AnyskillError(f"humanoid-clip:{spec}: no such reward-model run or checkpoint; {hint}")


def image_tower_version(state: dict, size: int) -> str:
    """A hash of the image tower's tensors (as the fp16 of a shipped model) and its input size:
    what encode_images computes, whatever the text projection and temperature are."""
    h = hashlib.sha256(f"size={size}".encode())
    for k in sorted(k for k in state if k.startswith("image.")):
        v = state[k]
        v = v.half() if v.is_floating_point() else v
        h.update(k.encode())
        h.update(v.detach().cpu().contiguous().numpy().tobytes())
    return h.hexdigest()[:16]


class HumanoidClipScorer:
    """Images and texts -> unit features in humanoid-clip's joint space (torch float32)."""

    is_random = False

    def __init__(self, name: str, weights: Path, meta: dict, device: str = "cpu"):
        import torch

        from anyskill_cli.reward.humanoid_clip.model import HumanoidClip

        self.name = name
        self.meta = meta
        self.device = device
        state = torch.load(weights, weights_only=True, map_location=device)
        state = state.get("model", state)
        self.model = HumanoidClip(meta["arch"]).to(device)
        self.model.load_state_dict({k: v.float() for k, v in state.items()})
        self.model.eval()
        self.version = hashlib.sha256(weights.read_bytes()).hexdigest()[:16]
        self.image_version = image_tower_version(state, int(meta["arch"]["size"]))
        self.image_size = int(meta["arch"]["size"])
        self.feature_dim = int(meta["arch"]["embed_dim"])
        self._text = None  # loaded on first use: image-only users (collect-states) skip its ~15 s import

    @property
    def text(self):
        """The frozen sentence encoder (loaded once, on first use)."""
        if self._text is None:
            from anyskill_cli.reward.humanoid_clip.model import TextTower

            self._text = TextTower(self.device)
        return self._text

    @property
    def max_tokens(self) -> int:
        return self.text.max_tokens

    def encode_images(self, images: np.ndarray):
        import torch

        from anyskill_cli.reward.humanoid_clip.model import preprocess

        imgs = np.asarray(images)
        if imgs.ndim != 4 or imgs.shape[-1] != 3 or imgs.dtype != np.uint8:
            raise ValueError(f"encode_images wants (N, H, W, 3) uint8, got {imgs.shape} {imgs.dtype}")
        with torch.no_grad():
            return self.model.encode_image(preprocess(imgs, self.image_size).to(self.device)).float().cpu()

    def encode_texts(self, texts: list[str]):
        import torch

        with torch.no_grad():
            return self.model.encode_text(self.text.encode(list(texts)).to(self.device)).float().cpu()

    def count_tokens(self, text: str) -> int:
        return self.text.count_tokens(text)


def load_scorer(spec: str, device: str = "cpu") -> HumanoidClipScorer:
    weights, js = resolve(spec)
    try:
        meta = json.loads(js.read_text())
    except json.JSONDecodeError as exc:
        raise AnyskillError(f"{js}: not valid JSON ({exc}); the reward-model run is damaged, train or export it again") from None
    if "arch" not in meta or meta.get("schema") not in (MODEL_SCHEMA, "anyskill.humanoid_clip.checkpoint/1"):
        raise AnyskillError(f"{js}: not a humanoid-clip model description (schema {meta.get('schema')!r}); "
                            "pass a `anyskill reward-model train` run")
    return HumanoidClipScorer(f"humanoid-clip:{spec or 'default'}", weights, meta, device)


def export(run: str | Path, out: str | Path, notes: dict | None = None) -> Path:
    """Write a run's weights as an inference-only model (fp16 tensors + JSON) into `out`."""
    import torch

    weights, js = resolve(str(run))
    meta = json.loads(js.read_text())
    state = torch.load(weights, weights_only=True, map_location="cpu")
    state = state.get("model", state)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    # fp16 halves the shipped size; the cosine similarities move by about 1e-3.
    torch.save({k: (v.half() if v.is_floating_point() else v) for k, v in state.items()}, out / "model.pt")
    data = meta.get("data")
    if isinstance(data, dict) and data.get("path"):  # the data folder by name: no path of this machine in the model
        data = dict(data, path=Path(data["path"]).name)
    desc = {"schema": MODEL_SCHEMA, "arch": meta["arch"], "captioner_version": meta.get("captioner_version"),
            "text_encoder": meta.get("text_encoder"), "step": meta.get("step"), "data": data,
            "train_config": meta.get("config"), **(notes or {})}
    (out / "model.json").write_text(json.dumps(desc, indent=1) + "\n")
    return out / "model.pt"
