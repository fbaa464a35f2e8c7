"""The train-llc learner: CALM-style adversarial latent imitation with PPO (docs/method.md section 4).

`Trainer(cfg, env, table, device)` holds the networks, optimiser, buffers and per-env latent state and
runs `update()`: one rollout of `horizon` steps in `num_envs` envs, then `rl.ppo.ppo_update`'s
epochs of minibatches, each minimising PPO's loss (the encoder gets its gradients) plus this
learner's own terms (`_disc_terms`)
    disc_coef * (discriminator + logit L2 + gradient penalty + weight decay)
  + enc_align_coef * alignment + enc_uniform_coef * uniformity.
The discriminator's regularisers sit inside the disc_coef bracket, as in the published code
(its `disc_loss` accumulates them before `disc_coef * disc_loss`): with disc_coef 5, the
gradient penalty's effective weight is 25.
With `precision` bf16 the update's encoder, critic and discriminator forwards run under bf16
autocast; the actor stays fp32 (`Trainer._low`), and each weight is cast once per minibatch
(`Trainer._one_cast`). Rollouts run torch on one thread and leave the cores to the simulator
(`anyskill_cli.rl.threads`).
The optional tracking term's distances, phase and hand/foot error are `llc.tracking.ClipTracking`.
The stage around it (run directory, resume, Ctrl-C) is `anyskill_cli.stages.train_llc`. The
learner sees only the vectorised env interface (`anyskill_cli.envs.interface`).
"""

from __future__ import annotations

import contextlib
import dataclasses
import time
from typing import Any

import numpy as np
import torch

from anyskill_cli.config import resolve_precision
from anyskill_cli.envs.interface import DISC_FRAMES, ENC_FRAMES
from anyskill_cli.errors import AnyskillError
from anyskill_cli.humanoid import spec
from anyskill_cli.llc import losses as L
from anyskill_cli.llc.buffers import DemoBuffer, DemoTable, ReplayBuffer
from anyskill_cli.llc.config import TrainLLCConfig
from anyskill_cli.llc.networks import Actor, Critic, Discriminator, Encoder
from anyskill_cli.llc.tracking import ClipTracking
from anyskill_cli.rl import ppo
from anyskill_cli.rl.normalizer import RunningNorm
from anyskill_cli.rl.storage import PPO_FIELDS, Rollout
from anyskill_cli.rl.threads import rollout_threads
from anyskill_cli.rl.timer import Timer

PANELS = (
    "reward/disc", "reward/track", "episode/length", "episode/length_deterministic", "episode/fall_rate", "disc/acc_demo", "disc/acc_agent",
    "disc/acc_mismatch", "loss/disc", "loss/critic", "loss/actor", "loss/enc_alignment",
    "loss/enc_uniformity", "ppo/clip_fraction", "ppo/actor_lr", "time/steps_per_s",
)


def panels(cfg: TrainLLCConfig) -> tuple[str, ...]:
    """The learning-curve panels of a run: PANELS, plus the tracking error with the timed phase and
    the episodes ended by track_terminate when it is on."""
    extra = ("track/key_error_m",) if cfg.track_mode == "timed" else ()
    return PANELS + extra + (("episode/off_track_per_1k_steps",) if cfg.track_terminate > 0 else ())


def rollout_fields(obs_dim: int, latent_dim: int, num_actions: int, frames: int, amp_dim: int) -> dict:
    """What one LLC update stores per step (raw, unnormalised observations)."""
    f, b, i = torch.float32, torch.bool, torch.long
    return {
        "obs": ((obs_dim,), f),  # observation the action was taken from
        "latents": ((latent_dim,), f),  # latent held at that step
        "src_clip": ((), i), "src_end": ((), i),  # the demo window the latent was encoded from
        "track_end": ((), i),  # the clip frame the agent's phase is at after the step (track_mode 'timed')
        "actions": ((num_actions,), f),
        "means": ((num_actions,), f),  # the actor's mean action (the update's old means, normalisers frozen)
        "stochastic": ((), b),  # sampled (True) or mean action (False)
        "amp10": ((frames, amp_dim), f),  # motion window after the step (pre-reset where done)
        "next_obs": ((obs_dim,), f),  # observation after the step (final_obs where done)
        "task_reward": ((), f),
        **PPO_FIELDS,
    }


class Trainer:
    def __init__(self, cfg: TrainLLCConfig, env: Any, table: DemoTable, device: str = "cpu"):
        self.cfg = cfg
        self.env = env
        self.table = table
        n, o, a, amp = env.num_envs, env.obs_dim, env.num_actions, env.amp_dim
        self.dt = float(env.control_dt)
        torch.manual_seed(cfg.seed)
        self.gen = torch.Generator().manual_seed(cfg.seed)  # on the CPU whatever the device: same draws
        # Networks, normalisers and float data on `device`; indices, latents' sources, per-env
        # counters and the rollout storage stay on the CPU (a CPU index gathers from a GPU tensor).
        self.device = dev = torch.device(device)
        # precision 'bf16': the update's encoder, critic and discriminator forwards run under bf16
        # autocast (their backward follows); the actor, rollouts and fits stay fp32 (`_low`).
        self.bf16 = resolve_precision(cfg.precision, dev) == "bf16"
        self._in_update = False
        z = cfg.latent_dim
        self.encoder = Encoder(amp, ENC_FRAMES, cfg.enc_hidden, z, cfg.enc_frame_stride)
        self.actor = Actor(o, z, cfg.style_hidden, cfg.style_dim, cfg.actor_hidden, a, cfg.log_std)
        self.critic = Critic(o, z, cfg.critic_hidden)
        self.disc = Discriminator(amp, DISC_FRAMES, z, cfg.style_hidden, cfg.style_dim, cfg.disc_hidden,
                                  cfg.disc_frame_stride)
        self.obs_norm = RunningNorm(o)
        self.amp_norm = RunningNorm(amp)
        self.value_norm = RunningNorm((), clip=0.0)
        for m in (*self.networks().values(), *self.normalizers().values()):
            m.to(dev)
        table.data = table.data.to(dev)
        # Three parameter groups. 0: everything the actions depend on, the actor and the encoder
        # (z = E(window) is the actor's input; with the encoder at a fixed lr, its steps alone move
        # the actions by a KL of about 0.01 per update); its lr adapts when actor_desired_kl > 0.
        # 1: the critic, at `lr`. 2: the discriminator, at `disc_lr` (default `lr`).
        actor_lr = cfg.lr
        if cfg.actor_desired_kl > 0:  # the adaptive lr starts inside its bounds
            actor_lr = min(max(cfg.lr, cfg.actor_lr_bounds[0]), cfg.actor_lr_bounds[1])
        self.opt = ppo.adam([
            {"params": [*self.actor.parameters(), *self.encoder.parameters()], "lr": actor_lr},
            {"params": list(self.critic.parameters())},
            {"params": list(self.disc.parameters()), "lr": cfg.disc_lr or cfg.lr},
        ], lr=cfg.lr)
        self._disc_steps = 0  # discriminator minibatches in the current update
        self.demo = DemoBuffer(table, cfg.demo_buffer_size, ENC_FRAMES, DISC_FRAMES)
        self.demo.refresh(cfg.demo_buffer_size, self.gen)
        self.replay = ReplayBuffer(cfg.replay_buffer_size, DISC_FRAMES, amp, dev)
        if cfg.actor_init != "zero":  # 'imitate' starts standing; the stage then calls imitate()
            a0 = mean_pose_action(env) if cfg.actor_init == "motion_mean" else spec.pose_action(np.zeros(env.num_actions))
            with torch.no_grad():
                self.actor.net[-1].bias.copy_(torch.as_tensor(a0, dtype=torch.float32, device=dev))
        self.explore_p = ppo.exploration_probs(n, cfg.explore_k) if cfg.explore_k > 0 else torch.ones(n)
        self.counters = {"update": 0, "steps": 0, "episodes": 0, "falls": 0, "seconds": 0.0}
        # Per-env state carried across updates.
        self.obs = env.reset()
        self.z = torch.zeros(n, z)
        self.src_clip = torch.zeros(n, dtype=torch.long)
        self.src_end = torch.zeros(n, dtype=torch.long)
        self.latent_left = torch.zeros(n, dtype=torch.long)  # 0: draw a new latent before the next step
        self.track_end = torch.zeros(n, dtype=torch.long)  # the phase of track_mode 'timed' (a frame of src_clip)
        # Control steps since the held latent was drawn (track_terminate_grace); a reference start's
        # latent counts as reached from the first step.
        self.latent_age = torch.zeros(n, dtype=torch.long)
        self._demo_norm, self._demo_norm_count = self.table.data, -1.0  # see demo_windows
        self._match_reference_starts(np.arange(n))
        self.ep_steps = torch.zeros(n, dtype=torch.long)
        self.timer = Timer()
        self._pending_metrics: dict[str, float] = {}
        self.steps_per_update = cfg.horizon * n
        self.ppo = ppo.PPOSettings.from_config(cfg)
        self.tracking = ClipTracking(table, self.demo_windows, self.amp_norm, cfg.track_mode, cfg.track_velocity_share, dev)

    def networks(self) -> dict[str, torch.nn.Module]:
        return {"encoder": self.encoder, "actor": self.actor, "critic": self.critic, "discriminator": self.disc}

    def normalizers(self) -> dict[str, RunningNorm]:
        return {"obs": self.obs_norm, "amp": self.amp_norm, "value": self.value_norm}

    # ------------------------------------------------------------ latents

    def encode_sources(self, clips: torch.Tensor, ends: torch.Tensor) -> torch.Tensor:
        """Encode each distinct (clip, end) demo window once: (B,) ids -> (B, Z). Keeps the graph."""
        key = clips * (int(self.table.lengths.max()) + 1) + ends
        uniq, inverse = torch.unique(key, return_inverse=True)
        first = torch.zeros(uniq.shape[0], dtype=torch.long).scatter_(0, inverse, torch.arange(key.shape[0]))
        windows = self.demo_windows(clips[first], ends[first], ENC_FRAMES, self.encoder.stride)
        with self._low():
            z = self.encoder(windows).float()
        return z[inverse.to(self.device)]

    def _low(self) -> Any:
        """bf16 autocast inside an update when precision is 'bf16', else nothing (fp32 runs as before)."""
        if not (self.bf16 and self._in_update):
            return contextlib.nullcontext()
        return torch.autocast(self.device.type, dtype=torch.bfloat16)

    def _one_cast(self) -> Any:
        """Around a stretch of the update in which the weights do not change (a minibatch's forward
        passes, `_prepare`): autocast's cache, which holds one bf16 cast of each weight, lives
        while any autocast context is open, and this one (disabled: it casts nothing itself) keeps
        it from being dropped at the end of each `_low`, so the encoder, critic and discriminator
        weights are cast once per minibatch rather than once per pass (measured: 1.05-1.06x per
        update on llc_cpu.toml). The same numbers up to the order of bf16 gradient sums."""
        if not (self.bf16 and self._in_update):
            return contextlib.nullcontext()
        return torch.autocast(self.device.type, dtype=torch.bfloat16, enabled=False)

    def _discriminate(self, windows: torch.Tensor, z: torch.Tensor) -> torch.Tensor:
        with self._low():
            return self.disc(windows, z).float()

    def _values(self, obs_n: torch.Tensor, z: torch.Tensor) -> torch.Tensor:
        with self._low():
            return self.critic(obs_n, z).float()

    def demo_windows(self, clips: torch.Tensor, ends: torch.Tensor, k: int, stride: int = 1) -> torch.Tensor:
        """Normalised demo windows (B, k, A), gathered from the demo table normalised once per
        normaliser state: the same numbers as normalising each gathered window, without repeating
        the work for every frame of every overlapping window (measured: 12% less time per update).
        `stride`: only the frames a strided encoder reads."""
        count = float(self.amp_norm.count)
        if count != self._demo_norm_count:
            with torch.no_grad():
                self._demo_norm = self.amp_norm(self.table.data)
            self._demo_norm_count = count
        return self.table.windows(clips, ends, k, data=self._demo_norm, stride=stride)

    @torch.no_grad()
    def _resample_latents(self, mask: torch.Tensor) -> None:
        ids = torch.nonzero(mask).squeeze(-1)
        if ids.numel() == 0:
            return
        clips, ends = self.table.sample_latent_sources(ids.numel(), ENC_FRAMES, self.gen)
        self.src_clip[ids], self.src_end[ids] = clips, ends
        self.z[ids] = self.encode_sources(clips, ends).cpu()
        if self.cfg.track_mode == "timed":
            amp10 = torch.from_numpy(np.asarray(self.obs["amp_hist10"], dtype=np.float32)[ids.numpy()]).to(self.device)
            self.track_end[ids] = self.tracking.align_phase(amp10, clips, ends)
        self.latent_left[ids] = torch.randint(self.cfg.latent_steps_min, self.cfg.latent_steps_max,
                                              (ids.numel(),), generator=self.gen)
        self.latent_age[ids] = 0

    @torch.no_grad()
    def _match_reference_starts(self, ids: np.ndarray) -> None:
        """Envs `ids` that just started an episode from a reference state (clip c at time t) take the
        latent of the 2-s window of c that starts at t (`ref_start_latent`): the motion they are in."""
        start_clip = getattr(self.env, "start_clip", None)
        if not self.cfg.ref_start_latent or start_clip is None or len(ids) == 0:
            return
        ids = ids[start_clip[ids] >= 0]
        if len(ids) == 0:
            return
        clips = torch.from_numpy(start_clip[ids].copy())
        frames = torch.from_numpy(np.rint(self.env.start_time[ids] / self.dt).astype(np.int64))
        ends = torch.minimum(frames + ENC_FRAMES - 1, self.table.lengths[clips] - 1)
        t = torch.from_numpy(ids)
        self.src_clip[t], self.src_end[t] = clips, ends
        self.track_end[t] = torch.minimum(frames, self.table.lengths[clips] - 1)  # the motion it starts in
        self.z[t] = self.encode_sources(clips, ends).cpu()
        self.latent_left[t] = torch.randint(self.cfg.latent_steps_min, self.cfg.latent_steps_max,
                                            (len(ids),), generator=self.gen)
        self.latent_age[t] = self.cfg.track_terminate_grace  # on its motion from the first step: nothing to reach

    # ------------------------------------------------------------ fits before the first update (llc/fit.py)

    def finish_fit(self, metrics: dict[str, float]) -> None:
        """After a fit before the first update: the motion normaliser may have moved, the envs'
        latents come from the fitted encoder, and the fit's metrics are logged with the first update."""
        self._demo_norm_count = -1.0
        self.z = self.encode_sources(self.src_clip, self.src_end).detach().cpu()
        self._pending_metrics.update(metrics)

    # ------------------------------------------------------------ rollout

    def rollout(self) -> tuple[Rollout, dict[str, float]]:
        with rollout_threads(self.device):  # the cores to the simulator's threads (rl/threads.py)
            return self._rollout()

    @torch.no_grad()
    def _rollout(self) -> tuple[Rollout, dict[str, float]]:
        cfg, env = self.cfg, self.env
        t_max, n = cfg.horizon, env.num_envs
        ro = Rollout.empty(t_max, n, rollout_fields(env.obs_dim, cfg.latent_dim, env.num_actions, DISC_FRAMES, env.amp_dim))
        std = self.actor.log_std.exp().cpu()
        lengths: list[int] = []
        det_lengths: list[int] = []  # episodes of the envs that act with the mean most of the time
        off_track, key_error = 0, 0.0  # episodes ended by track_terminate; mean hand/foot error (m)
        mostly_det = self.explore_p < 0.5
        with self.timer.section("inference"):
            # A held latent is E(its source window) under the current encoder, not the encoder of the
            # update that drew it (which has moved by about 0.2 since): the actions are sampled with
            # the same z that the update's log-probabilities, values and rewards use.
            held = torch.nonzero(self.latent_left > 0).squeeze(-1)
            if held.numel():
                self.z[held] = self.encode_sources(self.src_clip[held], self.src_end[held]).cpu()
        for t in range(t_max):
            with self.timer.section("inference"):
                self._resample_latents(self.latent_left <= 0)
                obs = torch.from_numpy(np.asarray(self.obs["obs"], dtype=np.float32))
                mean = self.actor(self.obs_norm(obs.to(self.device)), self.z.to(self.device)).cpu()
                stoch = ppo.exploration_mask(self.explore_p, self.gen)
                noise = torch.randn(mean.shape, generator=self.gen) * std
                act = torch.where(stoch[:, None], mean + noise, mean)
            with self.timer.section("simulation"):
                nxt, reward, done, info = env.step(act.clamp(-1.0, 1.0).numpy())
            done_t = torch.from_numpy(np.asarray(done, dtype=bool))
            amp10 = np.asarray(nxt["amp_hist10"], dtype=np.float32).copy()
            next_obs = np.asarray(nxt["obs"], dtype=np.float32).copy()
            if done_t.any():
                d = np.asarray(done, dtype=bool)
                amp10[d] = info["final_obs"]["amp_hist10"][d]
                next_obs[d] = info["final_obs"]["obs"][d]
            ro.obs[t], ro.latents[t], ro.actions[t], ro.means[t], ro.stochastic[t] = obs, self.z, act, mean, stoch
            ro.src_clip[t], ro.src_end[t] = self.src_clip, self.src_end
            self.track_end = torch.minimum(self.track_end + 1, self.table.lengths[self.src_clip] - 1)
            ro.track_end[t] = self.track_end
            terminated = torch.from_numpy(np.asarray(info["terminated"], dtype=bool)) & done_t
            if cfg.track_mode == "timed":
                err = self.tracking.key_errors(torch.from_numpy(amp10[:, -1]), self.src_clip, self.track_end)
                key_error += float(err.mean()) / t_max
                if cfg.track_terminate > 0:  # ends like a fall: the state after the step is final, no bootstrap
                    off = ((err > cfg.track_terminate) & (self.latent_age + 1 >= cfg.track_terminate_grace) & ~done_t
                           & ~torch.from_numpy(np.asarray(info.get("recovering", False), dtype=bool)))
                    if off.any():
                        env.reset_idx(np.flatnonzero(off.numpy()))
                        nxt = env.observe()
                        done_t, terminated = done_t | off, terminated | off
                        off_track += int(off.sum())
            ro.amp10[t], ro.next_obs[t] = torch.from_numpy(amp10), torch.from_numpy(next_obs)
            ro.task_reward[t] = torch.from_numpy(np.asarray(reward, dtype=np.float32))
            ro.done[t] = done_t
            ro.terminated[t] = terminated
            ro.timeout[t] = torch.from_numpy(np.asarray(info["timeout"], dtype=bool)) & done_t & ~terminated
            self.ep_steps += 1
            self.latent_age += 1
            lengths += self.ep_steps[done_t].tolist()
            det_lengths += self.ep_steps[done_t & mostly_det].tolist()
            self.ep_steps[done_t] = 0
            self.latent_left -= 1
            self.latent_left[done_t] = 0  # a new episode gets a new latent
            self._match_reference_starts(np.flatnonzero(done_t.numpy()))
            self.obs = nxt
        n_done = int(ro.done.sum())
        n_fall = int(ro.terminated.sum()) - off_track
        self.counters["steps"] += t_max * n
        self.counters["episodes"] += n_done
        self.counters["falls"] += n_fall
        stats = {
            "episode/length": float(np.mean(lengths)) if lengths else float("nan"),
            # Deterministic actions are what play-llc and the high-level policy use; the noisy
            # envs fall far sooner (holding the rest pose: never vs about 2 s with sigma 0.055).
            "episode/length_deterministic": float(np.mean(det_lengths)) if det_lengths else float("nan"),
            "episode/ended": float(n_done),
            "episode/fall_rate": n_fall / n_done if n_done else float("nan"),
            "episode/falls_per_1k_steps": 1000.0 * n_fall / (t_max * n),
            "episode/running_length": float(self.ep_steps.float().mean()),
            "reward/task": float(ro.task_reward.mean()),
            "explore/stochastic_share": float(ro.stochastic.float().mean()),
        }
        if cfg.track_mode == "timed":
            stats["track/key_error_m"] = key_error
        if cfg.track_terminate > 0:
            stats["episode/off_track_per_1k_steps"] = 1000.0 * off_track / (t_max * n)
        return ro, stats

    # ------------------------------------------------------------ update

    def update(self) -> dict[str, float]:
        """One rollout and one PPO/discriminator/encoder update; returns the metrics line."""
        t0 = time.perf_counter()
        sim0, inf0 = self.timer.totals["simulation"], self.timer.totals["inference"]
        ro, metrics = self.rollout()
        self._in_update = True
        try:
            with self.timer.section("inference"), self._one_cast():
                batch = self._prepare(ro, metrics)
            metrics.update(self._optimise(batch))
        finally:
            self._in_update = False
        metrics.update(self._pending_metrics)
        self._pending_metrics = {}
        with self.timer.section("update/replay"):
            self.replay.push(batch["amp10"], batch["src_clip"], batch["src_end"])
        self.counters["update"] += 1
        dt = time.perf_counter() - t0
        self.counters["seconds"] += dt
        metrics["time/update_s"] = dt
        metrics["time/steps_per_s"] = self.cfg.horizon * self.env.num_envs / dt
        metrics["time/simulation_s"] = self.timer.totals["simulation"] - sim0
        metrics["time/inference_s"] = self.timer.totals["inference"] - inf0
        metrics["update"] = self.counters["update"]
        metrics["steps"] = self.counters["steps"]
        return metrics

    @torch.no_grad()
    def _prepare(self, ro: Rollout, metrics: dict[str, float]) -> dict[str, torch.Tensor]:
        """Normaliser updates, fresh latents, rewards, values, GAE and old log-probs (flattened)."""
        cfg, dev = self.cfg, self.device
        t_max, n = ro.done.shape
        flat = lambda x: x.reshape(t_max * n, *x.shape[2:]).to(dev)  # noqa: E731
        obs, next_obs, amp10 = flat(ro.obs), flat(ro.next_obs), flat(ro.amp10)
        if cfg.update_normalizers:  # off: keep what the first fit set (the fitted actor's inputs stay put)
            self.obs_norm.update(obs)
            demo_frames = self.table.data[torch.randint(0, self.table.data.shape[0], (obs.shape[0],), generator=self.gen)]
            self.amp_norm.update(torch.cat([amp10[:, -1], demo_frames]))
        src_clip = ro.src_clip.reshape(-1)  # indices: on the CPU
        src_end = ro.src_end.reshape(-1)
        z = self.encode_sources(src_clip, src_end)
        metrics["encoder/latent_drift"] = float((z - flat(ro.latents)).norm(dim=-1).mean())
        obs_n = self.obs_norm(obs)
        logits = self._discriminate(self.amp_norm(self.disc.frames(amp10)), z)
        r_disc = L.disc_reward(logits, cfg.disc_reward_scale)
        rewards = r_disc + cfg.task_reward_weight * flat(ro.task_reward)
        if cfg.track_reward_weight > 0:
            dist = self.tracking.distances(amp10, src_clip, src_end, ro.track_end.reshape(-1))
            r_track = L.tracking_reward(dist, cfg.track_reward_scale)
            rewards = rewards + cfg.track_reward_weight * r_track
            metrics["reward/track"] = float(r_track.mean())
            metrics["track/distance"] = float(dist.mean())
        values = self.value_norm.denormalize(self._values(obs_n, z))
        next_values = self._next_values(ro, obs, next_obs, z, values)
        shape = (t_max, n)
        adv, returns = ppo.gae(rewards.view(shape), values.view(shape), next_values.view(shape),
                             ro.terminated.to(dev), ro.done.to(dev), cfg.gamma, cfg.gae_lambda)
        adv, returns = adv.reshape(-1), returns.reshape(-1)
        self.value_norm.update(returns)
        # The rollout's own means while the normalisers stay put (the same actor, inputs and latents:
        # equal up to float rounding, as the latents are); recomputed after a normaliser update.
        old_mean = self.actor(obs_n, z) if cfg.update_normalizers else flat(ro.means)
        old_logp = self.actor.log_prob(old_mean, flat(ro.actions))
        metrics.update({
            "reward/disc": float(r_disc.mean()),
            "reward/total": float(rewards.mean()),
            "disc/agent_prob": float(torch.sigmoid(logits).mean()),
            "value/mean": float(values.mean()),
            "value/return_mean": float(returns.mean()),
            "value/advantage_std": float(adv.std()),
        })
        return {
            "obs_n": obs_n, "actions": flat(ro.actions), "stochastic": flat(ro.stochastic),
            "src_clip": src_clip, "src_end": src_end, "z": z, "amp10": amp10,
            "old_logp": old_logp, "old_mean": old_mean, "old_values": self.value_norm(values),
            "targets": self.value_norm(returns), "adv": ppo.normalize_advantages(adv),
        }

    @torch.no_grad()
    def _next_values(self, ro: Rollout, obs: torch.Tensor, next_obs: torch.Tensor, z: torch.Tensor,
                     values: torch.Tensor) -> torch.Tensor:
        """V(state after step t, z_t), denormalised, (T * N,). Where an env went on under the same
        latent, that state is the next step's observation bit for bit (checked here, row by row)
        and its value is already in `values`; the critic runs only on the rest (the episodes that
        ended, the rollout's last step, a newly drawn latent): about 1 row in 20 on llc_cpu.toml."""
        t_max, n = ro.done.shape
        same = torch.zeros(t_max, n, dtype=torch.bool)
        same[:-1] = ~ro.done[:-1] & (ro.src_clip[1:] == ro.src_clip[:-1]) & (ro.src_end[1:] == ro.src_end[:-1])
        same = same.reshape(-1).to(obs.device)
        same[:-n] &= (next_obs[:-n] == obs[n:]).all(-1)
        out = torch.empty_like(values)
        out[:-n] = values[n:]
        rest = torch.nonzero(~same).squeeze(-1)
        if rest.numel():
            out[rest] = self.value_norm.denormalize(self._values(self.obs_norm(next_obs[rest]), z[rest]))
        return out

    def _agent_negatives(self, batch: dict[str, torch.Tensor], idx: torch.Tensor, z_idx: torch.Tensor,
                         n: int) -> tuple[torch.Tensor, torch.Tensor]:
        """n policy windows (raw) for the discriminator, from minibatch `idx` and the replay buffer,
        with latents from the *current* encoder (no gradient): `z_idx` (len(idx), Z) are the
        minibatch's, the replayed windows' sources are encoded here. Demo positives get their
        latents from the current encoder too; latents from an older one (the rollout's, a replayed
        window's) would let the discriminator tell agent from demo by z alone, and its positive
        term would then drag the encoder after it (measured: the encoder collapsed, every window
        to nearly one latent, within 250 updates)."""
        n_rep = int(round(n * self.cfg.replay_fraction)) if self.replay.size > 0 else 0
        pick = torch.randint(0, idx.numel(), (n - n_rep,), generator=self.gen)
        w, z = batch["amp10"][idx[pick]], z_idx.detach()[pick]
        if n_rep:
            rw, rc, re = self.replay.sample(n_rep, self.gen)
            with torch.no_grad():
                rz = self.encode_sources(rc, re)
            w, z = torch.cat([w, rw]), torch.cat([z, rz])
        return w, z

    def _disc_terms(self, batch: dict[str, torch.Tensor], idx: torch.Tensor,
                    z_idx: torch.Tensor) -> tuple[torch.Tensor, dict[str, torch.Tensor]]:
        cfg = self.cfg
        nd = cfg.disc_minibatch
        clips, end60, end10 = self.demo.sample(nd, self.gen)
        k_gp = cfg.disc_grad_penalty_every
        with_gp = self._disc_steps % k_gp == 0
        self._disc_steps += 1
        w10 = self.demo_windows(clips, end10, DISC_FRAMES, self.disc.stride)  # the frames it reads
        # the penalty on the first k demo windows (disc_grad_penalty_rows; a random sample already)
        k = min(cfg.disc_grad_penalty_rows or nd, nd) if with_gp else 0
        w_gp = w10.requires_grad_() if k == nd else w10[:k].clone().requires_grad_() if k else None
        if 0 < k < nd:
            w10 = torch.cat([w_gp, w10[k:]])
        agent_w, agent_z = self._agent_negatives(batch, idx, z_idx, nd)
        perm = torch.randperm(nd, generator=self.gen) if cfg.disc_loss == "ternary" else None
        # Encoder regularisers on the same demo windows: alignment with a window up to 0.5 s away,
        # encoded in the same pass as the demo latents (each distinct window once).
        shift = max(1, int(round(cfg.enc_align_max_dt / self.dt)))
        end_b = self.table.shift_ends(clips, end60, shift, ENC_FRAMES, self.gen)
        z_demo, z_b = self.encode_sources(torch.cat([clips, clips]), torch.cat([end60, end_b])).split(nd)
        # the demo windows, and (ternary) again under a latent from another clip: mismatched pairs
        mate = perm if perm is not None else torch.arange(nd)  # binary: every window its own latent, no pairs
        rows = (clips[mate] != clips).nonzero().squeeze(1)
        with self._low():
            pos, mis = self.disc.with_pairs(w10, z_demo, rows.to(self.device), z_demo[mate[rows].to(self.device)], split=k)
        pos, mis = pos.float(), mis.float()
        agent = self._discriminate(self.amp_norm(self.disc.frames(agent_w)), agent_z)
        d = L.ternary_disc_loss(pos, agent, mis) if perm is not None else L.binary_disc_loss(pos, agent)
        gp = L.gradient_penalty(pos[:k], w_gp) if k else pos.new_zeros(())
        logit_l2 = L.l2_sum([self.disc.logit.weight])
        wd = L.l2_sum(self.disc.weight_params())
        align = L.alignment_loss(z_demo, z_b)
        unif = L.uniformity_loss(z_demo)
        disc_loss = d["loss"] + cfg.disc_logit_reg * logit_l2 + cfg.disc_grad_penalty * k_gp * gp + cfg.disc_weight_decay * wd
        total = cfg.disc_coef * disc_loss + cfg.enc_align_coef * align + cfg.enc_uniform_coef * unif
        with torch.no_grad():
            terms = {
                "loss/disc": d["loss"], "loss/disc_demo": d["pos"], "loss/disc_agent": d["agent"],
                "loss/disc_mismatch": d.get("mismatch", torch.zeros(())),
                "loss/grad_penalty": gp * k_gp, "loss/logit_l2": logit_l2, "loss/weight_decay": wd,
                "loss/enc_alignment": align, "loss/enc_uniformity": unif,
                "disc/acc_demo": (pos > 0).float().mean(), "disc/acc_agent": (agent < 0).float().mean(),
                "disc/acc_mismatch": (mis < 0).float().mean() if mis.numel() else torch.tensor(float("nan")),
                "disc/demo_logit": pos.mean(), "disc/agent_logit": agent.mean(),
            }
        return total, terms

    def _optimise(self, batch: dict[str, torch.Tensor]) -> dict[str, float]:
        """PPO's epochs of minibatches with the discriminator and encoder terms added to each loss."""

        def forward(idx: torch.Tensor) -> ppo.PolicyOutput:
            z = self.encode_sources(batch["src_clip"][idx], batch["src_end"][idx])
            obs_n = batch["obs_n"][idx]
            mean = self.actor(obs_n, z)
            return ppo.PolicyOutput(mean, self.actor.log_prob(mean, batch["actions"][idx]), self._values(obs_n, z), z)

        def extra(idx: torch.Tensor, out: ppo.PolicyOutput) -> tuple[torch.Tensor, dict[str, torch.Tensor]]:
            return self._disc_terms(batch, idx, out.context)

        self._disc_steps = 0  # minibatches of this update (disc_grad_penalty_every counts them)
        settings, group = self.ppo, self.opt.param_groups[0]
        held = self.counters["update"] < self.cfg.actor_warmup_updates
        if held:  # actor_warmup_updates: the critic learns the first policy's values before it moves
            lr, group["lr"] = group["lr"], 0.0
            settings = dataclasses.replace(settings, desired_kl=0.0)
        try:
            return ppo.ppo_update(self.opt, batch, settings, self.gen, forward, self.actor.log_std.exp(), extra,
                                  self.timer, "update/disc_encoder_forward", self._one_cast)
        finally:
            if held:
                group["lr"] = lr

    # ------------------------------------------------------------ state

    def state_dict(self) -> dict[str, Any]:
        """Everything needed to continue bit for bit (tensors and plain types only)."""
        from anyskill_cli.runs.checkpoint import learner_state, to_saveable

        state = learner_state(self.networks(), self.normalizers(), self.opt, self.gen, self.counters, self.env)
        state["buffers"] = {"demo": self.demo.state_dict(), "replay": self.replay.state_dict()}
        state["envs"] = {"obs": to_saveable(self.obs), "z": self.z, "src_clip": self.src_clip, "src_end": self.src_end,
                         "latent_left": self.latent_left, "ep_steps": self.ep_steps, "track_end": self.track_end,
                         "latent_age": self.latent_age}
        return state

    def load_state_dict(self, state: dict[str, Any]) -> bool:
        """Restore a `state_dict`; returns False when the env state could not be restored (env reset)."""
        from anyskill_cli.runs.checkpoint import restore_env, restore_modules, to_numpy

        restore_modules(state, self.networks(), self.normalizers(), self.gen)
        # The action noise is a setting, not a weight: `--resume RUN --set log_std=X` takes effect
        # (the saved config gives the same value when it is not set).
        self.actor.log_std.fill_(self.cfg.log_std)
        try:
            self.opt.load_state_dict(state["optimizer"])
            self.replay.load_state_dict(state["buffers"]["replay"])
        except (ValueError, KeyError) as e:
            raise AnyskillError(f"this checkpoint was saved by an older train-llc ({e}); it can be played "
                                "but not resumed: start a new run") from None
        self.demo.load_state_dict(state["buffers"]["demo"])
        self.counters.update(state["counters"])
        envs = state["envs"]
        self.z, self.src_clip, self.src_end = envs["z"].clone(), envs["src_clip"].clone(), envs["src_end"].clone()
        self.latent_left, self.ep_steps = envs["latent_left"].clone(), envs["ep_steps"].clone()
        if "track_end" in envs:  # runs saved before track_mode have none (and track 'nearest')
            self.track_end = envs["track_end"].clone()
        if "latent_age" in envs:  # runs saved before track_terminate: every latent counts as held long enough
            self.latent_age = envs["latent_age"].clone()
        else:
            self.latent_age.fill_(self.cfg.track_terminate_grace)
        if restore_env(self.env, state):
            self.obs = to_numpy(envs["obs"])
            return True
        self.obs = self.env.reset()
        self.latent_left.zero_()
        self.ep_steps.zero_()
        self._match_reference_starts(np.arange(self.env.num_envs))
        return False

    def arch(self) -> dict[str, dict[str, Any]]:
        return {k: m.arch for k, m in self.networks().items()}


def mean_pose_action(env: Any) -> np.ndarray:
    """The action (28,) whose PD targets are the motion library's mean DoF positions (clip-weighted).

    Initial actor bias choices (`actor_init`): 'zero' targets the range centres (knees half
    bent); held from the standing start, the rest pose ('standing', every hinge 0) stays up for
    10 s and more, while the library's mean pose ('motion_mean') and single clip frames fall in
    about 2 s (measured on three Bandai gesture clips).
    """
    lib = getattr(env, "motion_lib", None)
    if lib is None:
        raise AnyskillError("actor_init = 'motion_mean' needs an environment with a motion library")
    pose = np.zeros(env.num_actions)
    for k in range(lib.num_clips):
        times = np.linspace(0.0, float(lib.durations[k]), 64)
        pose += lib.weights[k] * lib.state(np.full(len(times), k), times).dof_pos.mean(axis=0)
    return spec.pose_action(pose / float(np.sum(lib.weights)))
