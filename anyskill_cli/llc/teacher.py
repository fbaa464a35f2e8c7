"""A balance teacher for the low-level controller's first fit (`actor_init = "teacher"`).

The teacher performs each clip in physics: the clip's pose one frame per control step as PD
targets, plus ankle feedback on the centre of mass (`envs/balance.py`), which alone makes every
frame of the bundled squat and raise_arms stand for 10 s. When the env itself adds that feedback
to every action (`ankle_feedback_kp` > 0), the teacher's action is the clip's pose alone and the
controller learns the pose, the env balancing under it.

The controller is then fitted to the teacher by DAgger: round 0 rolls the teacher out and
records (observation, source window, teacher action); later rounds roll the controller itself
out under the latents of its windows and label the states it visits with the teacher's action
there, so that it learns to recover from its own mistakes; each round refits actor and encoder
on everything gathered so far. Each env follows a 2-s source window of a clip from the window's
first frame to the clip's end, holding its last frame, and draws a new window (of any clip,
without a reset) after U[30, 300) steps (`teacher_hold_steps`; 1-10 s): the switches between
latents that a high-level policy makes, and latents held as long as play-llc holds them. (With
1-3 s, the distilled squat latent held the squat for 3 s, then fell backwards.)
PPO then refines the result with the adversarial (and tracking) reward.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch

from anyskill_cli.envs.balance import BalanceGains, balance_targets
from anyskill_cli.envs.interface import ENC_FRAMES
from anyskill_cli.envs.observations import qpos_qvel_from_state
from anyskill_cli.humanoid import spec


class Sources:
    """Per env: the source window (clip, end frame) whose latent it runs, and the clip frame the
    teacher follows (the window's first frame when drawn, one frame per control step). Past the
    window's last frame the teacher runs on to the clip's end and holds it, or with `loop` starts
    the window again from its first frame (the motion the latent was encoded from, repeated)."""

    def __init__(self, table: Any, lib: Any, n: int, dt: float, gen: torch.Generator, rng: np.random.Generator,
                 hold: tuple[int, int] = (30, 300), loop: bool = False):
        self.table, self.lib, self.dt, self.gen, self.rng, self.hold, self.loop = table, lib, dt, gen, rng, hold, loop
        self.clip = torch.zeros(n, dtype=torch.long)
        self.end = torch.zeros(n, dtype=torch.long)
        self.first = np.zeros(n, dtype=np.int64)
        self.frame = np.zeros(n, dtype=np.int64)
        self.left = np.zeros(n, dtype=np.int64)

    def draw(self, ids: np.ndarray) -> None:
        if len(ids) == 0:
            return
        t = torch.from_numpy(ids)
        clips, ends = self.table.sample_latent_sources(len(ids), ENC_FRAMES, self.gen)
        self.clip[t], self.end[t] = clips, ends
        self.first[ids] = np.maximum(ends.numpy() - (ENC_FRAMES - 1), 0)
        self.frame[ids] = self.first[ids]
        self.left[ids] = self.rng.integers(self.hold[0], self.hold[1], len(ids))

    def _next(self) -> np.ndarray:
        nxt = self.frame + 1
        if self.loop:
            nxt = np.where(nxt > self.end.numpy(), self.first, nxt)
        return nxt

    def start_states(self, ids: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Reference states (qpos, qvel) at each env's current teacher frame."""
        c = self.clip[torch.from_numpy(ids)].numpy()
        return qpos_qvel_from_state(self.lib.state(c, np.minimum(self.frame[ids] * self.dt, self.lib.durations[c])))

    def targets(self) -> np.ndarray:
        """The clip pose (n, 28) one step ahead of each env's teacher frame (held at the clip's end)."""
        c = self.clip.numpy()
        return self.lib.state(c, np.minimum(self._next() * self.dt, self.lib.durations[c])).dof_pos

    def advance(self) -> np.ndarray:
        """One control step on; returns the envs whose window ran out (drawn again by the caller)."""
        self.frame = self._next()
        self.left -= 1
        return np.flatnonzero(self.left <= 0)


def distil(trainer: Any, env: Any, rounds: int, steps: int, fit_steps: int, lr: float,
           gains: BalanceGains, batch: int = 512, hold: tuple[int, int] = (30, 300),
           loop: bool = False, progress: Any = None) -> dict[str, float]:
    """Fit trainer's actor and encoder to the teacher by DAgger (module doc). `env` is a
    non-terminating env over the trainer's motion library; falls are restarted here from a new
    source's reference state. An env with its own ankle feedback gets the clip's pose alone. Returns the fit's metrics (also logged with the first update)."""
    lib, n = env.motion_lib, env.num_envs
    reflex = env.cfg.ankle_feedback_kp > 0
    rng = np.random.default_rng(trainer.cfg.seed + 2)
    src = Sources(trainer.table, lib, n, trainer.dt, trainer.gen, rng, hold, loop)
    opt = torch.optim.Adam([*trainer.actor.parameters(), *trainer.encoder.parameters()], lr=lr)
    obs_all, clip_all, end_all, act_all = [], [], [], []
    metrics: dict[str, float] = {}
    all_ids = np.arange(n)
    env.reset()
    for r in range(rounds):
        src.draw(all_ids)
        env.set_states(all_ids, *src.start_states(all_ids))
        falls = 0
        with torch.no_grad():  # the encoder is fixed during a rollout: encode on each draw only
            z = trainer.encode_sources(src.clip, src.end)
        for _ in range(steps):
            obs = env.observe()["obs"]
            pose = src.targets()
            teacher = spec.pose_action(pose if reflex else balance_targets(pose, env.body_states, gains))
            if r == 0:
                act = teacher
            else:
                with torch.no_grad():
                    o = trainer.obs_norm(torch.as_tensor(obs, device=trainer.device))
                    act = trainer.actor(o, z).cpu().numpy().astype(np.float64)
                act = act + np.exp(trainer.cfg.log_std) * rng.standard_normal(act.shape)
            obs_all.append(obs.copy())
            clip_all.append(src.clip.clone())
            end_all.append(src.end.clone())
            act_all.append(teacher.astype(np.float32))
            _, _, _, info = env.step(act)
            fell = np.flatnonzero(info["fallen"])
            falls += len(fell)
            redraw = np.union1d(src.advance(), fell)
            src.draw(redraw)
            if len(redraw):
                with torch.no_grad():
                    t = torch.from_numpy(redraw)
                    z[t.to(z.device)] = trainer.encode_sources(src.clip[t], src.end[t])
            if len(fell):  # a fall restarts at the new source's reference state
                env.set_states(fell, *src.start_states(fell))
        obs_t = torch.as_tensor(np.concatenate(obs_all), device=trainer.device)
        if r == 0:  # the normalisers from the teacher's own states and the demo frames
            trainer.obs_norm.update(obs_t)
            trainer.amp_norm.update(trainer.table.data)
        target = torch.as_tensor(np.concatenate(act_all), device=trainer.device)
        losses = trainer.fit_actor(opt, trainer.obs_norm(obs_t), torch.cat(clip_all), torch.cat(end_all), target,
                                   fit_steps, batch)
        rate = falls / max(steps * n, 1) * 1000.0
        metrics[f"teacher/round{r}_falls_per_1k_steps"] = rate
        metrics[f"teacher/round{r}_mse"] = float(np.mean(losses[-50:])) if losses else float("nan")
        if progress is not None:
            progress(r, rate, metrics[f"teacher/round{r}_mse"], len(target))
    trainer.finish_fit(metrics)
    return metrics
