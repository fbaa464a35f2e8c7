"""PPO as pure functions on tensors, and the epoch/minibatch loop every learner shares.

Shapes: B = batch, T = rollout steps, N = environments, A = action size.

`ppo_update(opt, params, batch, settings, gen, forward, extra)` runs `settings.epochs` passes over
random minibatches. For each minibatch, `forward(idx)` gives the learner's action means, log-probs
and normalised values (and any context its extra terms need); PPO's loss is
    actor + critic_coef * critic + bound_coef * bound (+ extra(idx, ctx), the learner's own terms)
and one optimiser step follows, with gradient-norm clipping and, when `desired_kl > 0`, the
KL-adaptive learning rate of the parameter group `adapt_group`. `scope()`, when given, is entered
around each minibatch's forward passes and left before its backward and optimiser step (the LLC
trainer keeps one bf16 cast of each weight for all of a minibatch's passes with it).
"""

from __future__ import annotations

import contextlib
import math
from collections import defaultdict
from dataclasses import dataclass
from typing import Any, Callable

import torch

from anyskill_cli.rl.timer import Timer


# ---------------------------------------------------------------- losses

def ppo_actor_loss(logp: torch.Tensor, old_logp: torch.Tensor, adv: torch.Tensor, clip: float,
                   mask: torch.Tensor | None = None) -> tuple[torch.Tensor, torch.Tensor]:
    """Clipped surrogate, averaged over samples where `mask` is true (the stochastic ones).

    Returns (loss, clip fraction). All inputs (B,). The log-ratio is clamped to +-20 before exp:
    with a small fixed action std a large step can put it past float32's exp range, and an
    infinite ratio (even on a masked-out sample: inf x 0) would make the whole update NaN.
    """
    ratio = torch.exp((logp - old_logp).clamp(-20.0, 20.0))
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
    (the learner fills it for timeouts). `terminated[t]` (fell) zeroes the bootstrap;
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


def gaussian_log_prob(mean: torch.Tensor, actions: torch.Tensor, log_std: torch.Tensor) -> torch.Tensor:
    """Diagonal Gaussian log-density summed over the last dimension: (B, A) -> (B,)."""
    std = log_std.exp()
    return (-0.5 * ((actions - mean) / std) ** 2 - log_std - 0.5 * torch.log(torch.tensor(2 * torch.pi))).sum(-1)


def gaussian_kl_fixed_std(mean_old: torch.Tensor, mean_new: torch.Tensor, std: torch.Tensor) -> torch.Tensor:
    """Mean KL(old || new) of diagonal Gaussians sharing a fixed std: sum of (dmu / std)^2 / 2. (B, A) -> ()."""
    return (((mean_new - mean_old) / std) ** 2).sum(-1).mean() * 0.5


def adaptive_lr(lr: float, kl: float, desired: float, low: float, high: float) -> float:
    """KL-adaptive learning rate: / 1.5 above 2x `desired`, x 1.5 below half of it, within [low, high]."""
    if kl > 2.0 * desired:
        return max(low, lr / 1.5)
    if kl < 0.5 * desired:
        return min(high, lr * 1.5)
    return lr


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


# ---------------------------------------------------------------- the update loop

def adam(groups: list[dict], lr: float) -> torch.optim.Optimizer:
    """Adam with the fused kernel where this torch has it for the parameters' device (one pass
    over each parameter for the whole step instead of several elementwise ops; the same update
    up to float rounding), else the plain one."""
    try:
        return torch.optim.Adam(groups, lr=lr, fused=True)
    except (RuntimeError, TypeError, ValueError):
        return torch.optim.Adam(groups, lr=lr)


@dataclass
class PPOSettings:
    epochs: int
    minibatch: int
    clip: float = 0.2
    critic_coef: float = 5.0
    bound_coef: float = 10.0
    value_clip: bool = True
    max_grad_norm: float = 1.0
    desired_kl: float = 0.0  # > 0: KL-adaptive learning rate of param group `adapt_group`
    lr_bounds: tuple[float, float] = (1e-6, 1e-3)
    adapt_group: int = 0

    @classmethod
    def from_config(cls, cfg: Any) -> "PPOSettings":
        """From a stage config with the usual field names (epochs, minibatch, clip, ...)."""
        return cls(cfg.epochs, cfg.minibatch, cfg.clip, cfg.critic_coef, cfg.bound_coef, cfg.value_clip,
                   cfg.max_grad_norm, getattr(cfg, "actor_desired_kl", 0.0),
                   tuple(getattr(cfg, "actor_lr_bounds", (1e-6, 1e-3))))


@dataclass
class PolicyOutput:
    """What a learner's forward pass gives PPO for one minibatch."""

    mean: torch.Tensor  # (B, A) action means
    logp: torch.Tensor  # (B,) log-probability of the rollout's actions
    values: torch.Tensor  # (B,) normalised values
    context: Any = None  # whatever the learner's extra terms need (e.g. the minibatch's latents)


Forward = Callable[[torch.Tensor], PolicyOutput]
Extra = Callable[[torch.Tensor, PolicyOutput], tuple[torch.Tensor, dict[str, torch.Tensor]]]


def ppo_update(opt: torch.optim.Optimizer, batch: dict[str, torch.Tensor], settings: PPOSettings,
               gen: torch.Generator, forward: Forward, std: torch.Tensor, extra: Extra | None = None,
               timer: Timer | None = None, extra_section: str = "update/extra_forward",
               scope: Callable[[], Any] = contextlib.nullcontext) -> dict[str, float]:
    """Epochs of PPO minibatch steps; returns the mean of every logged term over the minibatches.

    `batch` holds (B, ...) tensors: old_logp, old_mean, adv (normalised), old_values and targets
    (normalised), and optionally `stochastic` (bool mask of sampled actions; deterministic ones are
    left out of the actor loss). `std` is the fixed action std for the Gaussian KL.
    """
    s = settings
    timer = timer or Timer()
    size = batch["old_logp"].shape[0]
    mb = min(s.minibatch, size)
    mask = batch.get("stochastic")
    sums: dict[str, float] = defaultdict(float)
    count = 0
    params = [p for g in opt.param_groups for p in g["params"]]
    for _ in range(s.epochs):
        perm = torch.randperm(size, generator=gen)
        for k in range(max(1, size // mb)):
            idx = perm[k * mb:(k + 1) * mb]
            with scope():
                with timer.section("update/ppo_forward"):
                    out = forward(idx)
                    a_loss, clip_frac = ppo_actor_loss(out.logp, batch["old_logp"][idx], batch["adv"][idx], s.clip,
                                                       mask[idx] if mask is not None else None)
                    c_loss = value_loss(out.values, batch["old_values"][idx], batch["targets"][idx],
                                        s.clip if s.value_clip else None)
                    b_loss = bound_loss(out.mean)
                loss = a_loss + s.critic_coef * c_loss + s.bound_coef * b_loss
                terms: dict[str, torch.Tensor] = {}
                if extra is not None:
                    with timer.section(extra_section):
                        e_loss, terms = extra(idx, out)
                    loss = loss + e_loss
            with timer.section("update/backward_step"):
                opt.zero_grad(set_to_none=True)
                # Only the parameters' gradients: none for inputs that require one for another
                # term (the discriminator's demo windows, for its gradient penalty).
                loss.backward(inputs=params)
                gnorm = torch.nn.utils.clip_grad_norm_(params, s.max_grad_norm if s.max_grad_norm > 0 else math.inf)
                opt.step()
            with torch.no_grad():
                kl = (batch["old_logp"][idx] - out.logp).mean()
                gkl = gaussian_kl_fixed_std(batch["old_mean"][idx], out.mean, std)
            if s.desired_kl > 0 and count > 0:  # the first minibatch sees the rollout's own policy
                group = opt.param_groups[s.adapt_group]
                group["lr"] = adaptive_lr(group["lr"], float(gkl), s.desired_kl, *s.lr_bounds)
            for name, val in terms.items():
                sums[name] += float(val.detach())
            for name, val in (("loss/actor", a_loss), ("loss/critic", c_loss), ("loss/bound", b_loss),
                              ("loss/total", loss), ("ppo/clip_fraction", clip_frac), ("ppo/approx_kl", kl),
                              ("ppo/grad_norm", gnorm), ("ppo/kl", gkl)):
                sums[name] += float(val.detach())
            count += 1
    out_metrics = {k: v / count for k, v in sums.items()}
    out_metrics["ppo/actor_lr"] = float(opt.param_groups[s.adapt_group]["lr"])
    return out_metrics
