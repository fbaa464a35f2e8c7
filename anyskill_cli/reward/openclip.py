"""OpenCLIP as a scorer: `openclip:MODEL/PRETRAINED` (real weights) and `openclip-random:MODEL` (tests).

Weights are never downloaded here. `find_weights` looks, in order, at an explicit path
(`ANYSKILL_CLIP_WEIGHTS`, set by `--clip-weights`), OpenCLIP's own cache (`~/.cache/clip`) and the
Hugging Face hub cache (`HF_HUB_CACHE`, `HF_HOME/hub`, `~/.cache/huggingface/hub`) for the files
OpenCLIP's pretrained table names; the check touches only the file system (milliseconds). When
nothing is found, loading stops with one line saying what is missing, where it looked and what to
do, before anything heavy starts. Random weights are only ever used under the `openclip-random`
name, whose outputs say so.

Preprocessing is CLIP's standard one (the published AnySkill code fed raw 0-255 pixels): resize
the short side to the model's size (bicubic, antialiased), centre crop, scale to [0, 1],
normalise with CLIP's mean and std. `preprocess` does it on a uint8 batch in torch.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path
from typing import Any

import numpy as np

from anyskill_cli.config import cpu_has_bf16
from anyskill_cli.errors import AnyskillError
from anyskill_cli.reward.base import unit_rows

CLIP_MEAN = (0.48145466, 0.4578275, 0.40821073)
CLIP_STD = (0.26862954, 0.26130258, 0.27577711)
WEIGHT_FILES = ("open_clip_model.safetensors", "open_clip_pytorch_model.bin")
TINY_CONFIG = Path(__file__).resolve().parent.parent / "data" / "openclip"  # anyskill-tiny.json


def preprocess(images: np.ndarray, size: int, mean=CLIP_MEAN, std=CLIP_STD):
    """(N, H, W, 3) uint8 -> (N, 3, size, size) float32: resize short side, centre crop, normalise."""
    import torch
    from torch.nn import functional as F

    x = torch.as_tensor(np.ascontiguousarray(images)).permute(0, 3, 1, 2).float() / 255.0
    h, w = x.shape[-2:]
    if min(h, w) != size:
        s = size / min(h, w)
        x = F.interpolate(x, size=(max(size, round(h * s)), max(size, round(w * s))), mode="bicubic",
                          align_corners=False, antialias=True).clamp(0.0, 1.0)
        h, w = x.shape[-2:]
    top, left = (h - size) // 2, (w - size) // 2
    x = x[..., top:top + size, left:left + size]
    m = torch.tensor(mean).view(1, 3, 1, 1)
    sd = torch.tensor(std).view(1, 3, 1, 1)
    return (x - m) / sd


def _cache_dirs() -> list[Path]:
    home = Path.home()
    dirs = [Path(os.environ["HF_HUB_CACHE"])] if os.environ.get("HF_HUB_CACHE") else []
    if os.environ.get("HF_HOME"):
        dirs.append(Path(os.environ["HF_HOME"]) / "hub")
    dirs += [home / ".cache" / "huggingface" / "hub", home / ".cache" / "clip"]
    return dirs


def _hub_weights(d: Path, hub: str, looked: list[str]) -> Path | None:
    """The newest OpenCLIP weights file of Hugging Face repo `hub` ("org/name") in cache folder `d`."""
    if "/" not in hub:
        return None
    org, name = hub.split("/", 1)
    repo = d / f"models--{org}--{name}"
    looked.append(str(repo))
    for f in WEIGHT_FILES:
        hits = sorted(repo.glob(f"snapshots/*/{f}"))
        if hits:
            return hits[-1]
    return None


def find_weights(model: str, pretrained: str) -> tuple[Path | None, list[str]]:
    """The local weights file of OpenCLIP's (model, pretrained) and the places looked at."""
    looked: list[str] = []
    explicit = os.environ.get("ANYSKILL_CLIP_WEIGHTS")
    if explicit:
        looked.append(explicit)
        return (Path(explicit), looked) if Path(explicit).is_file() else (None, looked)
    import open_clip

    cfg = open_clip.get_pretrained_cfg(model, pretrained) or {}
    if not cfg:
        raise AnyskillError(f"--reward-model openclip:{model}/{pretrained}: OpenCLIP has no pretrained weights of that "
                            f"name (see `python -c \"import open_clip; print(open_clip.list_pretrained())\"`)")
    hub = (cfg.get("hf_hub") or "").strip("/")
    url_name = Path(cfg.get("url") or "").name
    for d in _cache_dirs():
        hit = _hub_weights(d, hub, looked) if hub else None
        if hit is not None:
            return hit, looked
        if url_name:
            looked.append(str(d / url_name))
            if (d / url_name).is_file():
                return d / url_name, looked
    return None, looked


DEFAULT_HUB = "laion/CLIP-ViT-B-32-laion2B-s34B-b79K"  # where OpenCLIP's table puts the default's weights


def default_weights_status() -> str:
    """Where the default scorer's weights are, or that they are missing: file system only, no
    OpenCLIP import (for `anyskill info`)."""
    explicit = os.environ.get("ANYSKILL_CLIP_WEIGHTS")
    if explicit:
        return f"{explicit} (ANYSKILL_CLIP_WEIGHTS)" + ("" if Path(explicit).is_file() else ": missing")
    for d in _cache_dirs():
        hit = _hub_weights(d, DEFAULT_HUB, [])
        if hit is not None:
            return str(hit)
    return ("missing (pass --clip-weights PATH, or use --reward-model humanoid-clip:default, which ships "
            "with anyskill)")


def _file_hash(path: Path, limit: int = 1 << 24) -> str:
    """sha256 of the first 16 MiB and the size: identifies a weights file in milliseconds."""
    h = hashlib.sha256()
    with path.open("rb") as f:
        h.update(f.read(limit))
    return f"{h.hexdigest()[:16]}-{path.stat().st_size}"


class OpenCLIPScorer:
    """A loaded OpenCLIP model behind the `reward.base.Scorer` interface."""

    def __init__(self, name: str, model: Any, tokenizer: Any, version: str, is_random: bool,
                 device: str = "cpu", precision: str = "auto"):
        import torch

        self.name, self.version, self.is_random = name, version, is_random
        self.image_version = version
        self.model = model.to(device).eval()
        self.tokenizer = tokenizer
        self.device = device
        size = model.visual.image_size
        self.image_size = int(size[0] if isinstance(size, (tuple, list)) else size)
        self.feature_dim = int(model.text_projection.shape[1])
        self.max_tokens = int(getattr(tokenizer, "context_length", 77))
        mean = getattr(model.visual, "image_mean", None) or CLIP_MEAN
        std = getattr(model.visual, "image_std", None) or CLIP_STD
        self.mean, self.std = tuple(mean), tuple(std)
        if precision == "auto":
            precision = "fp16" if device.startswith("cuda") else ("bf16" if cpu_has_bf16() else "fp32")
        self.precision = precision
        self._torch = torch

    def _autocast(self):
        t = self._torch
        if self.precision == "fp32":
            return t.autocast("cpu", enabled=False)
        dev = "cuda" if self.device.startswith("cuda") else "cpu"
        return t.autocast(dev, dtype=t.bfloat16 if self.precision == "bf16" else t.float16)

    def encode_images(self, images: np.ndarray, batch: int = 64):
        t = self._torch
        feats = []
        with t.no_grad(), self._autocast():
            for i in range(0, len(images), batch):
                x = preprocess(images[i:i + batch], self.image_size, self.mean, self.std).to(self.device)
                feats.append(self.model.encode_image(x).float())
        return unit_rows(t.cat(feats)).cpu() if feats else t.zeros(0, self.feature_dim)

    def encode_texts(self, texts: list[str]):
        t = self._torch
        with t.no_grad():
            tok = self.tokenizer(list(texts)).to(self.device)
            return unit_rows(self.model.encode_text(tok).float()).cpu()

    def count_tokens(self, text: str) -> int:
        from anyskill_cli.prompts.tokens import count_tokens

        return count_tokens(text)


def _split(spec: str, flag: str) -> tuple[str, str]:
    model, _, pretrained = spec.partition("/")
    if not model or not pretrained:
        raise AnyskillError(f"--reward-model {flag}:{spec}: expected MODEL/PRETRAINED, e.g. openclip:ViT-B-32/laion2b_s34b_b79k")
    return model, pretrained


def load(spec: str, device: str = "cpu", precision: str = "auto") -> OpenCLIPScorer:
    """`openclip:MODEL/PRETRAINED` from local weights only; a one-line error when they are missing."""
    model_name, pretrained = _split(spec, "openclip")
    if model_name == "anyskill-tiny":
        register_tiny()
    path, looked = find_weights(model_name, pretrained)
    if path is None:
        raise AnyskillError(
            f"--reward-model openclip:{spec}: the OpenCLIP weights are not on this machine (looked in "
            f"{'; '.join(looked)}); pass --clip-weights PATH to the file (open_clip_model.safetensors or "
            "open_clip_pytorch_model.bin), or train without them with --reward-model humanoid-clip:default")
    import open_clip

    try:
        model = open_clip.create_model(model_name, pretrained=str(path), device="cpu")
    except Exception as exc:  # a damaged or foreign file
        raise AnyskillError(f"{path}: cannot load as OpenCLIP {model_name} weights ({type(exc).__name__}: {exc})") from None
    return OpenCLIPScorer(f"openclip:{spec}", model, open_clip.get_tokenizer(model_name), _file_hash(path),
                          False, device, precision)


def register_tiny() -> None:
    """Make OpenCLIP know `anyskill-tiny`: a 2-layer CLIP at 64 px for tests of the loading code."""
    import open_clip

    if "anyskill-tiny" not in open_clip.list_models():
        open_clip.add_model_config(TINY_CONFIG)


def load_random(spec: str, device: str = "cpu", precision: str = "auto", seed: int = 0) -> OpenCLIPScorer:
    """`openclip-random:MODEL`: randomly initialised weights, for tests and benchmarks only."""
    import open_clip
    import torch

    model_name = spec or "anyskill-tiny"
    if model_name == "anyskill-tiny":
        register_tiny()
    if model_name not in open_clip.list_models():
        raise AnyskillError(f"--reward-model openclip-random:{spec}: unknown OpenCLIP model (e.g. ViT-B-32, anyskill-tiny)")
    state = torch.get_rng_state()
    torch.manual_seed(seed)
    try:
        model = open_clip.create_model(model_name, pretrained=None, device="cpu")
    finally:
        torch.set_rng_state(state)
    return OpenCLIPScorer(f"openclip-random:{model_name}", model, open_clip.get_tokenizer(model_name),
                          f"random-seed{seed}", True, device, precision)
