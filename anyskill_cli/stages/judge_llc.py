"""The snapshot judge (`anyskill play-llc RUN --snapshots`): a run's policy snapshots scored by one discriminator.

The judge is the discriminator of the checkpoint given (a run directory: its last checkpoint).
The discriminator reward logged during training is scored by a discriminator that learns alongside
the policy: as the policy improves, the discriminator sharpens, so the logged reward can stay
flat while imitation gets better. Here every snapshot (checkpoints/policy_*.pt and the judging
checkpoint) is rolled out the same way, like play-llc: `envs_per_clip` envs per clip from the
standing pose, deterministic actions, each clip's latent from the snapshot's own encoder, no resets.
Every 10-frame window after the first 10 steps is scored by the same judge, the judging checkpoint's
discriminator with that checkpoint's encoder latent of the clip, through the training reward
r = -log(1 - sigmoid(D)) * disc_reward_scale. Per snapshot: the judge's mean reward (overall and per
clip), the share of env-steps on which the env's fall rule does not hold, the share of envs that fell,
the latent retrieval accuracy of play-llc (the snapshot's own encoder), the rollouts' hand
speed as a share of each clip's own (mean over clips; 0 for a policy that only holds poses), and
play-llc's DTW pose error and joint-speed ratio (`eval.fidelity`, mean over clips; per clip also the
root-speed and pelvis-range ratios).
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

PANELS = ("judge/reward", "judge/upright", "judge/fell", "judge/retrieval", "judge/hand_speed_ratio",
          "judge/pose_error", "judge/joint_speed_ratio")


@dataclass
class JudgeResult:
    out: Path
    rows: list[dict[str, Any]]
    plot: Path
    judge: Path  # the checkpoint whose discriminator scored every snapshot
    judge_update: int

    def summary(self) -> str:
        lines = [f"play-llc --snapshots: {len(self.rows)} snapshots judged by the discriminator of update "
                 f"{self.judge_update} ({self.judge.name})"]
        lines.append(f"  {'update':>7} {'steps':>10} {'reward':>8} {'upright':>8} {'fell':>6} {'retrieval':>9} "
                     f"{'hand speed':>10} {'pose err':>8} {'joint speed':>11}")
        for r in self.rows:
            lines.append(f"  {r['update']:7d} {r['steps']:10d} {r['judge/reward']:8.3f} {r['judge/upright']:8.2f} "
                         f"{r['judge/fell']:6.2f} {r['judge/retrieval']:9.2f} {r['judge/hand_speed_ratio']:10.2f}"
                         f" {r['judge/pose_error']:8.3f} {none_dash(r['judge/joint_speed_ratio']):>11}")
        lines.append("  (hand and joint speed: the rollouts' as a share of the clip's own; pose error: DTW-aligned "
                     "body positions, m; means over clips)")
        lines.append(f"  table: {self.out / 'judge.jsonl'}")
        lines.append(f"  plot:  {self.plot}")
        return "\n".join(lines)


def none_dash(x: float | None) -> str:
    return "-" if x is None else f"{x:.2f}"


def snapshot_paths(latest: Path) -> list[Path]:
    """The policy snapshots beside checkpoint `latest` in update order, then `latest` itself unless
    a snapshot has its update."""
    snaps = sorted(latest.parent.glob("policy_*.pt"), key=lambda p: int(re.sub(r"\D", "", p.stem) or 0))
    updates = {int(re.sub(r"\D", "", p.stem) or 0) for p in snaps}
    last = json.loads(latest.with_suffix(".json").read_text()).get("counters", {}).get("update")
    return snaps + ([latest] if last not in updates else [])


def judge_snapshots(cfg: Any) -> JudgeResult:
    """`cfg` is a stages.play_llc.PlayLLCConfig (run, motions, out, steps, envs_per_clip, stride, seed)."""
    import numpy as np
    import torch

    from anyskill_cli.envs.interface import DISC_FRAMES, ENC_FRAMES
    from anyskill_cli.envs.observations import AMP_HANDS
    from anyskill_cli.errors import AnyskillError
    from anyskill_cli.eval.fidelity import clip_fidelity, clip_qpos
    from anyskill_cli.eval.rollout import latent_policy, rollout
    from anyskill_cli.llc import losses as L
    from anyskill_cli.llc.evaluation import Retrieval, clip_encodings, clip_hand_speeds, clip_latents, hand_speed
    from anyskill_cli.llc.networks import build
    from anyskill_cli.llc.policy import FrozenLLC
    from anyskill_cli.llc.setup import build_demo_table, make_play_env
    from anyskill_cli.progress import Progress
    from anyskill_cli.rl.normalizer import RunningNorm
    from anyskill_cli.runs.checkpoint import load, resolve
    from anyskill_cli.runs.plots import plot_learning_curves
    from anyskill_cli.stages.play_llc import library_and_out

    latest = resolve(cfg.run, "llc")
    tensors, meta = load(latest, "llc")
    if "discriminator" not in tensors["networks"]:
        raise AnyskillError(f"{latest}: this checkpoint has no discriminator; pass the run directory, "
                            "whose checkpoints/latest.pt has one")
    saved = meta["config"]
    _, lib, out = library_and_out(cfg, saved, latest)

    disc = build("discriminator", meta["arch"]["discriminator"]).eval()
    disc.load_state_dict(tensors["networks"]["discriminator"])
    judge_norm = RunningNorm(meta["arch"]["encoder"]["amp_dim"]).eval()
    judge_norm.load_state_dict(tensors["normalizers"]["amp"])
    final = FrozenLLC.load(latest)
    scale = float(saved.get("disc_reward_scale", 2.0))

    k_clips, per = lib.num_clips, max(1, cfg.envs_per_clip)
    env_clip = torch.arange(k_clips).repeat_interleave(per)
    paths = snapshot_paths(latest)
    rows: list[dict[str, Any]] = []
    table = None
    with Progress(len(paths) * cfg.steps, "judge", "steps") as bar, torch.no_grad():
        for path in paths:
            policy = FrozenLLC.load(path)
            env = make_play_env(saved, lib, k_clips * per, cfg.steps, cfg.seed)
            if table is None:
                table = build_demo_table(lib, float(env.control_dt))
                clip_speed = clip_hand_speeds(table, float(env.control_dt))
                references = clip_qpos(lib, float(env.control_dt))
                judge_z = clip_latents(clip_encodings(final, table, cfg.stride))[env_clip]
            retrieval = Retrieval(clip_encodings(policy, table, cfg.stride))
            z = clip_latents(retrieval.encodings)[env_clip]
            reward_sum, reward_n = torch.zeros(k_clips), torch.zeros(k_clips)

            def score(t: int, obs: dict, info: dict) -> None:
                if t + 1 >= DISC_FRAMES:
                    w = torch.as_tensor(np.asarray(obs["amp_hist10"]), dtype=torch.float32)
                    r = L.disc_reward(disc(judge_norm(w), judge_z), scale)
                    reward_sum.index_add_(0, env_clip, r)
                    reward_n.index_add_(0, env_clip, torch.ones_like(r))
                if (t + 1) % cfg.stride == 0 and t + 1 >= ENC_FRAMES:
                    retrieval.add(policy.encode(obs["amp_hist60"]).cpu(), env_clip)

            try:
                traj = rollout(env, latent_policy(policy, z), cfg.steps, on_step=score, progress=bar)
            finally:
                env.close()
            counters = policy.meta.get("counters", {})
            clip_reward = (reward_sum / reward_n.clamp(min=1)).tolist()
            upright = traj.upright_share.reshape(k_clips, per).mean(1)
            fell_clip = traj.fell.reshape(k_clips, per).mean(1)
            clip_retrieval = retrieval.per_clip(lib.names)
            dt = traj.dt
            hands = traj.amp[..., AMP_HANDS]
            speed_ratio = [hand_speed(hands[:, env_clip.numpy() == k], dt) / max(clip_speed[k], 1e-6)
                           for k in range(k_clips)]
            fidelity = [clip_fidelity(traj.qpos[:, env_clip.numpy() == k], references[k], dt) for k in range(k_clips)]
            joint_ratios = [f["joint_speed_ratio"] for f in fidelity if f["joint_speed_ratio"] is not None]
            rows.append({
                "update": int(counters.get("update", 0)), "steps": int(counters.get("steps", 0)),
                "checkpoint": str(path),
                "judge/reward": float(reward_sum.sum() / reward_n.sum().clamp(min=1)),
                "judge/upright": float(traj.upright_share.mean()),
                "judge/fell": float(traj.fell.mean()),
                "judge/retrieval": retrieval.overall()["accuracy"],
                "judge/hand_speed_ratio": float(np.mean(speed_ratio)),
                "judge/pose_error": float(np.mean([f["pose_error"] for f in fidelity])),
                "judge/joint_speed_ratio": float(np.mean(joint_ratios)) if joint_ratios else None,
                "per_clip": {name: {"reward": clip_reward[k], "upright": float(upright[k]),
                                    "fell": float(fell_clip[k]),
                                    "retrieval": clip_retrieval[name]["accuracy"],
                                    "hand_speed_ratio": speed_ratio[k], **fidelity[k]}
                             for k, name in enumerate(lib.names)},
            })
    table_path = out / "judge.jsonl"
    tmp = table_path.with_suffix(".tmp")
    tmp.write_text("".join(json.dumps(r) + "\n" for r in rows))
    tmp.replace(table_path)
    plot = plot_learning_curves(table_path, out / "judge.png", PANELS)
    return JudgeResult(out, rows, plot, latest, int(meta.get("counters", {}).get("update", 0)))
