"""The train-llc stage: motion library -> environment -> `llc.trainer.Trainer` -> run directory.

`build_config` resolves the config as the CLI does (defaults < --config < --set; with --resume the
run's saved config < --set). `run(cfg)` plans the run directory (refusing to mix runs), builds the
env and learner, restores a resumed run bit for bit, and hands the learner to the shared
`runs.loop.train_loop` (metrics, curves, checkpoints, max_minutes, Ctrl-C).
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path
from typing import Any

import torch

from anyskill_cli.config import config_to_dict, refuse_shape_changes
from anyskill_cli.errors import AnyskillError
from anyskill_cli.llc.buffers import DemoTable
from anyskill_cli.llc.config import TrainLLCConfig
from anyskill_cli.llc.fit import imitate
from anyskill_cli.llc.trainer import Trainer, panels
from anyskill_cli.runs.checkpoint import FIT_STATE
from anyskill_cli.runs.loop import LoopSettings, TrainResult, train_loop

SUMMARY_KEYS = ("reward/disc", "episode/length", "episode/fall_rate", "disc/acc_demo", "disc/acc_agent", "time/steps_per_s")


# Settings that fix the shapes of what a checkpoint holds; `--resume` refuses a change to them.
FIXED_ON_RESUME = ("latent_dim", "enc_hidden", "enc_frame_stride", "disc_frame_stride", "style_hidden", "style_dim",
                   "actor_hidden", "critic_hidden", "disc_hidden", "num_envs", "demo_buffer_size", "replay_buffer_size")


def fit_in_progress(run: str | Path) -> bool:
    """A run directory stopped during the teacher fit: its config and fit state, no checkpoint yet."""
    p = Path(run)
    return (p / FIT_STATE).is_file() and (p / "config.json").is_file() and not (p / "checkpoints" / "latest.pt").is_file()


def build_config(config: str | None = None, overrides: dict[str, Any] | None = None,
                 resume: str = "") -> TrainLLCConfig:
    """The resolved config: defaults < `config` TOML < overrides, or with `resume` the run's saved
    config < overrides."""
    from anyskill_cli.config import load_config
    from anyskill_cli.runs.checkpoint import resolve

    overrides = dict(overrides or {})
    if resume:
        if fit_in_progress(resume):  # stopped during the teacher fit: the config it saved first
            record = {"config": json.loads((Path(resume) / "config.json").read_text())}
        else:
            meta = resolve(resume, "llc").with_suffix(".json")
            if not meta.is_file():
                raise AnyskillError(f"--resume {resume}: {meta} is missing; pass a train-llc run directory")
            record = json.loads(meta.read_text())
            if record.get("kind") != "resumable":
                raise AnyskillError(f"--resume {resume}: {meta.with_suffix('.pt').name} is a policy snapshot or an "
                                    "exported controller (no optimiser, buffers or critic); pass the run directory "
                                    "(its checkpoints/latest.pt) to continue training")
        if config:
            raise AnyskillError("--resume uses the run's saved config; change settings with --set instead of --config")
        saved = config_to_dict(TrainLLCConfig.from_saved(record["config"]))
        cfg = load_config(TrainLLCConfig, None, {**saved, **overrides, "resume": resume})
        refuse_shape_changes(cfg, saved, FIXED_ON_RESUME)
        return cfg
    if not overrides.get("motions"):
        raise AnyskillError("--motions DIR is required (a motion library made by `anyskill retarget CLIPS --out DIR`)")
    return load_config(TrainLLCConfig, config, overrides)


def save_checkpoint(trainer: Trainer, run_dir: Path, name: str = "latest", full: bool = True) -> Path:
    from anyskill_cli.runs import checkpoint
    from anyskill_cli.runs.rundir import code_version

    if full:
        tensors = trainer.state_dict()
    else:
        tensors = {"networks": {k: m.state_dict() for k, m in trainer.networks().items()},
                   "normalizers": {k: m.state_dict() for k, m in trainer.normalizers().items()}}
    meta = {"kind": "resumable" if full else "policy", "arch": trainer.arch(), "config": config_to_dict(trainer.cfg),
            "counters": dict(trainer.counters), "code_version": code_version(),
            "env": {"obs_dim": trainer.env.obs_dim, "amp_dim": trainer.env.amp_dim,
                    "num_actions": trainer.env.num_actions, "control_dt": trainer.dt},
            "clips": list(trainer.table.names)}
    return checkpoint.save(run_dir / "checkpoints" / name, tensors, meta, "llc")


VALIDATE_ENVS_PER_CLIP = 4  # teacher_keep_best: rollouts per clip and kind (play-llc's reports use 8)
VALIDATE_STEPS = 300  # 10 s


def _fit_validator(cfg: TrainLLCConfig, trainer: Trainer, lib: Any) -> Any:
    """teacher_keep_best: a function of the round that rolls the actor as fitted so far out from
    standing, every clip under held latents (windows spread over the clip) and under latents that
    track the clip (switched every `teacher_hold_steps[0]` steps, the fit's shortest hold: 5 in
    llc_cpu.toml, as a high-level policy drives it), and returns the falls of each kind, the mean
    seconds up before the first fall (`held_up_s`, `tracked_up_s`), how much the bodies move while
    staying up (`standing_motion`, the mean of both kinds) and the held rollouts' latent retrieval
    (`retrieval`: the share of their windows, encoded every 10 steps, nearest to a window of their
    own clip; NaN under 60 steps). Each call makes its own play env, so every round starts from the
    same states (a reused env's reset turns the bodies to new headings) and the fit's random draws
    are untouched."""
    import numpy as np
    import torch

    from anyskill_cli.envs.interface import ENC_FRAMES
    from anyskill_cli.eval.fidelity import clip_qpos, standing_motion
    from anyskill_cli.eval.rollout import latent_policy, rollout
    from anyskill_cli.llc.evaluation import Retrieval, clip_encodings
    from anyskill_cli.llc.policy import FrozenLLC
    from anyskill_cli.llc.setup import make_play_env
    from anyskill_cli.stages.play_llc import env_latents, tracking_policy

    per, saved = VALIDATE_ENVS_PER_CLIP, config_to_dict(cfg)
    policy = FrozenLLC(trainer.actor, trainer.encoder, trainer.obs_norm, trainer.amp_norm, {}, device=trainer.device)
    references, clips = clip_qpos(lib, trainer.dt), np.repeat(np.arange(lib.num_clips), per)
    env_clip = torch.from_numpy(clips)

    def validate(r: int) -> dict[str, float]:
        env = make_play_env(saved, lib, lib.num_clips * per, VALIDATE_STEPS, cfg.seed)
        retrieval = Retrieval(clip_encodings(policy, trainer.table, 10))

        def encode(t: int, obs: dict, info: dict) -> None:
            if (t + 1) % 10 == 0 and t + 1 >= ENC_FRAMES:
                retrieval.add(policy.encode(obs["amp_hist60"]).cpu(), env_clip)

        try:
            held = env_latents(retrieval.encodings, "spread", per)
            tracked = tracking_policy(policy, trainer.table, per, cfg.teacher_hold_steps[0], VALIDATE_STEPS)
            trajs = {"held": rollout(env, latent_policy(policy, held), VALIDATE_STEPS, on_step=encode),
                     "tracked": rollout(env, tracked, VALIDATE_STEPS)}
        finally:
            env.close()
        out: dict[str, float] = {kind: int(t.fell.sum()) for kind, t in trajs.items()}
        for kind, t in trajs.items():  # seconds up before the first fall; the rollout's length for those that stood
            out[f"{kind}_up_s"] = float(np.nan_to_num(t.first_fall_time(), nan=VALIDATE_STEPS * t.dt).mean())
        motion = [standing_motion(t.qpos, t.fallen, clips, references, trainer.dt) for t in trajs.values()]
        out["motion"] = float("nan") if None in motion else float(np.mean(motion))  # NaN: no clip moves
        out["retrieval"] = retrieval.overall()["accuracy"]
        if cfg.progress:
            print(f"train-llc: teacher round {r + 1}/{cfg.teacher_rounds} validation: {out['held']} held and "
                  f"{out['tracked']} tracked of {lib.num_clips * per} rollouts each fell in "
                  f"{VALIDATE_STEPS * trainer.dt:.0f} s (up for "
                  f"{out['held_up_s']:.1f} and {out['tracked_up_s']:.1f} s on average); motion while "
                  f"standing {out['motion']:.2f}; held retrieval {out['retrieval']:.2f}", file=sys.stderr)
        return out

    return validate


def _sampling_teacher(cfg: TrainLLCConfig, trainer: Trainer, fit_env: Any, lib: Any, gains: Any) -> tuple[Any, Any]:
    """teacher_sampling: the sampling teacher (llc/mpc.py) and the clips it performs (K,) bool: every
    clip ('all') or those the balance teacher falls on ('auto', `balance.unbalanced_clips`)."""
    import numpy as np

    from anyskill_cli.llc import balance, mpc

    if cfg.teacher_sampling == "all":
        sampled = np.ones(lib.num_clips, dtype=bool)
    else:
        sampled = balance.unbalanced_clips(fit_env, lib, trainer.dt, gains)
    names = [n for n, s in zip(lib.names, sampled) if s]
    if cfg.progress:
        why = "every clip" if cfg.teacher_sampling == "all" else "the balance teacher fell on them"
        print(f"train-llc: the sampling teacher performs {', '.join(names) if names else 'no clip'}"
              f"{f' ({why})' if names else ' (the balance teacher stood on every clip)'}", file=sys.stderr)
    gain = mpc.SamplingGains(cfg.teacher_samples, cfg.teacher_horizon, cfg.teacher_sigma, cfg.teacher_iterations,
                             cfg.teacher_sampling_centre, cfg.teacher_sampling_rate, cfg.teacher_sampling_cost,
                             cfg.teacher_sampling_joints, cfg.teacher_sampling_pick, cfg.teacher_sampling_knots)
    rng = np.random.default_rng(cfg.seed + 3)
    rows = int(trainer.table.data.shape[0])  # one table row per frame of the demo table
    return mpc.SamplingTeacher(fit_env.cfg, fit_env.num_envs, gain, rng, num_rows=rows), sampled


def _balanced_windows(cfg: TrainLLCConfig, trainer: Trainer, fit_env: Any, lib: Any, gains: Any) -> Any:
    """teacher_windows 'balanced': the windows the balance teacher performs (llc/balance.py), with
    a line on how many per clip; a library where it performs none is a one-line error."""
    from anyskill_cli.llc import balance

    try:
        windows = balance.balanced_windows(fit_env, lib, trainer.dt, gains, cfg.teacher_window_stride)
    except ValueError:
        raise AnyskillError("teacher_windows=balanced: the balance teacher falls in every window of this library; "
                            "use teacher_windows=all (or add clips that stand: idle, gestures)") from None
    counts = windows.clip_counts()
    total = sum(len(o) for o in windows.ok)
    if cfg.progress:
        none = [name for name, c in zip(lib.names, counts) if c == 0]
        print(f"train-llc: teacher_windows balanced: the teacher performs {int(counts.sum())} of {total} windows "
              f"(every {cfg.teacher_window_stride} frames) in {int((counts > 0).sum())} of {lib.num_clips} clips"
              + (f"; none of {', '.join(none)}" if none else ""), file=sys.stderr)
    return windows


def _report_reach(cfg: TrainLLCConfig, trainer: Trainer, fit_env: Any, lib: Any, gains: Any) -> None:
    """A line on the clips the balance teacher falls on (`balance.unbalanced_clips`: within 3 s from
    most of 4 starts): the fit teaches what the teacher does, so the controller will not perform
    those clips either."""
    from anyskill_cli.llc import balance

    bad = [name for name, b in zip(lib.names, balance.unbalanced_clips(fit_env, lib, trainer.dt, gains)) if b]
    if not bad:
        print("train-llc: the balance teacher follows every clip for 3 s from most of 4 starts each", file=sys.stderr)
        return
    print(f"train-llc: the balance teacher falls within 3 s from most of 4 starts on {len(bad)} of {lib.num_clips} "
          f"clips ({', '.join(bad)}); the fit teaches what the teacher does, so expect the controller to fall on them "
          f"too (teacher_sampling = 'auto' gives such clips to the sampling teacher)", file=sys.stderr)


def _fit_to_teacher(cfg: TrainLLCConfig, trainer: Trainer, env: Any, run_dir: Path, prepare: Any,
                    resuming: bool = False) -> None:
    """actor_init 'teacher': DAgger on the balance teacher (llc/teacher.py) in a second,
    non-terminating env over the same library, before the first update. After each round the fit's
    state goes to `run_dir`/FIT_STATE (`prepare()` makes the run directory first), from which a
    `resuming` run goes on; the first checkpoint removes it."""
    from anyskill_cli.llc import balance, teacher
    from anyskill_cli.llc.setup import make_llc_env
    from anyskill_cli.runs.checkpoint import atomic_write

    state_path = run_dir / FIT_STATE
    resume = torch.load(state_path, map_location="cpu", weights_only=True) if resuming and state_path.is_file() else None
    before = float(resume.get("seconds", 0.0)) if resume is not None else 0.0
    if resume is not None and cfg.progress:
        print(f"train-llc: resuming the teacher fit after round {resume['rounds_done']} of {cfg.teacher_rounds}",
              file=sys.stderr)
    done = [0 if resume is None else int(resume["rounds_done"])]

    def save(state: dict) -> None:
        prepare()
        state["seconds"] = before + time.perf_counter() - t0
        atomic_write(state_path, lambda t: torch.save(state, t))
        done[0] = int(state["rounds_done"])

    lib = getattr(env, "motion_lib", None)
    if lib is None:
        raise AnyskillError("actor_init = 'teacher' needs an environment with a motion library")
    fit_env = make_llc_env(cfg, lib, terminate=False, init_ref_prob=0.0, init_fall_prob=0.0, recovery_episode_prob=0.0)

    def report(r: int, falls: float, mse: float, samples: int) -> None:
        if cfg.progress:
            print(f"train-llc: teacher round {r + 1}/{cfg.teacher_rounds} ({'teacher' if r == 0 else 'actor'} acting): "
                  f"{falls:.1f} falls per 1k steps, fit MSE {mse:.4f} on {samples} samples", file=sys.stderr)

    t0 = time.perf_counter()
    gains = balance.BalanceGains(cfg.teacher_kp, cfg.teacher_kd, cfg.teacher_kh, cfg.teacher_sole_band)
    sampler, sampled = None, None
    windows = None
    bar = None
    try:
        if cfg.progress and cfg.teacher_sampling == "off":
            _report_reach(cfg, trainer, fit_env, lib, gains)
        if cfg.teacher_windows == "balanced":
            windows = _balanced_windows(cfg, trainer, fit_env, lib, gains)
        if cfg.teacher_sampling != "off":
            sampler, sampled = _sampling_teacher(cfg, trainer, fit_env, lib, gains)
            if sampled.any() and cfg.progress:
                from anyskill_cli.progress import Progress

                bar = Progress((cfg.teacher_rounds - done[0]) * cfg.teacher_steps, "teacher fit", unit="step")
        fit = teacher.distil(trainer, fit_env, cfg.teacher_rounds, cfg.teacher_steps, cfg.teacher_fit_steps, cfg.imitate_lr,
                             gains, hold=(cfg.teacher_hold_steps[0], cfg.teacher_hold_steps[1]),
                             continue_prob=cfg.teacher_continue_prob, mix=cfg.teacher_mix,
                             blocks=(cfg.teacher_blocks[0], cfg.teacher_blocks[1]),
                             noise=(cfg.teacher_noise, cfg.teacher_noise_steps), align_coef=cfg.teacher_align_coef, progress=report,
                             validate=_fit_validator(cfg, trainer, lib) if cfg.teacher_keep_best else None,
                             keep_motion=cfg.teacher_keep_motion, keep_retrieval=cfg.teacher_keep_retrieval,
                             sampler=sampler, sampled_clips=sampled, tick=None if bar is None else bar.update,
                             windows=windows, redraw=cfg.teacher_redraw, resume=resume, save=save,
                             pingpong=(cfg.teacher_pingpong_prob, *cfg.teacher_pingpong_steps))
    except KeyboardInterrupt:
        if done[0]:
            saved = f"round 1 of {cfg.teacher_rounds} is" if done[0] == 1 else f"rounds 1-{done[0]} of {cfg.teacher_rounds} are"
            print(f"train-llc: teacher {saved} saved in {run_dir}; continue with --resume {run_dir}", file=sys.stderr)
        raise
    finally:
        if bar is not None:
            bar.close()
        if sampler is not None:
            sampler.close()
        fit_env.close()
    if "teacher/kept_round" in fit:
        trainer.counters["fit_kept_round"] = int(fit["teacher/kept_round"])  # for the model card
        if cfg.progress:
            print(f"train-llc: kept the actor of teacher round {int(fit['teacher/kept_round']) + 1}", file=sys.stderr)
    # recorded beside the updates' counters (checkpoints, the exported controller's model card)
    trainer.counters["fit_seconds"] = before + time.perf_counter() - t0
    trainer.counters["fit_steps"] = cfg.teacher_rounds * cfg.teacher_steps * fit_env.num_envs


def run(cfg: TrainLLCConfig, env: Any = None, table: DemoTable | None = None,
        argv: list[str] | None = None) -> TrainResult:
    """Train (or continue) a low-level controller; everything lands in the run directory.

    `env` and `table` may be injected (tests); by default they come from `cfg.motions`.
    """
    from anyskill_cli.llc.setup import build_demo_table, make_llc_env
    from anyskill_cli.runs import checkpoint, rundir

    if cfg.threads > 0:
        torch.set_num_threads(cfg.threads)
    torch.set_flush_denormal(True)  # denormal floats slow CPU matmuls by orders of magnitude
    device = cfg.resolved_device()  # before any work: 'cuda' without a GPU is a one-line error
    resume_state, resume_dir = None, None
    fit_resume = bool(cfg.resume) and fit_in_progress(cfg.resume)  # stopped during the teacher fit
    if fit_resume:
        resume_dir = Path(cfg.resume)
    elif cfg.resume:
        resume_state, _ = checkpoint.load(cfg.resume, "llc")
        resume_dir = checkpoint.resolve(cfg.resume, "llc").parent.parent
    run_dir = rundir.plan(cfg.out, resume_dir, cfg.overwrite, "runs/train_llc")
    resuming_here = resume_dir is not None and run_dir.resolve() == resume_dir.resolve()
    if fit_resume and not resuming_here:
        raise AnyskillError(f"--resume {cfg.resume}: the run stopped during its teacher fit and goes on in its own "
                            "folder; leave out --out")
    prepared = False

    def prepare() -> None:  # the run folder and its files, once (before the fit's first state or the loop)
        nonlocal prepared
        if not prepared:
            rundir.create(run_dir, cfg.overwrite, resuming_here)
            rundir.write_run_files(run_dir, config_to_dict(cfg), argv, cfg.seed)
            prepared = True

    def save(name: str, full: bool) -> Path:
        path = save_checkpoint(trainer, run_dir, name, full)
        (run_dir / FIT_STATE).unlink(missing_ok=True)  # the checkpoint holds the fitted networks now
        return path

    if env is None or table is None:
        from anyskill_cli.motion.library import MotionLibrary

        if not cfg.motions:
            raise AnyskillError("--motions DIR is required (a motion library made by `anyskill retarget`)")
        lib = MotionLibrary.load(cfg.motions)
        env = env or make_llc_env(cfg, lib)
        table = table or build_demo_table(lib, float(env.control_dt))
    try:
        trainer = Trainer(cfg, env, table, device)
        if cfg.actor_init == "imitate" and resume_state is None and cfg.imitate_steps > 0:
            fit = imitate(trainer, cfg.imitate_steps, cfg.imitate_lr)
            if cfg.progress:
                print(f"train-llc: imitation init, {cfg.imitate_steps} steps: action MSE {fit['imitate/mse_first']:.4f} "
                      f"-> {fit['imitate/mse_last']:.4f}", file=sys.stderr)
        if cfg.actor_init == "teacher" and resume_state is None:
            _fit_to_teacher(cfg, trainer, env, run_dir, prepare, resuming=fit_resume)
        exact = True
        if resume_state is not None:
            exact = trainer.load_state_dict(resume_state)
            if not exact:
                print("train-llc: this env cannot save its state; resuming from freshly reset envs "
                      "(not bit-for-bit)", file=sys.stderr)
        prepare()
        outcome = train_loop(
            "train-llc", trainer, run_dir, LoopSettings.from_config(cfg), save, panels(cfg),
            lambda m: f"upd {trainer.counters['update']} r {m.get('reward/disc', 0):.2f} "
                      f"len {m.get('episode/running_length', 0):.0f}")
    finally:
        close = getattr(env, "close", None)
        if callable(close):
            close()
    return TrainResult("train-llc", run_dir, outcome.checkpoint, run_dir / "metrics.jsonl",
                       run_dir / "learning_curves.png", trainer.counters["update"], trainer.counters["steps"],
                       outcome.seconds, outcome.interrupted, exact, outcome.last, outcome.time_limited, SUMMARY_KEYS)
