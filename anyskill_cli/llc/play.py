"""The play-llc core: roll a trained low-level controller out under each clip's latent.

For clip k: z_k = normalise(mean of E(every 2-s window of clip k)); `envs_per_clip` envs start
from the standing pose and act deterministically with z_k held. Every `stride` steps, once an env
has 60 frames of its own motion, its window is encoded and matched to the nearest demo window
encoding (cosine); retrieval accuracy is the share whose nearest demo window belongs to clip k
(chance: 1 / number of clips). Hand speed (m/s, relative to the pelvis, over 1/6-s steps) compares
how much the rollouts move against the clip itself: a policy that holds a clip's pose without its motion
(a wave without the waving) scores near zero. One video per clip shows the first of its envs.
Imports of torch and MuJoCo stay inside functions (the CLI imports this module for --help).
"""

from __future__ import annotations

import dataclasses
import json
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from anyskill_cli.config import field


@dataclass
class PlayLLCConfig:
    run: str = field("", "train-llc run directory or checkpoint .pt")
    motions: str = field("", "motion library directory (default: the one the run was trained on)")
    out: str = field("", "output directory (default RUN_DIR/play)")
    steps: int = field(300, "control steps per rollout (10 s at 30 Hz)")
    envs_per_clip: int = field(4, "rollouts per clip for the retrieval evaluation")
    stride: int = field(10, "encode the rollout's 60-frame window every this many steps")
    video: bool = field(True, "write one mp4 per clip")
    max_videos: int = field(16, "at most this many videos")
    width: int = field(480, "video width (even)")
    height: int = field(360, "video height (even)")
    seed: int = field(0, "env seed")
    snapshots: bool = field(False, "instead: judge every policy snapshot of the run with one discriminator, the "
                                   "given checkpoint's (a run directory: its last) (OUT/judge.jsonl, OUT/judge.png)")


@dataclass
class PlayLLCResult:
    out: Path
    info: dict[str, Any]
    videos: list[Path]
    sheet: Path | None = None

    def summary(self) -> str:
        r = self.info["retrieval"]
        lines = [f"play-llc: latent retrieval accuracy {r['accuracy']:.3f} (chance {r['chance']:.3f}) over "
                 f"{r['windows']} rollout windows, {self.info['clips']} clips"]
        for name, c in self.info["per_clip"].items():
            lines.append(f"  {name[:40]:40s} acc {c['accuracy']:.2f}  cos own {c['cos_own']:.2f} / other {c['cos_other']:.2f}"
                         f"  fell {c['falls']}/{self.info['envs_per_clip']}"
                         f"  hand speed {c['hand_speed']:.2f} m/s (clip {c['hand_speed_clip']:.2f})")
        lines.append(f"  videos: {len(self.videos)} in {self.out}" if self.videos else "  videos: none")
        if self.sheet:
            lines.append(f"  sheet:  {self.sheet} (reference and policy frames per clip)")
        lines.append(f"  report: {self.out / 'eval_info.json'}")
        return "\n".join(lines)


FALL_HEIGHT = 0.5  # pelvis below this (m): the rollout counts as fallen (once per env)


HAND_SPEED_LAG = 5  # frames (1/6 s at 30 Hz): a frame-to-frame tremor counts once per 1/6 s, a wave in full


def hand_speed(hands: Any, dt: float, lag: int = HAND_SPEED_LAG) -> float:
    """Mean speed (m/s) of the hands relative to the root, from displacements over `lag` frames:
    `hands` (T, ..., 6) are the `observations.AMP_HANDS` dims of consecutive motion frames. A rollout that falls
    scores high too: read it for rollouts that stay up."""
    import numpy as np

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


def _safe(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9._-]+", "_", name)[:80]


def clip_encodings(policy: Any, table: Any, stride: int) -> list[Any]:
    """Encodings (M_k, Z) of every clip's 60-frame windows, ends `stride` frames apart."""
    import torch

    from anyskill_cli.envs.interface import ENC_FRAMES

    out = []
    for k in range(table.num_clips):
        n = int(table.lengths[k])
        ends = torch.arange(min(ENC_FRAMES - 1, n - 1), n, max(1, stride // 2))
        w = table.windows(torch.full_like(ends, k), ends, ENC_FRAMES)
        out.append(policy.encoder(policy.amp_norm(w)).detach())
    return out


def clip_latents(encodings: list[Any]) -> Any:
    """(K, Z) per-clip latents: z_k = normalise(mean of clip k's window encodings (M_k, Z))."""
    import torch

    return torch.nn.functional.normalize(torch.stack([e.mean(0) for e in encodings]), dim=-1)


class Retrieval:
    """Latent retrieval: is a rollout window's encoding nearest (cosine) to a window of its own clip?

    `encodings` are the clips' demo window encodings (`clip_encodings`); `add` takes rollout
    encodings (B, Z) and the clip (B,) whose latent each rollout acted under.
    """

    def __init__(self, encodings: list[Any]):
        import torch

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


def rollout(policy: Any, env: Any, z: Any, steps: int):
    """Yield (t, observation dict) after each of `steps` deterministic steps from a fresh reset,
    acting with latents z (N, Z) held (an env from `make_play_env` never resets inside)."""
    obs = env.reset()
    for t in range(steps):
        obs, _, _, _ = env.step(policy.act(obs["obs"], z))
        yield t, obs


def _write_sheet(lib: Any, rollouts: Any, dt: float, path: Path, clips: int) -> Path:
    """Contact sheet: per clip, a row of the reference motion and a row of the policy under its latent."""
    import numpy as np

    from anyskill_cli.envs.observations import qpos_qvel_from_state
    from anyskill_cli.render.playback import render_sheet

    rows, labels = [], []
    for k in range(clips):
        times = np.arange(0.0, float(lib.durations[k]) + 1e-9, dt)
        rows.append(qpos_qvel_from_state(lib.state(np.full(len(times), k), times))[0])
        rows.append(rollouts[:, k])
        labels += [f"reference {lib.names[k]}", f"policy z({lib.names[k]})"]
    return render_sheet(rows, 1.0 / dt, path, frames=8, size=200, labels=labels)


def make_play_env(saved: dict[str, Any], lib: Any, num_envs: int, steps: int, seed: int) -> Any:
    """The run's env for evaluation rollouts: standing starts, no fall states, and no resets inside
    a rollout (a fallen character keeps moving and keeps being encoded; callers count falls from
    the pelvis height, `FALL_HEIGHT`)."""
    from anyskill_cli.llc.config import TrainLLCConfig
    from anyskill_cli.stages.train_llc import make_llc_env

    tcfg = TrainLLCConfig.from_saved(saved)
    extra = dict(tcfg.env_extra, termination_height=-1.0, head_termination_height=-1.0)
    tcfg = dataclasses.replace(tcfg, seed=seed, env_init_ref_prob=0.0, env_init_fall_prob=0.0,
                               env_episode_length=steps + 1, env_recovery_episode_prob=0.0, env_extra=extra)
    return make_llc_env(tcfg, lib, num_envs=num_envs)


def library_and_out(cfg: PlayLLCConfig, saved: dict[str, Any], ckpt: Path) -> tuple[str, Any, Path]:
    """The motion library (--motions, else the run's own) and the output folder (made; default RUN/play)."""
    from anyskill_cli.errors import AnyskillError
    from anyskill_cli.motion.library import MotionLibrary

    motions = cfg.motions or saved.get("motions", "")
    if not motions:
        raise AnyskillError("--motions DIR is required (the run does not name its motion library)")
    out = Path(cfg.out) if cfg.out else ckpt.parent.parent / "play"
    lib = MotionLibrary.load(motions)
    out.mkdir(parents=True, exist_ok=True)
    return motions, lib, out


def run(cfg: PlayLLCConfig) -> PlayLLCResult:
    import numpy as np
    import torch

    from anyskill_cli.envs.interface import ENC_FRAMES
    from anyskill_cli.envs.observations import AMP_HANDS
    from anyskill_cli.llc.checkpoint import load_policy, resolve
    from anyskill_cli.stages.train_llc import build_demo_table
    from anyskill_cli.progress import Progress

    if cfg.video:  # the GL backend must be chosen before MuJoCo is first imported
        from anyskill_cli.render.gl import ensure_backend

        ensure_backend()
    ckpt = resolve(cfg.run)
    policy = load_policy(ckpt)
    saved = policy.meta["config"]
    motions, lib, out = library_and_out(cfg, saved, ckpt)
    k_clips, per = lib.num_clips, max(1, cfg.envs_per_clip)
    env = make_play_env(saved, lib, k_clips * per, cfg.steps, cfg.seed)
    table = build_demo_table(lib, float(env.control_dt))
    retrieval = Retrieval(clip_encodings(policy, table, cfg.stride))
    env_clip = torch.arange(k_clips).repeat_interleave(per)
    z = clip_latents(retrieval.encodings)[env_clip]

    want_video = cfg.video and hasattr(getattr(env, "backend", None), "qpos_qvel")
    qpos_log: list[np.ndarray] = []
    amp_log: list[np.ndarray] = []
    falls = np.zeros(k_clips, dtype=int)
    fallen = np.zeros(k_clips * per, dtype=bool)
    try:
        with Progress(cfg.steps, "play-llc", "steps") as bar:
            for t, obs in rollout(policy, env, z, cfg.steps):
                if want_video:
                    qpos_log.append(env.backend.qpos_qvel()[0][::per].copy())
                amp_log.append(np.asarray(obs["amp"])[:, AMP_HANDS].copy())
                down = (np.asarray(obs["obs"])[:, 0] < FALL_HEIGHT) & ~fallen
                fallen |= down
                np.add.at(falls, env_clip.numpy()[down], 1)
                if (t + 1) % cfg.stride == 0 and t + 1 >= ENC_FRAMES:
                    retrieval.add(policy.encode(obs["amp_hist60"]), env_clip)
                bar.update(1)
    finally:
        env.close()

    videos: list[Path] = []
    sheet: Path | None = None
    if want_video and qpos_log:
        from anyskill_cli.render.playback import HumanoidRenderer
        from anyskill_cli.render.video import VideoWriter

        frames = np.stack(qpos_log)  # (T, K, 35)
        renderer = HumanoidRenderer(cfg.width, cfg.height)
        try:
            for k in range(min(k_clips, cfg.max_videos)):
                path = out / f"{k:02d}_{_safe(lib.names[k])}.mp4"
                renderer._look = None
                with VideoWriter(path, fps=1.0 / float(env.control_dt)) as video:
                    for q in frames[:, k]:
                        video.write(renderer.render_qpos(q))
                videos.append(path)
        finally:
            renderer.close()
        sheet = _write_sheet(lib, frames, float(env.control_dt), out / "sheet.png", min(k_clips, cfg.max_videos))

    per_clip = retrieval.per_clip(lib.names)
    dt = float(env.control_dt)
    hands = np.stack(amp_log)  # (T, N, 6)
    clip_speed = clip_hand_speeds(table, dt)
    for k, name in enumerate(lib.names):
        per_clip[name]["falls"] = int(falls[k])
        per_clip[name]["hand_speed"] = hand_speed(hands[:, env_clip.numpy() == k], dt)
        per_clip[name]["hand_speed_clip"] = clip_speed[k]
    info = {
        "checkpoint": str(ckpt), "motions": str(motions), "clips": k_clips, "steps": cfg.steps,
        "envs_per_clip": per, "counters": policy.meta.get("counters", {}),
        "retrieval": retrieval.overall(),
        "per_clip": per_clip, "videos": [str(v) for v in videos],
        "sheet": str(sheet) if sheet else None, "config": dataclasses.asdict(cfg),
    }
    (out / "eval_info.json").write_text(json.dumps(info, indent=2))
    return PlayLLCResult(out, info, videos, sheet)
