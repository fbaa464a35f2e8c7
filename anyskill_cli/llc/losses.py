"""The low-level controller's own loss terms (discriminator, encoder) as pure tensor functions
(docs/method.md section 4); PPO's are in `anyskill_cli.rl.ppo`.

Shapes: B = batch, Z = latent size. Every function returns tensors; the trainer weights them with
config coefficients and logs each one by name.
"""

from __future__ import annotations

import math

import torch
from torch.nn import functional as F

# ---------------------------------------------------------------- discriminator

def disc_reward(logits: torch.Tensor, scale: float = 2.0, floor: float = 1e-4) -> torch.Tensor:
    """r = -log(max(1 - sigmoid(D), floor)) * scale  (paper eq. 2 with a scale). (B,) -> (B,)."""
    prob = torch.sigmoid(logits)
    return -torch.log(torch.clamp(1.0 - prob, min=floor)) * scale


def bce(logits: torch.Tensor, target: float) -> torch.Tensor:
    """Mean binary cross-entropy of logits against a constant target (0 or 1)."""
    return F.binary_cross_entropy_with_logits(logits, torch.full_like(logits, float(target)))


def binary_disc_loss(pos_logits: torch.Tensor, neg_logits: torch.Tensor) -> dict[str, torch.Tensor]:
    """Published two-term loss: 0.5 * (BCE(neg, 0) + BCE(pos, 1)).

    pos: demo windows with the encoding of their enclosing demo window; neg: policy windows
    (current rollout and replay) with the latents they were generated under.
    """
    pos = bce(pos_logits, 1.0)
    neg = bce(neg_logits, 0.0)
    return {"loss": 0.5 * (pos + neg), "pos": pos, "agent": neg}


def ternary_disc_loss(pos_logits: torch.Tensor, agent_logits: torch.Tensor,
                      mismatch_logits: torch.Tensor) -> dict[str, torch.Tensor]:
    """Paper eq. 1: demo windows paired with a *mismatched* latent are a third kind of negative.

    0.5 * (BCE(pos, 1) + 0.5 * (BCE(agent, 0) + BCE(mismatch, 0))): the two negative kinds share
    the negative half, so the positive/negative balance equals the binary loss's.
    An empty `mismatch_logits` (one-clip library) falls back to the binary loss.
    """
    if mismatch_logits.numel() == 0:
        out = binary_disc_loss(pos_logits, agent_logits)
        out["mismatch"] = torch.zeros((), dtype=pos_logits.dtype)
        return out
    pos = bce(pos_logits, 1.0)
    agent = bce(agent_logits, 0.0)
    mis = bce(mismatch_logits, 0.0)
    return {"loss": 0.5 * (pos + 0.5 * (agent + mis)), "pos": pos, "agent": agent, "mismatch": mis}


def gradient_penalty(logits: torch.Tensor, inputs: torch.Tensor) -> torch.Tensor:
    """mean_b || d logit_b / d input_b ||^2, with `inputs` the demo windows (requires_grad).

    Keeps the graph (create_graph) so the penalty itself is differentiable.
    """
    (grad,) = torch.autograd.grad(logits.sum(), inputs, create_graph=True)
    return grad.flatten(1).pow(2).sum(-1).mean()


def l2_sum(params: list[torch.Tensor]) -> torch.Tensor:
    """Sum of squared entries (logit-layer L2 and discriminator weight decay)."""
    return sum((p.pow(2).sum() for p in params), torch.zeros(()))


# ---------------------------------------------------------------- encoder

def alignment_loss(e1: torch.Tensor, e2: torch.Tensor) -> torch.Tensor:
    """Mean squared distance between paired unit encodings (B, Z), (B, Z) -> ()."""
    return (e1 - e2).pow(2).sum(-1).mean()


def uniformity_loss(e: torch.Tensor, t: float = 2.0) -> torch.Tensor:
    """log mean_{i != j} exp(-t ||e_i - e_j||^2) over a batch of unit encodings (B, Z) -> ().

    The squared distances come from one product, |e_i|^2 + |e_j|^2 - 2 e_i.e_j, and the diagonal
    is left out by setting it to -inf: the same value and gradient as squaring torch.cdist and
    gathering the off-diagonal entries, at half the time forward and backward (cdist's backward is
    its own slow kernel; measured 11.3 -> 5.4 ms at B = 512 on one thread)."""
    b = e.shape[0]
    if b < 2:
        return torch.zeros((), dtype=e.dtype)
    norms = e.pow(2).sum(-1)
    sq = (norms[:, None] + norms[None, :] - 2.0 * (e @ e.t())).clamp(min=0.0)
    off = (-t * sq).masked_fill(torch.eye(b, dtype=torch.bool, device=e.device), float("-inf"))
    return torch.logsumexp(off.flatten(), dim=0) - math.log(b * (b - 1))


# ---------------------------------------------------------------- optional tracking reward

def window_match_distance(agent: torch.Tensor, candidates: torch.Tensor, inverse: torch.Tensor,
                          return_index: bool = False) -> torch.Tensor | tuple[torch.Tensor, torch.Tensor]:
    """Distance of each agent window to the closest of its source's candidate demo windows.

    agent (B, K, A): the agent's last K motion frames (normalised, and scaled by the square root
    of each feature's weight, see `feature_weights`); candidates (U, C, K, A): for each distinct
    latent source, the C demo windows of K frames it may be matched to, scaled alike; inverse (B,):
    the source of each agent window. Returns (B,): min over candidates of the mean squared
    difference per feature; with `return_index`, also (B,) the index of that candidate.
    """
    b = agent.shape[0]
    flat_a = agent.reshape(b, -1)
    flat_c = candidates.reshape(candidates.shape[0], candidates.shape[1], -1)
    out = agent.new_empty(b)
    best = torch.zeros(b, dtype=torch.long)
    order = torch.argsort(inverse)
    counts = torch.bincount(inverse, minlength=candidates.shape[0]).tolist()
    start = 0
    for u, c in enumerate(counts):
        if c == 0:
            continue
        rows = order[start:start + c]
        start += c
        d = torch.cdist(flat_a[rows], flat_c[u]).pow(2)  # (c, C)
        m = d.min(dim=1)
        out[rows] = m.values / flat_a.shape[1]
        best[rows] = m.indices.cpu()
    return (out, best) if return_index else out


def timed_distance(agent: torch.Tensor, target: torch.Tensor) -> torch.Tensor:
    """Mean squared difference per feature (B,) between agent windows and demo windows (B, K, A),
    both normalised and weighted as for `window_match_distance`: the 'timed' tracking distance."""
    return (agent - target).pow(2).mean(dim=(1, 2))


def feature_weights(velocity_dims: torch.Tensor, velocity_share: float = 0.5) -> torch.Tensor:
    """Per-feature weights (A,) averaging to 1: the velocity features (bool mask `velocity_dims`)
    share `velocity_share` of the total, the pose features (heights, rotations, end-effector
    positions) the rest. With plain equal weights the 34 velocity features of a motion frame are a
    quarter of the distance and a held pose scores nearly as well as the moving clip."""
    a = velocity_dims.numel()
    n_vel = int(velocity_dims.sum())
    w = torch.full((a,), (1.0 - velocity_share) * a / max(a - n_vel, 1))
    w[velocity_dims] = velocity_share * a / max(n_vel, 1)
    return w


def tracking_reward(distance: torch.Tensor, scale: float) -> torch.Tensor:
    """exp(-scale * distance): 1 on the demo, towards 0 far from it. (B,) -> (B,)."""
    return torch.exp(-scale * distance)
