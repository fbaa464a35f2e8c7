"""The play-llc stage: roll a trained low-level controller out under each clip's latent.

For clip k: z_k = normalise(mean of E(every 2-s window of clip k)) (or, with `latent = "middle"`,
E(its middle window)); `envs_per_clip` envs start from the standing pose and act
deterministically with z_k held (`eval.rollout`). With `latent = "spread"` each of those envs holds
the encoding of a different window, evenly spread over the clip. With `latent = "track"` the latent
follows the clip instead, as a high-level policy would drive it: every `track_every` steps (5: the
high-level policy's cadence) it is set to the encoding of the window that starts at the clip's
current frame (the clip looped from its first frame at step 0; a clip's envs switch at staggered
steps), which is what a latent stands for in the teacher fit (the window's motion from its first
frame). Every `stride`
steps, once an env has 60 frames of its own motion, its window is encoded and matched to the
nearest demo window encoding (`llc.evaluation.Retrieval`). Tracked, the clips' own frames looped
the same way are retrieved too (`llc.evaluation.looped_windows`): the windows across the loop's
seam are in no clip, so even an exact performance scores below 1 (the eleven standing clips: 0.836).
Falls are the env's own rule, hand
speed compares the rollouts' motion with the clip's, and `eval.fidelity` measures how closely they
perform it: DTW-aligned body-position error, and joint-speed, root-speed and pelvis-range ratios
for the clips that move, travel or go down. One video per clip shows the first of its envs.
"""

from __future__ import annotations

import dataclasses
import json
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from anyskill_cli.config import field
from anyskill_cli.errors import AnyskillError
from anyskill_cli.stages.judge_llc import none_dash


@dataclass
class PlayLLCConfig:
    run: str = field("", "train-llc run directory or checkpoint .pt ('default': the shipped controller)")
    motions: str = field("", "motion library directory (default: the one the run was trained on)")
    out: str = field("", "output directory (default RUN_DIR/play)")
    steps: int = field(300, "control steps per rollout (10 s at 30 Hz)")
    envs_per_clip: int = field(4, "rollouts per clip for the retrieval evaluation")
    stride: int = field(10, "encode the rollout's 60-frame window every this many steps")
    video: bool = field(True, "write one mp4 per clip")
    sheet: bool = field(True, "write sheet.png (per clip, 8 frames of the reference and of its first rollout), "
                              "with or without the videos")
    max_videos: int = field(16, "at most this many videos (and clips on the sheet)")
    width: int = field(480, "video width (even)")
    height: int = field(360, "video height (even)")
    seed: int = field(0, "env seed")
    latent: str = field("mean", "each clip's latent: 'mean' (the normalised mean of its 2-s windows' encodings), "
                                "'middle' (the encoding of its middle window: a clip that starts and ends at rest, "
                                "as a raise of the arms, has a mean latent close to rest) or 'spread' (each of a "
                                "clip's envs a different window, evenly spread over the clip, the middle one first: "
                                "deterministic rollouts under one latent are nearly one rollout) or 'track' (the "
                                "latent follows the clip: every --track-every steps the encoding of the window that "
                                "starts at the clip's current frame, the clip looped: how a high-level policy drives it)")
    track_every: int = field(5, "with --latent track: steps between latent switches (5: the high-level policy's 6 Hz)")
    export: str = field("", "also write the controller as a package to this folder: actor, encoder and normalisers "
                            "(policy.pt/json), its motion library (motions/) and a model card (README.md) with this "
                            "play's metrics (the shipped controller that `--llc default` loads is one, in anyskill_cli/data/)")
    snapshots: bool = field(False, "instead: judge every policy snapshot of the run with one discriminator, the "
                                   "given checkpoint's (a run directory: its last) (OUT/judge.jsonl, OUT/judge.png)")


@dataclass
class PlayLLCResult:
    out: Path
    info: dict[str, Any]
    videos: list[Path]
    sheet: Path | None = None

    def summary(self, outputs: bool = True) -> str:
        """The measurements, then (with `outputs`) where the videos, sheet and report were written."""
        from anyskill_cli.envs.interface import ENC_FRAMES

        r = self.info["retrieval"]
        lines = [f"play-llc: latent retrieval accuracy {r['accuracy']:.3f} (chance {r['chance']:.3f}) over "
                 f"{r['windows']} rollout windows, {self.info['clips']} clips" if r["windows"] else
                 f"play-llc: no latent retrieval (rollouts of {self.info['steps']} steps are shorter than one "
                 f"{ENC_FRAMES}-frame window; use --steps {ENC_FRAMES} or more), {self.info['clips']} clips"]
        ref = self.info.get("reference_retrieval")
        if ref:
            lines.append(f"  the clips' own frames, looped the same way, retrieve at {ref['accuracy']:.3f}: the most an exact "
                         f"performance gets (windows across the loop's seam are in no clip)")
        falls = sum(c["falls"] for c in self.info["per_clip"].values())
        n = self.info["clips"] * self.info["envs_per_clip"]
        lines.append(f"  fell {falls}/{n} in {self.info['steps'] * self.info['control_dt']:.0f} s; motion while standing "
                     f"{none_dash(self.info['standing_motion'])} (the moving clips' joint-speed ratio capped at 1, 0 "
                     f"where a rollout fell; 1: every rollout stays up and moves as its clip)")
        for name, c in self.info["per_clip"].items():
            lines.append(f"  {name[:40]:40s} acc {c['accuracy']:.2f}  cos own {c['cos_own']:.2f} / other {c['cos_other']:.2f}"
                         f"  fell {c['falls']}/{self.info['envs_per_clip']}"
                         f"  hand speed {c['hand_speed']:.2f} m/s (clip {c['hand_speed_clip']:.2f})"
                         + (f"  (own frames looped: acc {c['reference_accuracy']:.2f})" if "reference_accuracy" in c else ""))
            lines.append(f"  {'':40s} pose error {c['pose_error']:.3f} m (DTW)  joint speed {ratio(c['joint_speed_ratio'])}"
                         f" (clip {c['joint_speed_clip']:.2f} rad/s)"
                         f"  root speed {ratio(c['root_speed_ratio'])} (clip {c['root_speed_clip']:.2f} m/s)"
                         f"  pelvis range {ratio(c['pelvis_range_ratio'])} (clip {c['pelvis_range_clip']:.2f} m)")
        lines.append("  (x: the rollouts' as a multiple of the clip's; '-': the clip does not move, travel or go down)")
        if not outputs:
            return "\n".join(lines)
        lines.append(f"  videos: {len(self.videos)} in {self.out}" if self.videos else "  videos: none")
        if self.sheet:
            lines.append(f"  sheet:  {self.sheet} (reference and policy frames per clip)")
        lines.append(f"  report: {self.out / 'eval_info.json'}")
        return "\n".join(lines)


def ratio(x: float | None) -> str:
    """A fidelity ratio for the table: x1.00, or '-' where it is not defined."""
    return "-" if x is None else f"x{x:.2f}"


def safe_name(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9._-]+", "_", name)[:80]


def library_and_out(cfg: PlayLLCConfig, saved: dict[str, Any], ckpt: Path) -> tuple[str, Any, Path]:
    """The motion library (--motions, else the run's own) and the output folder (made; default RUN/play)."""
    from anyskill_cli.motion.library import MotionLibrary

    motions = cfg.motions or saved.get("motions", "")
    if not motions:
        raise AnyskillError("--motions DIR is required (the run does not name its motion library)")
    from anyskill_cli.llc.policy import DEFAULT_DIR

    shipped = ckpt.resolve().parent == DEFAULT_DIR.resolve()
    out = Path(cfg.out) if cfg.out else Path("runs/play_llc_default") if shipped else ckpt.parent.parent / "play"
    lib = MotionLibrary.load(motions)
    out.mkdir(parents=True, exist_ok=True)
    return motions, lib, out


def write_sheet(lib: Any, references: list[Any], rollouts: Any, dt: float, path: Path, clips: int) -> Path:
    """Contact sheet: per clip, a row of the reference motion (qpos) and a row of the policy under its latent."""
    from anyskill_cli.render.playback import render_sheet

    rows, labels = [], []
    for k in range(clips):
        rows.append(references[k])
        rows.append(rollouts[:, k])
        labels += [f"reference {lib.names[k]}", f"policy z({lib.names[k]})"]
    return render_sheet(rows, 1.0 / dt, path, frames=8, size=200, labels=labels)


LATENTS = ("mean", "middle", "spread", "track")
LATENT_WORDS = {"mean": "each clip's mean latent held", "middle": "each clip's middle-window latent held",
                "spread": "the latents of windows spread over each clip, one per rollout, held",
                "track": "latents that follow each clip, switched every {every} steps to the window starting at its current frame"}


def spread_positions(per: int) -> list[float]:
    """Where in a clip (0: its first window, 1: its last) each of its `per` envs' windows is: evenly
    spread, the one nearest the middle first (the videos and the sheet show a clip's first env)."""
    return sorted(((j + 0.5) / per for j in range(per)), key=lambda f: (abs(f - 0.5), f))


def env_latents(encodings: list[Any], latent: str, per: int) -> Any:
    """(K * per, Z): the latent of each env, clip by clip (`PlayLLCConfig.latent`)."""
    import torch

    from anyskill_cli.llc.evaluation import clip_latents

    if latent == "mean":
        return clip_latents(encodings).repeat_interleave(per, dim=0)
    if latent == "middle":
        return torch.stack([e[len(e) // 2] for e in encodings]).repeat_interleave(per, dim=0)
    return torch.cat([e[[round(f * (len(e) - 1)) for f in spread_positions(per)]] for e in encodings])


def track_ends(lengths: list[int], per: int, every: int, steps: int, frames: int) -> Any:
    """(steps, K * per) window ends for `latent = "track"`, clip by clip: env j of clip k (n frames)
    last switched at step t0 = t - (t + j * every // per) % every (0 before its first switch), to the
    `frames`-frame window that starts at clip frame t0 mod n (near the clip's end it runs past it:
    `DemoTable.windows` holds the last frame, as the teacher fit does)."""
    import numpy as np

    t = np.arange(steps)[:, None]
    out = []
    for n in lengths:
        offset = (np.arange(per) * every) // per
        t0 = np.maximum(t - (t + offset[None, :]) % every, 0)
        out.append(t0 % n + frames - 1)
    return np.concatenate(out, axis=1)


def tracking_policy(policy: Any, table: Any, per: int, every: int, steps: int) -> Any:
    """Act(t, obs) for `latent = "track"`: each env's latent at step t from `track_ends`."""
    import torch

    from anyskill_cli.envs.interface import ENC_FRAMES

    lengths = [int(n) for n in table.lengths]
    ends = torch.from_numpy(track_ends(lengths, per, every, steps, ENC_FRAMES))
    clips = torch.arange(len(lengths)).repeat_interleave(per)
    with torch.no_grad():  # every window a clip can give (ends 0 .. n + frames - 2), once
        bank = torch.cat([policy.encode(table.windows(torch.full((n + ENC_FRAMES - 1,), k), torch.arange(n + ENC_FRAMES - 1),
                                                      ENC_FRAMES)) for k, n in enumerate(lengths)])
    first = torch.tensor([0, *[n + ENC_FRAMES - 1 for n in lengths[:-1]]]).cumsum(0)
    rows = first[clips][None, :] + ends  # (steps, N) rows of the bank
    return lambda t, obs: policy.act(obs["obs"], bank[rows[min(t, steps - 1)]])


def run(cfg: PlayLLCConfig) -> PlayLLCResult:
    if cfg.latent not in LATENTS:
        raise AnyskillError(f"--latent {cfg.latent!r}: use {', '.join(LATENTS)}")
    if cfg.track_every < 1:
        raise AnyskillError(f"--track-every {cfg.track_every}: use a whole number of steps >= 1")
    import torch

    from anyskill_cli.envs.interface import ENC_FRAMES
    from anyskill_cli.envs.observations import AMP_HANDS
    from anyskill_cli.eval.fidelity import clip_fidelity, clip_qpos, standing_motion
    from anyskill_cli.eval.rollout import latent_policy, rollout
    from anyskill_cli.llc.evaluation import Retrieval, clip_encodings, clip_hand_speeds, hand_speed, looped_windows
    from anyskill_cli.llc.policy import FrozenLLC
    from anyskill_cli.llc.setup import build_demo_table, make_play_env
    from anyskill_cli.progress import Progress

    if cfg.video or cfg.sheet:  # the GL backend must be chosen before MuJoCo is first imported
        from anyskill_cli.render.gl import ensure_backend

        ensure_backend()
    policy = FrozenLLC.load(cfg.run)
    ckpt = policy.path
    saved = policy.config
    motions, lib, out = library_and_out(cfg, dict(saved, motions=policy.motions), ckpt)
    k_clips, per = lib.num_clips, max(1, cfg.envs_per_clip)
    env = make_play_env(saved, lib, k_clips * per, cfg.steps, cfg.seed)
    table = build_demo_table(lib, float(env.control_dt))
    retrieval = Retrieval(clip_encodings(policy, table, cfg.stride))
    env_clip = torch.arange(k_clips).repeat_interleave(per)
    act = (tracking_policy(policy, table, per, cfg.track_every, cfg.steps) if cfg.latent == "track"
           else latent_policy(policy, env_latents(retrieval.encodings, cfg.latent, per)))

    def encode(t: int, obs: dict, info: dict) -> None:
        if (t + 1) % cfg.stride == 0 and t + 1 >= ENC_FRAMES:
            retrieval.add(policy.encode(obs["amp_hist60"]).cpu(), env_clip)

    try:
        with Progress(cfg.steps, "play-llc", "steps") as bar:
            traj = rollout(env, act, cfg.steps, on_step=encode, progress=bar)
    finally:
        env.close()

    videos: list[Path] = []
    sheet: Path | None = None
    dt = float(env.control_dt)
    references = clip_qpos(lib, dt)  # (T_k, 35) per clip at the control rate
    firsts = traj.qpos[:, ::per]  # (T, K, 35): the first env of each clip
    n_videos = min(k_clips, cfg.max_videos)
    if cfg.video:
        from anyskill_cli.render.playback import HumanoidRenderer
        from anyskill_cli.render.video import VideoWriter

        renderer = HumanoidRenderer(cfg.width, cfg.height)
        try:
            # On a CPU the videos, not the rollout, take most of play-llc's time (software OpenGL:
            # measured 465 of 497 s for 6 clips at 480x360 on a loaded 2-core machine, the rollout 6 s).
            with Progress(n_videos * len(firsts), "videos", "frames") as bar:
                for k in range(n_videos):
                    path = out / f"{k:02d}_{safe_name(lib.names[k])}.mp4"
                    renderer.reset_camera()
                    with VideoWriter(path, fps=1.0 / dt) as video:
                        for q in firsts[:, k]:
                            video.write(renderer.render_qpos(q))
                            bar.update(1, note=path.name)
                    videos.append(path)
        finally:
            renderer.close()
    if cfg.sheet:
        sheet = write_sheet(lib, references, firsts, dt, out / "sheet.png", n_videos)

    per_clip = retrieval.per_clip(lib.names)
    reference = None
    if cfg.latent == "track" and cfg.steps >= ENC_FRAMES:  # the same retrieval of the clips' own frames, looped as the rollouts were driven
        reference = Retrieval(retrieval.encodings)
        with torch.no_grad():
            for k in range(k_clips):
                w = looped_windows(table, k, cfg.steps, cfg.stride, ENC_FRAMES)
                reference.add(policy.encode(w).cpu(), torch.full((len(w),), k))
        for name, c in reference.per_clip(lib.names).items():
            per_clip[name]["reference_accuracy"] = c["accuracy"]
    hands = traj.amp[..., AMP_HANDS]  # (T, N, 6)
    clip_speed = clip_hand_speeds(table, dt)
    fell = traj.fell
    for k, name in enumerate(lib.names):
        mine = env_clip.numpy() == k
        per_clip[name]["falls"] = int(fell[mine].sum())
        per_clip[name]["hand_speed"] = hand_speed(hands[:, mine], dt)
        per_clip[name]["hand_speed_clip"] = clip_speed[k]
        per_clip[name].update(clip_fidelity(traj.qpos[:, mine], references[k], dt))
    info = {
        "checkpoint": str(ckpt), "motions": str(motions), "clips": k_clips, "steps": cfg.steps,
        "envs_per_clip": per, "control_dt": dt, "counters": policy.meta.get("counters", {}),
        "retrieval": retrieval.overall(),
        "reference_retrieval": reference.overall() if reference else None,
        "standing_motion": standing_motion(traj.qpos, traj.fallen, env_clip.numpy(), references, dt),
        "per_clip": per_clip, "videos": [str(v) for v in videos],
        "sheet": str(sheet) if sheet else None, "config": dataclasses.asdict(cfg),
    }
    (out / "eval_info.json").write_text(json.dumps(info, indent=2))
    result = PlayLLCResult(out, info, videos, sheet)
    if cfg.export:
        from anyskill_cli.llc.policy import export

        info["export"] = str(export(ckpt, cfg.export, motions, model_card(policy, lib, result, cfg.latent)))
    return result


def model_card(policy: Any, lib: Any, result: PlayLLCResult, latent: str = "mean") -> str:
    """The README of an exported controller: what it was trained on and how, and what play-llc measured."""
    meta, cfg = policy.meta, policy.config
    c = meta.get("counters", {})
    run_dir = policy.path.parent.parent if policy.path is not None else None
    command = (run_dir / "command.txt").read_text().strip() if run_dir and (run_dir / "command.txt").is_file() else "(not recorded)"
    clips = "\n".join(f"| {n} | {lib.entries[k].get('primary', '')} | {float(lib.durations[k]):.1f} s "
                       f"| {float(lib.weights[k]):.3f} |" for k, n in enumerate(lib.names))
    fit_only = c.get("update", 1) == 0
    keys = (("num_envs", "log_std", "enc_frame_stride", "actor_init", "teacher_rounds", "teacher_steps",
             "teacher_fit_steps", "teacher_hold_steps", "teacher_continue_prob", "teacher_pingpong_prob",
             "teacher_pingpong_steps", "teacher_kh", "teacher_align_coef",
             "teacher_keep_best", "teacher_keep_retrieval", "teacher_keep_motion", "teacher_sampling", "teacher_horizon",
             "imitate_lr") if fit_only else
            ("num_envs", "horizon", "lr", "actor_lr_bounds", "track_reward_weight", "ref_start_latent", "disc_loss",
             "log_std", "enc_frame_stride", "disc_frame_stride", "actor_init", "update_normalizers",
             "actor_warmup_updates"))
    settings = ", ".join(f"{k} = {cfg[k]}" for k in keys if k in cfg)
    fit = ""
    if cfg.get("actor_init") == "teacher":
        took = (f"{c['fit_steps']:,} control steps and {float(c['fit_seconds']) / 3600:.2f} h" if "fit_seconds" in c
                else "its time was not recorded (runs before that counter)")
        fit = (f"\n- Before the first update, fitted by DAgger to the balance teacher (the clips' PD targets plus "
               f"ankle feedback; `anyskill_cli/llc/balance.py`): {cfg.get('teacher_rounds')} rounds of "
               f"{cfg.get('teacher_steps')} steps in every env, {took}.")
        if "fit_kept_round" in c:
            share, known = float(cfg.get("teacher_keep_motion", 0.0)), float(cfg.get("teacher_keep_retrieval", 0.0))
            among = " and ".join(
                ([f"whose latent retrieval was at least {known:.0%} of the best round's (`teacher_keep_retrieval`)"]
                 if known > 0 else [])
                + ([f"that moved at least {share:.0%} as much as the most-moving one (`teacher_keep_motion`)"]
                   if share > 0 else []))
            among = f" among the rounds {among}" if among else ""
            fit += (f" The actor and encoder are those of round {int(c['fit_kept_round']) + 1}, whose actor fell least in "
                    f"the validation after each round (`teacher_keep_best`){among}.")
    if fit_only:
        updates = "- No PPO update: the controller is the fit below, as it came out of it."
    else:
        updates = (f"- Updates {c.get('update', '?')}, control steps {c.get('steps', '?'):,}, "
                   f"{float(c.get('seconds', 0)) / 3600:.2f} h of training\n  on a 2-core CPU (the time of the "
                   "updates; resumed across sessions).")
    return f"""# Low-level controller `default`: model card

The controller `--llc default` loads (train-hlc, play-llc, eval, crosscheck). Files: `policy.pt`
(actor, encoder and normalisers as tensors; `torch.load(weights_only=True)`), `policy.json`
(architecture and the training config), `motions/` (the motion library it was trained on, which
train-hlc's latent bank reads), this card. It is not resumable (no critic, discriminator or optimiser).

## Training

- Clips: the toolkit's own procedural clips (`motions/default`, made by `motions/generate_default.py`;
  no third-party motion data), retargeted with `anyskill retarget`:

| clip | category | duration | weight |
|---|---|---|---|
{clips}

{updates}{fit}
- Settings: {settings}.
- Command (the last session's; see the run's config.json for every setting):
  `{command.splitlines()[-1] if command else ''}`

## Measured by play-llc (deterministic actions, standing starts, {LATENT_WORDS[latent].format(every=result.info["config"]["track_every"])})

```
{result.summary(outputs=False)}
```

Licence: the clips and this model are the project's own, under the project's licence.
"""
