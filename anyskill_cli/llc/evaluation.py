"""How well a low-level controller's rollouts match its clips: latent retrieval and hand speed.

`clip_encodings` encodes every clip's 60-frame windows; `clip_latents` averages them into one latent
per clip (what play-llc, the judge and crosscheck act under). `Retrieval` asks whether a rollout
window's encoding is nearest (cosine) to a window of the clip whose latent produced it (chance:
1 / number of clips). `hand_speed` compares how much the hands move (relative to the pelvis, over
1/6-s steps): a policy that holds a clip's pose without its motion (a wave without the waving)
scores near zero. Pure functions of tensors and arrays; no environment.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch

HAND_SPEED_LAG = 5  # frames (1/6 s at 30 Hz): a frame-to-frame tremor counts once per 1/6 s, a wave in full


def hand_speed(hands: Any, dt: float, lag: int = HAND_SPEED_LAG) -> float:
    """Mean speed (m/s) of the hands relative to the root, from displacements over `lag` frames:
    `hands` (T, ..., 6) are the `observations.AMP_HANDS` dims of consecutive motion frames. A rollout that falls
    scores high too: read it for rollouts that stay up."""
    h = np.asarray(hands)
    h = h.reshape(*h.shape[:-1], 2, 3)
    if len(h) <= lag:
        return float("nan")
    return float(np.linalg.norm(h[lag:] - h[:-lag], axis=-1).mean() / (lag * dt))


def clip_hand_speeds(table: Any, dt: float) -> list[float]:
    """`hand_speed` of each clip of a DemoTable (frames at the control rate)."""
    from anyskill_cli.envs.observations import AMP_HANDS

    return [hand_speed(table.data[table.starts[k]:table.starts[k] + table.lengths[k], AMP_HANDS].numpy(), dt)
            for k in range(table.num_clips)]


def clip_encodings(policy: Any, table: Any, stride: int) -> list[Any]:
    """Encodings (M_k, Z) of every clip's 60-frame windows, ends `stride` frames apart."""
    from anyskill_cli.envs.interface import ENC_FRAMES

    out = []
    for k in range(table.num_clips):
        n = int(table.lengths[k])
        ends = torch.arange(min(ENC_FRAMES - 1, n - 1), n, max(1, stride // 2))
        w = table.windows(torch.full_like(ends, k), ends, ENC_FRAMES)
        out.append(policy.encode(w).cpu())
    return out


def looped_windows(table: Any, k: int, steps: int, every: int, frames: int) -> Any:
    """(M, frames, A) windows of clip k's own frames played looped for `steps` steps (frame t mod n
    at step t, as `play-llc --latent track` drives a rollout along it), one ending at each step t
    with (t + 1) a multiple of `every` and at least `frames`: the windows a tracked rollout that
    performed its clip exactly would give (those across the loop's seam are in no clip)."""
    n, first = int(table.lengths[k]), int(table.starts[k])
    ends = torch.arange(frames - 1, max(steps, frames - 1))  # none when the rollout is shorter than a window
    ends = ends[(ends + 1) % max(1, every) == 0]
    t = ends[:, None] + torch.arange(1 - frames, 1)[None, :]
    return table.data[first + t % n]


def clip_latents(encodings: list[Any]) -> Any:
    """(K, Z) per-clip latents: z_k = normalise(mean of clip k's window encodings (M_k, Z))."""
    return torch.nn.functional.normalize(torch.stack([e.mean(0) for e in encodings]), dim=-1)


class Retrieval:
    """Latent retrieval: is a rollout window's encoding nearest (cosine) to a window of its own clip?

    `encodings` are the clips' demo window encodings (`clip_encodings`); `add` takes rollout
    encodings (B, Z) and the clip (B,) whose latent each rollout acted under.
    """

    def __init__(self, encodings: list[Any]):
        self.encodings = encodings
        k = len(encodings)
        self.bank = torch.cat(encodings)
        self.bank_clip = torch.cat([torch.full((e.shape[0],), i) for i, e in enumerate(encodings)])
        self.hits, self.counts = torch.zeros(k), torch.zeros(k)
        self.cos_own, self.cos_other = torch.zeros(k), torch.zeros(k)

    def add(self, e: Any, own: Any) -> None:
        sim = e @ self.bank.T
        pred = self.bank_clip[sim.argmax(1)]
        self.hits.index_add_(0, own, (pred == own).float())
        self.counts.index_add_(0, own, sim.new_ones(len(own)))
        mask = self.bank_clip[None, :] == own[:, None]
        self.cos_own.index_add_(0, own, (sim * mask).sum(1) / mask.sum(1).clamp(min=1))
        self.cos_other.index_add_(0, own, (sim * ~mask).sum(1) / (~mask).sum(1).clamp(min=1))

    def overall(self) -> dict[str, float]:
        total = float(self.counts.sum())
        return {"accuracy": float(self.hits.sum()) / total if total else float("nan"),
                "chance": 1.0 / len(self.encodings), "windows": int(total)}

    def per_clip(self, names: list[str]) -> dict[str, dict[str, float]]:
        c = self.counts.clamp(min=1)
        return {name: {"accuracy": float(self.hits[k] / c[k]), "windows": int(self.counts[k]),
                       "cos_own": float(self.cos_own[k] / c[k]), "cos_other": float(self.cos_other[k] / c[k])}
                for k, name in enumerate(names)}
