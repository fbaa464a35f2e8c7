"""The image-text scorer interface every reward model implements, and the registry that names them.

A scorer maps rendered frames and instructions into one feature space (docs/method.md section 5):

    scorer = load_scorer("openclip:ViT-B-32/laion2b_s34b_b79k")
    f_img = scorer.encode_images(images)   # (N, H, W, 3) uint8 -> (N, D) float32, unit rows
    f_txt = scorer.encode_texts(["raise both arms above the head"])   # (T, D), unit rows
    sim = f_img @ f_txt.T                  # cosine similarities, (N, T)

Names are `KIND:SPEC`. KIND picks a loader from `SCORERS` ("module:function", imported only when
used, so the CLI stays fast); the loader takes (SPEC, device) and returns a `Scorer`. Outside code
can add a kind with `register_scorer`.
"""

from __future__ import annotations

import importlib
from typing import Protocol, runtime_checkable

import numpy as np

from anyskill_cli.errors import AnyskillError


@runtime_checkable
class Scorer(Protocol):
    name: str  # the full KIND:SPEC name it was loaded under
    version: str  # content hash of the weights (or of the seed, for random test scorers)
    # content hash of what encode_images computes (the image tower and its input size): a scorer
    # whose text side was retrained alone keeps it, so image features recorded before stay valid
    image_version: str
    image_size: int  # square side (pixels) of the images it wants; render at this size
    feature_dim: int
    max_tokens: int  # texts longer than this are truncated by its tokenizer
    is_random: bool  # True only for test/benchmark scorers: outputs that used one must say so

    def encode_images(self, images: np.ndarray):  # (N, H, W, 3) uint8 -> torch (N, D) unit rows
        ...

    def encode_texts(self, texts: list[str]):  # -> torch (T, D) unit rows
        ...

    def count_tokens(self, text: str) -> int:
        ...


SCORERS: dict[str, str] = {
    "openclip": "anyskill_cli.reward.openclip:load",
    "openclip-random": "anyskill_cli.reward.openclip:load_random",
    "humanoid-clip": "anyskill_cli.reward.humanoid_clip:load",
    "projection": "anyskill_cli.projection:load",  # features from states (`from_states`), no rendering
}

DEFAULT_SCORER = "openclip:ViT-B-32/laion2b_s34b_b79k"


def register_scorer(kind: str, target: str) -> None:
    """Add (or replace) a scorer kind: `target` is "module:function" taking (spec, device)."""
    SCORERS[kind] = target


def split_name(name: str) -> tuple[str, str]:
    """'kind:spec' -> (kind, spec); a one-line error for an unknown kind."""
    kind, _, spec = name.partition(":")
    if kind not in SCORERS:
        raise AnyskillError(f"--reward-model {name!r}: unknown reward model kind {kind!r} "
                            f"(known: {', '.join(sorted(SCORERS))}; e.g. {DEFAULT_SCORER} or humanoid-clip:default)")
    return kind, spec


def load_scorer(name: str, device: str = "cpu") -> Scorer:
    """Load the scorer `name` ("kind:spec") on `device`."""
    kind, spec = split_name(name)
    module, _, func = SCORERS[kind].partition(":")
    try:
        loader = getattr(importlib.import_module(module), func)
    except ModuleNotFoundError as exc:
        raise AnyskillError(f"--reward-model {name}: the {kind} reward model needs the Python package "
                            f"{exc.name!r}; install it with pip") from None
    return loader(spec, device)


def scorer_record(scorer: Scorer, image_size: int | None = None) -> dict:
    """What a file says about the scorer that made its image features (name, versions, size)."""
    return {"name": scorer.name, "version": scorer.version, "image_version": scorer.image_version,
            "feature_dim": int(scorer.feature_dim), "image_size": int(image_size or scorer.image_size),
            "is_random": bool(scorer.is_random)}


def same_image_features(a: dict, b: dict) -> bool:
    """Whether two scorer records (`scorer_record`) give the same image features: the same weights,
    or the same image tower (records from before image_version existed match on weights only)."""
    if a.get("version") == b.get("version"):
        return True
    return a.get("image_version") is not None and a.get("image_version") == b.get("image_version")


def check_texts(scorer: Scorer, texts: list[str], flag: str = "--text") -> None:
    """One-line errors for empty texts and texts the scorer would truncate."""
    for t in texts:
        if not t.strip():
            raise AnyskillError(f"{flag}: an instruction is empty; give the text to follow, e.g. "
                                f"{flag} \"raise both arms above the head\"")
        n = scorer.count_tokens(t)
        if n > scorer.max_tokens:
            raise AnyskillError(f"{flag} {t[:40]!r}...: {n} tokens, more than the {scorer.max_tokens} that "
                                f"{scorer.name} reads; shorten it (`anyskill prompts enhance` rewrites "
                                "instructions within the limit)")


def unit_rows(x):
    """L2-normalise the rows of a torch tensor (float32)."""
    x = x.float()
    return x / x.norm(dim=-1, keepdim=True).clamp(min=1e-12)
