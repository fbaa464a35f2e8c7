"""Training examples from a dataset: decoded images, caption choices, and which caption is true
of which image (the positives of the contrastive loss).

A caption names some caption families of its frame (and perhaps the clip's category); it is
true of another frame when that frame has the same label in every family the caption names.
Captions are composed afresh from each frame's stored labels with the captioner's current
wordings (`recaption`, the default), which also says what each names; or they are the ones stored
in the data, where `mentions` recovers what a caption names from the wordings.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from anyskill_cli.reward.humanoid_clip import captioner, geometry

GROUPS = captioner.FAMILIES + ("category",)
NOT_NAMED = -2  # in a caption's code: this family is not mentioned
NO_LABEL = -1  # in a frame's code: this family has no label

_VOCAB = {f: list(captioner.LABELS[f]) for f in captioner.FAMILIES}
_VOCAB["category"] = list(captioner.CATEGORY_PHRASES)


def frame_code(labels: dict, category: str | None) -> np.ndarray:
    """(5,) label numbers of a frame (NO_LABEL where a family has none)."""
    out = [(_VOCAB[f].index(labels[f]) if labels.get(f) else NO_LABEL) for f in captioner.FAMILIES]
    out.append(_VOCAB["category"].index(category) if category else NO_LABEL)
    return np.array(out, dtype=np.int64)


def mentions(caption: str, labels: dict, category: str | None) -> np.ndarray:
    """(5,) what a caption of this frame names: its label number per family, or NOT_NAMED."""
    code = np.full(len(GROUPS), NOT_NAMED, dtype=np.int64)
    for k, f in enumerate(captioner.FAMILIES):
        lab = labels.get(f)
        if lab and any(w in caption for words in captioner.PHRASES[f][lab] for w in words):
            code[k] = _VOCAB[f].index(lab)
    if category and any(w in caption.split(", ")[0].split(" ") for w in captioner.CATEGORY_PHRASES[category]):
        code[-1] = _VOCAB["category"].index(category)
    return code


def named_code(named: dict[str, str]) -> np.ndarray:
    """(5,) a composed caption's code from what it names ({family or "category": label})."""
    return np.array([_VOCAB[g].index(named[g]) if g in named else NOT_NAMED for g in GROUPS], dtype=np.int64)


def category_of(source: str, captions: list[str]) -> str | None:
    """The clip category a frame's captions use (None for procedural frames)."""
    if source == "procedural":
        return None
    for cat, (desc, cmd) in captioner.CATEGORY_PHRASES.items():
        for c in captions:
            words = c.replace(",", "").split(" ")
            if desc in words or cmd in words:
                return cat
    return None


def positives(frame_codes: np.ndarray, caption_codes: np.ndarray) -> np.ndarray:
    """(B, B) bool: entry (i, j) says caption j is true of frame i."""
    named = caption_codes[None, :, :] != NOT_NAMED
    same = frame_codes[:, None, :] == caption_codes[None, :, :]
    return np.all(~named | same, axis=-1)


@dataclass
class Examples:
    """Decoded frames in memory, with their captions' rows in a text table."""

    images: np.ndarray  # (N, S, S, 3) uint8
    frame_codes: np.ndarray  # (N, 5)
    caption_rows: list[list[int]]  # per frame, rows into `texts`
    caption_codes: list[np.ndarray]  # per frame, (k, 5)
    texts: list[str]
    labels: list[dict]
    poses: tuple[dict, dict] | None = None  # geometry.pose_descriptors of the frames (and mirrors)

    @classmethod
    def from_frames(cls, frames, captions_used: int, recaption: bool = True, seed: int = 0) -> "Examples":
        """`recaption`: `captions_used` captions per frame composed from its labels (seeded by
        (seed, frame number)); else the first `captions_used` stored ones."""
        images, fcodes, rows, ccodes, labels, qpos = [], [], [], [], [], []
        index: dict[str, int] = {}
        for n, f in enumerate(frames):
            cat = category_of(f.source, f.captions)
            if recaption:
                coded = captioner.coded_captions(captioner.Labels(**f.labels), [seed, n], captions_used, cat)
                caps, codes = [t for t, _ in coded], [named_code(c) for _, c in coded]
            else:
                caps = f.captions[:captions_used]
                codes = [mentions(c, f.labels, cat) for c in caps]
            if not caps:
                continue
            images.append(f.image())
            fcodes.append(frame_code(f.labels, cat))
            rows.append([index.setdefault(c, len(index)) for c in caps])
            ccodes.append(np.stack(codes))
            labels.append(f.labels)
            qpos.append(f.qpos)
        return cls(np.stack(images), np.stack(fcodes), rows, ccodes, list(index), labels,
                   geometry.pose_descriptors(np.stack(qpos)))

    def __len__(self) -> int:
        return len(self.images)

    def batch(self, rng: np.random.Generator, size: int, pose_sigma: dict[str, float] | None = None
              ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray | None]:
        """(frame indices (B,), text rows (B,), positives (B, B), pose affinities (B, B) or None
        when every family's `pose_sigma` is 0) for one training step."""
        idx = rng.choice(len(self), size=min(size, len(self)), replace=False)
        pick = [int(rng.integers(len(self.caption_rows[i]))) for i in idx]
        rows = np.array([self.caption_rows[i][k] for i, k in zip(idx, pick)])
        ccodes = np.stack([self.caption_codes[i][k] for i, k in zip(idx, pick)])
        graded = pose_sigma and any(v > 0 for v in pose_sigma.values())
        near = pose_affinity(self.poses, idx, ccodes, pose_sigma) if graded else None
        return idx, rows, positives(self.frame_codes[idx], ccodes), near


def pose_affinity(poses: tuple[dict, dict], idx: np.ndarray, caption_codes: np.ndarray,
                  sigma: float | dict[str, float]) -> np.ndarray:
    """(B, B): entry (i, j) says how close frame i's pose is to that of caption j's frame in the
    families the caption names: exp(-sqrt(mean over those families of (d / sigma)^2)), d the
    root-mean-square distance (m) of the family's points (`geometry.pose_descriptors`), sigma the
    family's scale (one for all, or per family; 0: only an exact match counts, so the entry is
    0); 0 for captions naming no family (a clip category alone). A caption about raised arms is
    then nearer true of arms half raised than of arms down, which the labels alone cannot say."""
    sigmas = sigma if isinstance(sigma, dict) else dict.fromkeys(captioner.FAMILIES, sigma)
    desc, mirror = ({f: v[idx] for f, v in d.items()} for d in poses)
    named = caption_codes[:, :len(captioner.FAMILIES)] != NOT_NAMED  # (B, families)
    z2 = np.zeros((len(idx), len(idx)))
    with np.errstate(divide="ignore", invalid="ignore"):
        for k, fam in enumerate(captioner.FAMILIES):
            if named[:, k].any():
                d = geometry.pose_distance(desc, desc, mirror, fam)
                z = np.where(d == 0, 0.0, d / sigmas.get(fam, 0.0))
                z2 += np.where(named[None, :, k], z ** 2, 0.0)
    count = named.sum(1)
    near = np.exp(-np.sqrt(z2 / np.maximum(count, 1)[None, :]))
    return np.where(count[None, :] > 0, near, 0.0)


def augment(images: np.ndarray, rng: np.random.Generator, shift: int = 6) -> np.ndarray:
    """Random horizontal flips (captions name no side) and shifts of up to `shift` pixels
    (edge pixels repeated), per image."""
    n, h, w, _ = images.shape
    padded = np.pad(images, ((0, 0), (shift, shift), (shift, shift), (0, 0)), mode="edge")
    out = np.empty_like(images)
    dy = rng.integers(0, 2 * shift + 1, n)
    dx = rng.integers(0, 2 * shift + 1, n)
    flip = rng.random(n) < 0.5
    for i in range(n):
        crop = padded[i, dy[i]:dy[i] + h, dx[i]:dx[i] + w]
        out[i] = crop[:, ::-1] if flip[i] else crop
    return out
