"""Supervised fits of a Trainer's actor and encoder before its first update.

`fit_actor` is the regression both fits share: the actor's mean under z = E(demo window) onto
target actions, with the encoder's uniformity term and, optionally, the pull of performed windows'
encodings toward those of the clip windows they followed. `imitate` is actor_init 'imitate' (every
latent's window's mean pose, from any state); actor_init 'teacher' (DAgger on the balance teacher)
is `llc.teacher.distil`, which calls `fit_actor` after each round.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch

from anyskill_cli.envs.interface import ENC_FRAMES
from anyskill_cli.errors import AnyskillError
from anyskill_cli.humanoid import spec
from anyskill_cli.llc import losses as L
from anyskill_cli.rl import ppo


def fit_optimizer(trainer: Any, lr: float) -> torch.optim.Optimizer:
    """Adam over the actor's and encoder's parameters, the fits' optimiser (the fused kernel where
    torch has it: the fit's step was 6% of its time with the plain one)."""
    return ppo.adam([{"params": [*trainer.actor.parameters(), *trainer.encoder.parameters()]}], lr)


def fit_actor(trainer: Any, opt: torch.optim.Optimizer, obs_n: torch.Tensor, clips: torch.Tensor, ends: torch.Tensor,
              target: torch.Tensor, steps: int, batch: int, paired: bool = True, followed: Any = None,
              align_coef: float = 0.0) -> tuple[list[float], list[float]]:
    """Regress trainer's actor's mean under z = E(window (clips, ends)) onto `target` actions, plus the
    encoder's uniformity term; returns each step's action MSE and alignment loss. `paired`:
    sample k's state goes with sample k's window (the teacher fit); else states and windows are
    drawn independently (the 'imitate' fit, whose targets belong to the windows). `followed`
    (teacher.FollowedWindows): rollout windows whose encodings are pulled toward those of the
    clip windows they followed, weighted by `align_coef`."""
    losses: list[float] = []
    aligns: list[float] = []
    for _ in range(steps):
        i = torch.randint(0, len(obs_n), (batch,), generator=trainer.gen)  # states
        j = i if paired else torch.randint(0, len(target), (batch,), generator=trainer.gen)  # windows
        aligned = bool(followed is not None and align_coef and len(followed))
        if aligned:  # the actor's windows and the pairs' clip windows in one encoder pass
            k = torch.randint(0, len(followed), (batch,), generator=trainer.gen)
            both = trainer.encode_sources(torch.cat([clips[j], followed.clips[k]]), torch.cat([ends[j], followed.ends[k]]))
            z, followed_z = both[:batch], both[batch:]
        else:
            z = trainer.encode_sources(clips[j], ends[j])
        mse = (trainer.actor(obs_n[i.to(trainer.device)], z) - target[j.to(trainer.device)]).pow(2).mean()
        loss = mse + trainer.cfg.enc_uniform_coef * L.uniformity_loss(z)
        if aligned:
            align = L.alignment_loss(trainer.encoder(followed.rollout_windows(k, trainer.encoder.stride)), followed_z)
            loss = loss + align_coef * align
            aligns.append(float(align.detach()))
        opt.zero_grad(set_to_none=True)
        loss.backward()
        opt.step()
        losses.append(float(mse.detach()))
    return losses, aligns


def imitate(trainer: Any, steps: int, lr: float, batch: int = 256) -> dict[str, float]:
    """Fit trainer's actor and encoder before the first update (actor_init 'imitate'): under the latent
    z = E(w) of a demo window w, whatever state the character is in, the actor's mean is
    regressed onto the action whose PD targets are w's mean pose.

    States (a random reference state of any clip, or standing; observations by forward
    kinematics) and windows are drawn independently, so the pose must come from z: fitted on
    matched pairs (a clip's state, its own window), the actor learns to hold the pose it is in
    and ignores z. Under a fixed small action std PPO moves each action mean by under 0.01 per
    update, and raising the arms is an action change of about 1; this starts each latent at its
    window's pose, and the updates then add balance and the motion (measured: after 400 updates
    from 'standing', actions differed across latents by 0.004). The encoder's uniformity term
    keeps the latents apart. Returns the mean squared action error of the first and last 50 steps."""
    from anyskill_cli.envs import observations as O
    from anyskill_cli.envs.resets import reference_states, standing_states

    lib = getattr(trainer.env, "motion_lib", None)
    if lib is None:
        raise AnyskillError("actor_init = 'imitate' needs an environment with a motion library")
    rng = np.random.default_rng(trainer.cfg.seed + 1)
    n = max(batch * 16, 2048)  # pools of states and of windows, drawn once
    qpos, qvel, _, _ = reference_states(lib, n, rng)
    stand = rng.random(n) < 0.3
    qpos[stand], qvel[stand] = standing_states(int(stand.sum()), rng)
    obs, _ = O.frames_from_body_state(O.body_state(qpos, qvel))
    clips, ends = trainer.table.sample_latent_sources(n, ENC_FRAMES, trainer.gen)
    frames = (ends[:, None] + torch.arange(-(ENC_FRAMES - 1), 1)[None, :]).clamp(min=0).numpy()
    c = np.repeat(clips.numpy(), ENC_FRAMES)
    dof = lib.state(c, np.minimum(frames.reshape(-1) * trainer.dt, lib.durations[c])).dof_pos
    target = spec.pose_action(dof).reshape(n, ENC_FRAMES, -1).mean(axis=1)
    obs_t = torch.as_tensor(obs, dtype=torch.float32, device=trainer.device)
    target_t = torch.as_tensor(target, dtype=torch.float32, device=trainer.device)
    trainer.obs_norm.update(obs_t)
    trainer.amp_norm.update(trainer.table.data)
    obs_n = trainer.obs_norm(obs_t)
    opt = fit_optimizer(trainer, lr)
    losses, _ = fit_actor(trainer, opt, obs_n, clips, ends, target_t, steps, batch, paired=False)
    head, tail = losses[:50] or [float("nan")], losses[-50:] or [float("nan")]
    fit = {"imitate/mse_first": float(np.mean(head)), "imitate/mse_last": float(np.mean(tail))}
    trainer.finish_fit(fit)
    return fit
