"""The train-hlc learner: PPO on a high-level policy whose actions are latents of a frozen
low-level controller, rewarded by the image-text similarity of rendered frames (docs/method.md section 5).

One high-level step: the policy's latent (tanh mean + N(0, 0.1), normalised) is held for
`llc_steps` low-level control steps, in which the frozen controller acts deterministically; the
characters are rendered with the training camera (after every low-level step, or once at the end)
and the scorer's frame features are compared with each env's text (`hlc.rewards`). A state
projection (`scorer.from_states`, docs/method.md section 6) predicts the features from the states
instead, without rendering; every `projection_drift_every`-th high-level step those frames are
also rendered and scored by the projection's own scorer, and drift/* says how far the prediction
is from the truth. Episodes end
after `episode_steps` (timeout, bootstrapped), or early (terminated): head below `head_height`,
or, with probability `decrease_prob`, after `decrease_patience` consecutive decreases of the
similarity. The update is `rl.ppo.ppo_update` with no extra terms.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np
import torch

from anyskill_cli.hlc import rewards as R
from anyskill_cli.hlc.config import TrainHLCConfig
from anyskill_cli.hlc.networks import HighLevelCritic, HighLevelPolicy
from anyskill_cli.humanoid import spec
from anyskill_cli.rl import ppo
from anyskill_cli.rl.normalizer import RunningNorm
from anyskill_cli.rl.storage import PPO_FIELDS, Rollout
from anyskill_cli.rl.threads import rollout_threads
from anyskill_cli.rl.timer import Timer

ENV_STATE = ("ep_steps", "text_id", "text_left", "prev_sim", "dec_count", "fresh", "hist", "hist_n")  # per env, saved
PANELS = ("reward/total", "reward/clip", "reward/latent", "similarity/mean", "episode/length", "et/head_rate",
          "et/decrease_rate", "loss/actor", "loss/critic", "ppo/clip_fraction", "ppo/kl", "time/steps_per_s")


class HLCTrainer:
    def __init__(self, cfg: TrainHLCConfig, env: Any, llc: Any, scorer: Any, texts: list[str],
                 weights: list[float], bank: torch.Tensor, renderer: Any, camera: Any, device: str = "cpu"):
        self.cfg, self.env, self.llc, self.scorer = cfg, env, llc, scorer
        self.renderer, self.camera, self.device = renderer, camera, device
        self.texts = list(texts)
        n = env.num_envs
        torch.manual_seed(cfg.seed)
        self.gen = torch.Generator().manual_seed(cfg.seed)
        self.text_feat = scorer.encode_texts(self.texts).float()  # (T, D), cached for the run
        self.text_weights = torch.as_tensor(weights, dtype=torch.float64) / float(sum(weights))
        self.baseline_feat = scorer.encode_texts([cfg.vlmrm_baseline]).float()[0] if cfg.reward == "vlmrm" else None
        self.bank = bank.float()
        z_dim = llc.latent_dim
        self.feat_dim = int(self.text_feat.shape[1])
        in_dim = env.obs_dim + (self.feat_dim if cfg.general else 0)
        self.policy = HighLevelPolicy(in_dim, cfg.actor_hidden, z_dim, cfg.action_std).to(device)
        self.critic = HighLevelCritic(in_dim, cfg.critic_hidden).to(device)
        self.obs_norm = RunningNorm(env.obs_dim).to(device)
        self.value_norm = RunningNorm((), clip=0.0).to(device)
        self.opt = torch.optim.Adam([{"params": list(self.policy.parameters())},
                                     {"params": list(self.critic.parameters())}], lr=cfg.lr)
        self.ppo = ppo.PPOSettings.from_config(cfg)
        self.counters = {"update": 0, "steps": 0, "hlc_steps": 0, "episodes": 0, "seconds": 0.0}
        self.steps_per_update = cfg.horizon * n * cfg.llc_steps  # control steps
        self.timer = Timer()
        # Per-env state carried across updates.
        self.obs = env.reset()
        self.ep_steps = torch.zeros(n, dtype=torch.long)
        self.text_id = torch.zeros(n, dtype=torch.long)
        self.text_left = torch.zeros(n, dtype=torch.long)  # 0: draw a text before the next step
        self.prev_sim = torch.zeros(n)
        self.dec_count = torch.zeros(n, dtype=torch.long)
        self.fresh = torch.ones(n, dtype=torch.bool)  # first step of an episode: no previous similarity
        self.hist = torch.zeros(cfg.avgpool_frames, n, self.feat_dim)  # recent frame features (avgpool)
        self.hist_n = torch.zeros(n, dtype=torch.long)
        self.from_states = bool(getattr(scorer, "from_states", False))
        self._drift: list[tuple[torch.Tensor, torch.Tensor, torch.Tensor]] = []  # (pred sim, true sim, cosine)
        self.recorder: Any = None  # set by the stage for --record-states: a projection.recorder.StateRecorder

    # ------------------------------------------------------------ pieces

    def policy_input(self, obs: np.ndarray | torch.Tensor, text_id: torch.Tensor) -> torch.Tensor:
        """Normalised observation (N, O), with the text feature appended for the general policy."""
        x = self.obs_norm(torch.as_tensor(np.asarray(obs), dtype=torch.float32).to(self.device))
        if self.cfg.general:
            x = torch.cat([x, self.text_feat[text_id].to(self.device)], dim=-1)
        return x

    def _draw_texts(self, mask: torch.Tensor) -> None:
        ids = torch.nonzero(mask).squeeze(-1)
        if ids.numel() == 0:
            return
        self.text_id[ids] = torch.multinomial(self.text_weights, ids.numel(), replacement=True, generator=self.gen)
        self.text_left[ids] = torch.randint(self.cfg.text_steps_min, self.cfg.text_steps_max, (ids.numel(),),
                                            generator=self.gen)

    def _frames_features(self, frames: list[np.ndarray], step: int = 0, drift: bool = True) -> torch.Tensor:
        """qpos of F frames (each (N, 35)) -> unit features (F, N, D): rendered and scored, or, with a
        state projection, predicted from the states (`step`: the run's high-level step, for drift
        checks; `drift`: False for frames outside training, which are neither checked nor recorded)."""
        q = np.concatenate(frames)
        if self.from_states:
            with self.timer.section("project"):
                feats = self.scorer.encode_states(q, np.asarray(self.camera.eye, dtype=np.float64)).float()
            every = self.cfg.projection_drift_every
            if drift and every and step % every == 0:
                self._check_drift(q, feats.view(len(frames), self.env.num_envs, -1))
        else:
            with self.timer.section("render"):
                images = self.renderer.render(q, self.camera)
            with self.timer.section("score"):
                feats = self.scorer.encode_images(images).float()
            if drift and self.recorder is not None:
                with self.timer.section("record"):
                    self._record(q, feats, len(frames))
        return feats.view(len(frames), self.env.num_envs, -1)

    def _record(self, q: np.ndarray, feats: torch.Tensor, n_frames: int) -> None:
        """Hand the rendered frames and their features to the recorder; frames numbered by control step."""
        k = self.cfg.llc_steps
        after = np.arange(1, k + 1) if n_frames == k and self.cfg.render_every_llc_step else np.array([k])
        frames = self.ep_steps.numpy()[None, :] * k + after[:, None]  # (F, N)
        self.recorder.add_frames(q, self.camera.eye, feats.numpy(), self.text_id.numpy(), frames)

    def _check_drift(self, q: np.ndarray, pred: torch.Tensor) -> None:
        """Render the frames the projection just scored, score them with its own scorer, keep both similarities."""
        with self.timer.section("render"):
            images = self.renderer.render(q, self.camera)
        with self.timer.section("score"):
            true = self.scorer.encode_images(images).float().view_as(pred)
        text = self.text_feat[self.text_id]
        self._drift.append((R.similarity(pred, text).flatten(), R.similarity(true, text).flatten(),
                            (pred * true).sum(-1).flatten()))

    def _drift_stats(self) -> dict[str, float]:
        """drift/*: predicted and true similarity to the text of the frames checked in this rollout."""
        if not self._drift:
            return {}
        pred, true, cos = (torch.cat(x) for x in zip(*self._drift))
        self._drift = []
        out = {"drift/sim_pred": float(pred.mean()), "drift/sim_true": float(true.mean()),
               "drift/sim_gap": float((pred - true).mean()), "drift/sim_abs_error": float((pred - true).abs().mean()),
               "drift/feature_cosine": float(cos.mean()), "drift/frames": float(len(pred))}
        if len(pred) >= 3 and float(pred.std()) > 0 and float(true.std()) > 0:
            out["drift/sim_corr"] = float(torch.corrcoef(torch.stack([pred, true]))[0, 1])
        return out

    def _reward(self, feats: torch.Tensor, z: torch.Tensor, body: Any) -> tuple[torch.Tensor, dict[str, torch.Tensor], torch.Tensor]:
        """Total reward (N,), its terms by name, and the raw mean similarity (N,) for early termination."""
        cfg = self.cfg
        text = self.text_feat[self.text_id]
        sim = R.similarity(feats, text)  # (F, N)
        raw = sim.mean(0)
        hist = torch.cat([self.hist, feats])[-cfg.avgpool_frames:]
        self.hist_n = torch.clamp(self.hist_n + feats.shape[0], max=cfg.avgpool_frames)
        self.hist = hist
        terms: dict[str, torch.Tensor] = {}
        if cfg.reward == "published":
            terms["clip"] = 0.5 * (0.8 * (sim + cfg.similarity_offset)).mean(0)
            terms["latent"] = 0.4 * R.latent_match(z, self.bank)
        else:
            if cfg.reward == "cosine":
                img = raw
            elif cfg.reward == "vlmrm":
                img = R.vlmrm(feats, text, self.baseline_feat.expand_as(text), cfg.vlmrm_alpha).mean(0)
            elif cfg.reward == "clip-s":
                img = R.clip_s(sim, cfg.clip_s_scale).mean(0)
            else:  # avgpool over the valid recent frames
                valid = (torch.arange(cfg.avgpool_frames)[:, None] >= cfg.avgpool_frames - self.hist_n[None]).float()
                img = R.avgpool_similarity(hist * valid[..., None], text)  # the mean's scale does not matter
            terms["clip"] = cfg.clip_weight * (img + cfg.similarity_offset)
            terms["latent"] = cfg.latent_weight * R.latent_distance_reward(z, self.bank)
        if cfg.velocity_weight > 0:
            vel = torch.as_tensor(body.body_lin_vel[:, 0, :2], dtype=torch.float32)
            fwd = torch.as_tensor(body.body_rot[:, 0, :2, 0], dtype=torch.float32)
            fwd = fwd / fwd.norm(dim=-1, keepdim=True).clamp(min=1e-6)
            terms["velocity"] = cfg.velocity_weight * R.velocity_reward(vel, fwd, cfg.target_speed)
        total = sum(terms.values())
        return total, terms, raw

    @torch.no_grad()
    def search_start(self) -> dict[str, float]:
        """Start at the best demo latent (`start_search_steps` > 0): hold each latent of the bank for
        that many high-level steps, `num_envs` at a time from a fresh reset, score the frames for the
        texts (weighted), leave out those that drop the head below `head_height`, and move the
        policy's mean to the best (`HighLevelPolicy.start_at`). The envs are reset afterwards.
        Returns the best and the median mean similarity, and the best's index in the bank."""
        cfg, env, n = self.cfg, self.env, self.env.num_envs
        k_all = self.bank.shape[0]
        weights = self.text_weights.float()
        score, up = torch.empty(k_all), torch.ones(k_all, dtype=torch.bool)
        for first in range(0, k_all, n):
            idx = torch.arange(first, min(first + n, k_all))
            z = self.bank[idx[torch.arange(n) % len(idx)]]  # the last round repeats latents to fill the envs
            obs = env.reset()
            total, fell = torch.zeros(n), torch.zeros(n, dtype=torch.bool)
            for _ in range(cfg.start_search_steps):
                for _ in range(cfg.llc_steps):
                    obs, _, _, _ = env.step(self.llc.act(obs["obs"], z))
                feats = self._frames_features([env.qpos()], drift=False)[0]  # (N, D)
                total += (feats @ self.text_feat.T) @ weights
                fell |= torch.as_tensor(env.body_states.body_pos[:, spec.HEAD_ID, 2]) < cfg.head_height
            score[idx] = (total / cfg.start_search_steps)[:len(idx)]
            if cfg.head_termination:
                up[idx] = ~fell[:len(idx)]
        kept = int(up.sum())
        if not kept:  # every latent drops the head: rank them all
            up[:] = True
        best = int(torch.argmax(torch.where(up, score, -torch.inf)))
        self.policy.start_at(self.bank[best])
        self.obs = env.reset()
        return {"start/similarity": float(score[best]), "start/median": float(score[up].median()),
                "start/index": float(best), "start/kept": float(kept)}

    # ------------------------------------------------------------ rollout

    def rollout(self) -> tuple[Rollout, dict[str, float]]:
        with rollout_threads(self.device):  # the cores to the simulator's threads (rl/threads.py)
            return self._rollout()

    @torch.no_grad()
    def _rollout(self) -> tuple[Rollout, dict[str, float]]:
        cfg, env = self.cfg, self.env
        t_max, n = cfg.horizon, env.num_envs
        z_dim = self.policy.arch["latent_dim"]
        fields = {"obs": ((env.obs_dim,), torch.float32), "next_obs": ((env.obs_dim,), torch.float32),
                  "text_id": ((), torch.long), "actions": ((z_dim,), torch.float32), "reward": ((), torch.float32),
                  "similarity": ((), torch.float32), **PPO_FIELDS}
        ro = Rollout.empty(t_max, n, fields)
        sums: dict[str, float] = {}
        lengths: list[int] = []
        head_stops = dec_stops = 0
        std = self.policy.log_std.exp()
        for t in range(t_max):
            self._draw_texts(self.text_left <= 0)
            with self.timer.section("inference"):
                obs = np.asarray(self.obs["obs"], dtype=np.float32)
                mean = self.policy(self.policy_input(obs, self.text_id)).cpu()
                act = mean + torch.randn(mean.shape, generator=self.gen) * std.cpu()
                z = HighLevelPolicy.to_latent(act)
            frames: list[np.ndarray] = []
            for k in range(cfg.llc_steps):
                with self.timer.section("inference"):
                    a = self.llc.act(self.obs["obs"], z)
                with self.timer.section("simulation"):
                    self.obs, _, _, _ = env.step(a)
                if cfg.render_every_llc_step or k == cfg.llc_steps - 1:
                    frames.append(env.qpos())
            feats = self._frames_features(frames, self.counters["hlc_steps"] + t)
            body = env.body_states
            reward, terms, sim = self._reward(feats, z, body)
            self.ep_steps += 1
            self.dec_count = R.count_decreases(self.prev_sim, sim, self.dec_count, self.fresh)
            head = R.head_down(torch.as_tensor(body.body_pos[:, spec.HEAD_ID, 2]), cfg.head_height) \
                if cfg.head_termination else torch.zeros(n, dtype=torch.bool)
            u = torch.rand(n, generator=self.gen)
            dec = R.decrease_stop(self.dec_count, cfg.decrease_patience, cfg.decrease_prob, u) \
                if cfg.decrease_termination else torch.zeros(n, dtype=torch.bool)
            terminated = head | dec
            timeout = (self.ep_steps >= cfg.episode_steps) & ~terminated
            done = terminated | timeout
            ro.obs[t], ro.text_id[t], ro.actions[t] = torch.from_numpy(obs), self.text_id, act
            ro.next_obs[t] = torch.from_numpy(np.asarray(self.obs["obs"], dtype=np.float32))
            ro.reward[t], ro.similarity[t] = reward, sim
            ro.done[t], ro.terminated[t], ro.timeout[t] = done, terminated, timeout
            for name, val in terms.items():
                sums[f"reward/{name}"] = sums.get(f"reward/{name}", 0.0) + float(val.mean()) / t_max
            head_stops += int(head.sum())
            dec_stops += int((dec & ~head).sum())
            lengths += self.ep_steps[done].tolist()
            self.prev_sim = sim
            self.text_left -= 1
            ids = torch.nonzero(done).squeeze(-1)
            if ids.numel():
                env.reset_idx(ids.numpy())
                if self.recorder is not None:
                    self.recorder.episodes_ended(ids.numpy())
                self.obs = env.observe()
                self.ep_steps[ids] = 0
                self.dec_count[ids] = 0
                self.hist_n[ids] = 0
                self.text_left[ids] = 0  # a new episode draws its text
            self.fresh = done.clone()
        n_done = int(ro.done.sum())
        self.counters["steps"] += t_max * n * cfg.llc_steps
        self.counters["hlc_steps"] += t_max * n
        self.counters["episodes"] += n_done
        stats = {
            **sums,
            "reward/total": float(ro.reward.mean()),
            "similarity/mean": float(ro.similarity.mean()),
            "similarity/max": float(ro.similarity.max()),
            "episode/length": float(np.mean(lengths)) if lengths else float("nan"),
            "episode/ended": float(n_done),
            "episode/running_length": float(self.ep_steps.float().mean()),
            "et/head_rate": head_stops / n_done if n_done else 0.0,
            "et/decrease_rate": dec_stops / n_done if n_done else 0.0,
            "et/terminated_per_step": float(ro.terminated.float().mean()),
            **self._drift_stats(),
        }
        return ro, stats

    # ------------------------------------------------------------ update

    def update(self) -> dict[str, float]:
        t0 = time.perf_counter()
        ro, metrics = self.rollout()
        batch = self._prepare(ro, metrics)
        dev = self.device

        def forward(idx: torch.Tensor) -> ppo.PolicyOutput:
            x = batch["x"][idx]
            mean = self.policy(x)
            return ppo.PolicyOutput(mean, self.policy.log_prob(mean, batch["actions"][idx]), self.critic(x))

        metrics.update(ppo.ppo_update(self.opt, batch, self.ppo, self.gen, forward, self.policy.log_std.exp().to(dev),
                                      timer=self.timer))
        self.counters["update"] += 1
        dt = time.perf_counter() - t0
        self.counters["seconds"] += dt
        metrics.update({"time/update_s": dt, "time/steps_per_s": self.steps_per_update / dt,
                        "time/hlc_steps_per_s": self.cfg.horizon * self.env.num_envs / dt,
                        "update": self.counters["update"], "steps": self.counters["steps"]})
        for name in ("render", "score", "project", "record", "simulation", "inference"):
            metrics[f"time/{name}_s"] = self.timer.totals.get(name, 0.0)
        return metrics

    @torch.no_grad()
    def _prepare(self, ro: Rollout, metrics: dict[str, float]) -> dict[str, torch.Tensor]:
        cfg = self.cfg
        t_max, n = ro.shape
        obs, next_obs, text_id = ro.flat("obs").to(self.device), ro.flat("next_obs").to(self.device), ro.flat("text_id")
        self.obs_norm.update(obs)
        x, x_next = self.policy_input(obs, text_id), self.policy_input(next_obs, text_id)
        values = self.value_norm.denormalize(self.critic(x)).cpu()
        next_values = self.value_norm.denormalize(self.critic(x_next)).cpu()
        adv, returns = ppo.gae(ro.reward, values.view(t_max, n), next_values.view(t_max, n), ro.terminated, ro.done,
                               cfg.gamma, cfg.gae_lambda)
        adv, returns = adv.reshape(-1), returns.reshape(-1)
        self.value_norm.update(returns.to(self.device))
        actions = ro.flat("actions").to(self.device)
        old_mean = self.policy(x)
        metrics.update({"value/mean": float(values.mean()), "value/return_mean": float(returns.mean())})
        return {"x": x, "actions": actions, "old_mean": old_mean, "old_logp": self.policy.log_prob(old_mean, actions),
                "old_values": self.value_norm(values.to(self.device)), "targets": self.value_norm(returns.to(self.device)),
                "adv": ppo.normalize_advantages(adv).to(self.device)}

    # ------------------------------------------------------------ state

    def networks(self) -> dict[str, torch.nn.Module]:
        return {"policy": self.policy, "critic": self.critic}

    def normalizers(self) -> dict[str, RunningNorm]:
        return {"obs": self.obs_norm, "value": self.value_norm}

    def arch(self) -> dict[str, dict[str, Any]]:
        return {k: m.arch for k, m in self.networks().items()}

    def state_dict(self) -> dict[str, Any]:
        from anyskill_cli.runs.checkpoint import learner_state, to_saveable

        state = learner_state(self.networks(), self.normalizers(), self.opt, self.gen, self.counters, self.env)
        state["text_features"], state["latent_bank"] = self.text_feat, self.bank
        state["envs"] = {"obs": to_saveable(self.obs), **{k: getattr(self, k) for k in ENV_STATE}}
        return state

    def load_state_dict(self, state: dict[str, Any]) -> bool:
        from anyskill_cli.runs.checkpoint import restore_env, restore_modules, to_numpy

        restore_modules(state, self.networks(), self.normalizers(), self.gen)
        self.opt.load_state_dict(state["optimizer"])
        self.counters.update(state["counters"])
        for name in ENV_STATE:
            setattr(self, name, state["envs"][name].clone())
        if restore_env(self.env, state):
            self.obs = to_numpy(state["envs"]["obs"])
            return True
        self.obs = self.env.reset()
        return False
