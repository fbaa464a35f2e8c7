"""The play-hlc stage: roll out a trained high-level policy and show what it does.

For the final and the best policy of a train-hlc run: `episodes` envs from the standing start act
deterministically (the policy's mean latent, held for `llc_steps` control steps by the frozen
controller) for `steps` high-level steps. Written to OUT/<which>/: each episode as a motion file
(`anyskill.motion/1`, readable by `motions render` and eval), one H.264 video per episode with the
instruction as a caption, a contact sheet, and play_info.json with
- state checks measured from the simulator (not from any reward model): the share of frames after
  the first second with both hands above the head, the arms out to the sides or forward, bowed, the
  pelvis height, and falls (`eval.pose_checks`);
- the scorer's mean similarity of the rendered frames to the run's text and to contrasting texts,
  and whether the run's own text scores highest.
"""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from anyskill_cli.config import field

CONTRASTS = ["raise both arms above the head", "squat down low", "walk forward", "lie down on the ground"]


@dataclass
class PlayHLCConfig:
    run: str = field("", "train-hlc run directory")
    out: str = field("", "output directory (default RUN_DIR/play)")
    which: list[str] = field(["latest", "best"], "checkpoints to roll out: latest (final) and/or best")
    episodes: int = field(4, "rollouts per checkpoint")
    steps: int = field(0, "high-level steps per rollout (0: the run's episode length)")
    text: int = field(0, "index of the run's text to follow (multi-text runs)")
    contrast_texts: list[str] = field(CONTRASTS, "other instructions the rollouts are scored against")
    score: bool = field(True, "score the rendered frames with the run's reward model")
    video: bool = field(True, "write one captioned mp4 per episode (at most max_videos) and a contact sheet")
    max_videos: int = field(4, "at most this many videos per checkpoint")
    width: int = field(480, "video width (even)")
    height: int = field(360, "video height (even)")
    seed: int = field(1, "env seed (different from training's)")


@dataclass
class PlayHLCResult:
    out: Path
    info: dict[str, Any]

    def summary(self) -> str:
        from anyskill_cli.eval.pose_checks import describe

        lines = [f"play-hlc: {self.info['text']!r}"]
        for which, r in self.info["policies"].items():
            c = r["checks"]
            line = f"  {which:6s} {describe(c)}"
            if r.get("scores"):
                s = r["scores"]
                line += f"; similarity own {s['own']:.3f} vs others max {s['others_max']:.3f}"
            lines.append(line)
        lines.append(f"  output: {self.out} (motion files, videos, sheet.png, play_info.json)")
        return "\n".join(lines)


def rollout_hlc(hlc: Any, llc: Any, env: Any, steps: int, llc_steps: int, text_id: int) -> Any:
    """Deterministic rollout of a high-level policy: its latent is recomputed every `llc_steps`."""
    import torch

    from anyskill_cli.eval.rollout import rollout

    held: dict[str, Any] = {}
    tid = torch.full((env.num_envs,), text_id, dtype=torch.long)

    def act(t: int, obs: dict) -> Any:
        if t % llc_steps == 0:
            held["z"] = hlc.latents(obs["obs"], tid)
        return llc.act(obs["obs"], held["z"])

    return rollout(env, act, steps * llc_steps)


def captioned_video(qpos: Any, text: str, path: Path, fps: float, width: int, height: int) -> Path:
    import cv2

    from anyskill_cli.render.playback import HumanoidRenderer
    from anyskill_cli.render.video import VideoWriter

    r = HumanoidRenderer(width, height)
    try:
        with VideoWriter(path, fps=fps) as video:
            for q in qpos:
                img = r.render_qpos(q).copy()
                cv2.rectangle(img, (0, 0), (width, 26), (255, 255, 255), -1)
                cv2.putText(img, text[:70], (8, 18), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (20, 20, 20), 1, cv2.LINE_AA)
                video.write(img)
    finally:
        r.close()
    return path


def score_frames(scorer: Any, qpos: Any, texts: list[str], every: int = 5) -> Any:
    """Mean similarity of frames (every `every`-th of (T, N, 35)) rendered with the training camera to each text."""
    import numpy as np

    from anyskill_cli.render.batch import BatchRenderer
    from anyskill_cli.render.camera import Camera

    q = qpos[every - 1::every].reshape(-1, 35)
    with BatchRenderer(scorer.image_size, scorer.image_size) as r:
        feats = scorer.encode_images(r.render(q, Camera.hlc()))
    sims = (feats @ scorer.encode_texts(texts).T).numpy()  # (F, T)
    return np.asarray(sims.mean(0))


def run(cfg: PlayHLCConfig, scorer: Any = None, llc: Any = None) -> PlayHLCResult:
    from anyskill_cli.render.gl import ensure_backend

    ensure_backend()  # before anything imports MuJoCo
    import numpy as np

    from anyskill_cli.errors import AnyskillError
    from anyskill_cli.eval.pose_checks import pose_checks, trajectory_to_clips
    from anyskill_cli.hlc.config import TrainHLCConfig
    from anyskill_cli.hlc.policy import FrozenHLC
    from anyskill_cli.llc.policy import FrozenLLC
    from anyskill_cli.motion.clipfile import save_clip
    from anyskill_cli.stages.play_llc import safe_name
    from anyskill_cli.stages.train_hlc import make_hlc_env

    run_dir = Path(cfg.run)
    out = Path(cfg.out) if cfg.out else run_dir / "play"
    first = FrozenHLC.load(run_dir, "latest")
    tcfg = TrainHLCConfig.from_saved(first.meta["config"])
    if not 0 <= cfg.text < len(first.texts):
        raise AnyskillError(f"--text {cfg.text}: the run has {len(first.texts)} texts (0..{len(first.texts) - 1})")
    text = first.texts[cfg.text]
    if llc is None:
        llc = FrozenLLC.load(first.meta["llc"]["path"])
    if scorer is None and cfg.score:
        from anyskill_cli.reward.base import load_scorer

        scorer = load_scorer(first.meta["reward_model"]["name"])
    steps = cfg.steps or tcfg.episode_steps
    info: dict[str, Any] = {"run": str(run_dir), "text": text, "steps": steps, "policies": {},
                            "reward_model": first.meta["reward_model"], "config": dataclasses.asdict(cfg)}
    for which in cfg.which:
        ckpt = run_dir / "checkpoints" / f"{which}.pt"
        if not ckpt.is_file():
            continue
        hlc = FrozenHLC.load(run_dir, which)
        env = make_hlc_env(llc, tcfg, num_envs=cfg.episodes, seed=cfg.seed)
        try:
            traj = rollout_hlc(hlc, llc, env, steps, tcfg.llc_steps, cfg.text)
        finally:
            env.close()
        folder = out / which
        folder.mkdir(parents=True, exist_ok=True)
        fps = 1.0 / traj.dt
        checks = pose_checks(traj.qpos, traj.fallen, traj.dt)
        files = []
        for i, clip in enumerate(trajectory_to_clips(traj.qpos, fps, {"source": f"play-hlc {which}", "text": text})):
            path = folder / f"episode_{i:02d}.npz"
            save_clip(clip, path)
            files.append(str(path))
        videos = []
        if cfg.video:
            from anyskill_cli.render.playback import render_sheet

            for i in range(min(cfg.episodes, cfg.max_videos)):
                videos.append(str(captioned_video(traj.qpos[:, i], text, folder / f"episode_{i:02d}_{safe_name(text)[:40]}.mp4",
                                                   fps, cfg.width, cfg.height)))
            render_sheet([traj.qpos[:, i] for i in range(min(cfg.episodes, 4))], fps, folder / "sheet.png",
                         frames=8, size=200, labels=[f"{which} ep{i}: {text}" for i in range(min(cfg.episodes, 4))])
        entry: dict[str, Any] = {"checkpoint": str(hlc.path), "update": hlc.meta["counters"].get("update"),
                                 "checks": checks, "motion_files": files, "videos": videos}
        if scorer is not None:
            others = [t for t in cfg.contrast_texts if t != text]
            sims = score_frames(scorer, traj.qpos, [text] + others)
            entry["scores"] = {"own": float(sims[0]), "others": dict(zip(others, map(float, sims[1:]))),
                               "others_max": float(np.max(sims[1:])) if len(others) else float("nan"),
                               "own_ranks_first": bool(len(others) == 0 or sims[0] > np.max(sims[1:])),
                               "scorer": scorer.name, "is_random": bool(scorer.is_random)}
        info["policies"][which] = entry
    if not info["policies"]:
        raise AnyskillError(f"{run_dir}: no checkpoints/{{{','.join(cfg.which)}}}.pt; pass a train-hlc run directory")
    out.mkdir(parents=True, exist_ok=True)
    (out / "play_info.json").write_text(json.dumps(info, indent=2))
    return PlayHLCResult(out, info)
