"""The high-level policy's reward terms and early-termination rules as pure tensor functions
(docs/method.md section 5). Shapes: F frames per high-level step, N envs, D feature size, Z latent
size, K latent-bank entries. Every term is logged by name as reward/<term>.

Variants (the paper's Table 3, selectable with `reward = ...`):
    cosine     w_c * cos(f_I, f_d) + w_s * exp(-4 min_k ||z - e_k||)              (paper eq. 3)
    published  0.5 * mean_f (0.8 cos) + 0.4 * max_k (cos(z, e_k) + 1) / 2         (the released code)
    vlmrm      cos replaced by 1 - 0.5 ||(a P + (1 - a) I)(f_I - f_d)||^2, P the projection on
               f_d - f_baseline (VLM-RMs' goal-baseline regularisation)
    clip-s     cos replaced by scale * max(cos, 0) (CLIP-S's rescaled, clipped similarity)
    avgpool    cos of the mean of the last frames' features with the text
and `velocity_weight > 0` adds exp(-0.25 (v* - v . heading)^2), the velocity reward of ASE.
"""

from __future__ import annotations

import torch


def similarity(feats: torch.Tensor, text: torch.Tensor) -> torch.Tensor:
    """Cosines of unit frame features (F, N, D) with each env's unit text feature (N, D): (F, N)."""
    return (feats * text[None]).sum(-1)


def latent_match(z: torch.Tensor, bank: torch.Tensor) -> torch.Tensor:
    """max_k (cos(z, e_k) + 1) / 2 over unit bank latents (K, Z) for unit z (N, Z): (N,) in [0, 1]."""
    return ((z @ bank.T).max(-1).values + 1.0) / 2.0


def latent_distance_reward(z: torch.Tensor, bank: torch.Tensor, k: float = 4.0) -> torch.Tensor:
    """exp(-k min_j ||z - e_j||): 1 on an encoded demo window, smaller away from the latent manifold. (N,)"""
    return torch.exp(-k * torch.cdist(z, bank).min(-1).values)


def vlmrm(feats: torch.Tensor, goal: torch.Tensor, baseline: torch.Tensor, alpha: float) -> torch.Tensor:
    """1 - 0.5 ||(alpha P + (1 - alpha) I)(s - g)||^2 with P the projection onto g - b.

    feats (F, N, D) unit, goal (N, D) unit, baseline (N, D) unit -> (F, N). alpha 0 is
    1 - 0.5 ||s - g||^2 = cos(s, g); alpha 1 keeps only the component along the goal-baseline direction.
    """
    d = goal - baseline
    d = d / d.norm(dim=-1, keepdim=True).clamp(min=1e-8)
    diff = feats - goal[None]
    along = (diff * d[None]).sum(-1, keepdim=True) * d[None]
    proj = alpha * along + (1.0 - alpha) * diff
    return 1.0 - 0.5 * proj.pow(2).sum(-1)


def clip_s(sim: torch.Tensor, scale: float = 2.5) -> torch.Tensor:
    """scale * max(cos, 0), elementwise."""
    return scale * sim.clamp(min=0.0)


def avgpool_similarity(history: torch.Tensor, text: torch.Tensor) -> torch.Tensor:
    """cos(normalise(mean over frames of (F, N, D) features), text (N, D)): (N,)."""
    m = history.mean(0)
    m = m / m.norm(dim=-1, keepdim=True).clamp(min=1e-8)
    return (m * text).sum(-1)


def velocity_reward(root_vel_xy: torch.Tensor, heading_xy: torch.Tensor, target_speed: float) -> torch.Tensor:
    """exp(-0.25 (target - v . heading)^2): root velocity (N, 2), unit heading (N, 2) -> (N,)."""
    return torch.exp(-0.25 * (target_speed - (root_vel_xy * heading_xy).sum(-1)).pow(2))


# ---------------------------------------------------------------- early termination

def head_down(head_z: torch.Tensor, height: float) -> torch.Tensor:
    """(N,) bool: the head is below `height` (m)."""
    return head_z < height


def count_decreases(prev: torch.Tensor, cur: torch.Tensor, count: torch.Tensor, fresh: torch.Tensor) -> torch.Tensor:
    """Consecutive decreases of the similarity: +1 where cur < prev, else 0; `fresh` envs (first step
    of an episode, no previous value) start at 0. All (N,)."""
    return torch.where(fresh | (cur >= prev), torch.zeros_like(count), count + 1)


def decrease_stop(count: torch.Tensor, patience: int, prob: float, u: torch.Tensor) -> torch.Tensor:
    """(N,) bool: ends the episode where `count` reached `patience` and the uniform draw u < prob."""
    return (count >= patience) & (u < prob)
