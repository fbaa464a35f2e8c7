"""Loss terms of the low-level controller as pure functions on tensors (DESIGN.md section 4).

Shapes: B = batch, T = rollout steps, N = environments, Z = latent size.
Every function returns tensors; the trainer weights them with config coefficients and logs
each one by name.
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
    """log mean_{i != j} exp(-t ||e_i - e_j||^2) over a batch of unit encodings (B, Z) -> ()."""
    b = e.shape[0]
    if b < 2:
        return torch.zeros((), dtype=e.dtype)
    sq = torch.cdist(e, e).pow(2)
    off = ~torch.eye(b, dtype=torch.bool)
    return torch.logsumexp(-t * sq[off], dim=0) - math.log(b * (b - 1))


# ---------------------------------------------------------------- PPO

def ppo_actor_loss(logp: torch.Tensor, old_logp: torch.Tensor, adv: torch.Tensor, clip: float,
                   mask: torch.Tensor | None = None) -> tuple[torch.Tensor, torch.Tensor]:
    """Clipped surrogate, averaged over samples where `mask` is true (the stochastic ones).

    Returns (loss, clip fraction). All inputs (B,).
    """
    ratio = torch.exp(logp - old_logp)
    surr = torch.minimum(ratio * adv, torch.clamp(ratio, 1.0 - clip, 1.0 + clip) * adv)
    clipped = ((ratio - 1.0).abs() > clip).to(adv.dtype)
    if mask is None:
        return -surr.mean(), clipped.mean()
    m = mask.to(adv.dtype)
    denom = m.sum().clamp(min=1.0)
    return -(surr * m).sum() / denom, (clipped * m).sum() / denom


def value_loss(values: torch.Tensor, old_values: torch.Tensor, targets: torch.Tensor,
               clip: float | None) -> torch.Tensor:
    """Squared error to the return targets, optionally clipped around the old values (PPO style)."""
    err = (values - targets).pow(2)
    if clip is None:
        return err.mean()
    v_clip = old_values + torch.clamp(values - old_values, -clip, clip)
    return torch.maximum(err, (v_clip - targets).pow(2)).mean()


def bound_loss(mean: torch.Tensor, bound: float = 1.0) -> torch.Tensor:
    """Penalty on action means outside [-bound, bound]: sum over dims of the squared excess, mean over B."""
    hi = torch.clamp(mean - bound, min=0.0).pow(2)
    lo = torch.clamp(mean + bound, max=0.0).pow(2)
    return (hi + lo).sum(-1).mean()


def gae(rewards: torch.Tensor, values: torch.Tensor, next_values: torch.Tensor, terminated: torch.Tensor,
        done: torch.Tensor, gamma: float, lam: float) -> tuple[torch.Tensor, torch.Tensor]:
    """Generalised advantage estimation with bootstrapped timeouts and absorbing terminations.

    rewards, values, next_values, terminated, done: (T, N). `next_values[t]` is V of the state
    after step t: the next step's value, or for an env whose episode ended at t, V(final_obs)
    (the trainer fills it for timeouts). `terminated[t]` (fell) zeroes the bootstrap;
    `done[t]` (terminated or timeout) cuts the advantage recursion at the episode boundary.
    Returns (advantages, returns), both (T, N).
    """
    term = terminated.to(values.dtype)
    not_done = 1.0 - done.to(values.dtype)
    deltas = rewards + gamma * next_values * (1.0 - term) - values
    adv = torch.zeros_like(values)
    running = torch.zeros_like(values[0])
    for t in range(values.shape[0] - 1, -1, -1):
        running = deltas[t] + gamma * lam * not_done[t] * running
        adv[t] = running
    return adv, adv + values


def normalize_advantages(adv: torch.Tensor, eps: float = 1e-8) -> torch.Tensor:
    return (adv - adv.mean()) / (adv.std() + eps)


# ---------------------------------------------------------------- exploration

def exploration_probs(num_envs: int, k: float = 10.0) -> torch.Tensor:
    """P(env i acts stochastically) = 1 - exp(k (i / (N - 1) - 1)); (N,). The last env is deterministic."""
    if num_envs == 1:
        return torch.ones(1)
    i = torch.arange(num_envs, dtype=torch.float64)
    return (1.0 - torch.exp(k * (i / (num_envs - 1) - 1.0))).to(torch.float32)


def exploration_mask(probs: torch.Tensor, generator: torch.Generator | None = None) -> torch.Tensor:
    """One Bernoulli draw per env: True = sample an action, False = act with the mean. (N,) bool."""
    return torch.rand(probs.shape, generator=generator) < probs


def adaptive_lr(lr: float, kl: float, desired: float, low: float, high: float) -> float:
    """KL-adaptive learning rate (as in rsl_rl): / 1.5 above 2x `desired`, x 1.5 below half, within [low, high]."""
    if kl > 2.0 * desired:
        return max(low, lr / 1.5)
    if kl < 0.5 * desired:
        return min(high, lr * 1.5)
    return lr


def gaussian_kl_fixed_std(mean_old: torch.Tensor, mean_new: torch.Tensor, std: torch.Tensor) -> torch.Tensor:
    """Mean KL(old || new) of diagonal Gaussians sharing a fixed std: sum of (dmu / std)^2 / 2. (B, A) -> ()."""
    return (((mean_new - mean_old) / std) ** 2).sum(-1).mean() * 0.5
