"""The train-hlc stage: instructions + a frozen low-level controller + a scorer -> a high-level policy.

`run(cfg)` checks everything a user can get wrong before any heavy work (the controller
checkpoint, the texts and their token counts, the reward model and its weights, a resumed run's
controller and scorer), plans the run directory, builds the env (standing starts facing the
training camera, falls reported but handled by the high-level episode rules), the latent bank
(`latent_bank` encoded demo windows) and the renderer, then trains through `runs.loop.train_loop`.
Checkpoints (kind `hlc`) record the controller and the scorer by path and content hash. With
`--reward-model projection:RUN` (a state projection, docs/method.md section 6) nothing is rendered
unless `projection_drift_every` asks for drift checks; a projection made for another camera or
frame size than this run's is refused (`check_projection`). The best
policy by mean similarity is kept as checkpoints/best; at the end play-hlc rolls out the final and
best policies (`stages.play_hlc`).
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
import sys
from pathlib import Path
from typing import Any

import torch

from anyskill_cli.errors import AnyskillError
from anyskill_cli.hlc.config import TrainHLCConfig
from anyskill_cli.runs.loop import LoopSettings, TrainResult, train_loop

SUMMARY_KEYS = ("reward/total", "reward/clip", "similarity/mean", "episode/length", "et/head_rate",
                "et/decrease_rate", "time/steps_per_s")


def file_hash(path: Path) -> str:
    h = hashlib.sha256()
    with Path(path).open("rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()[:16]


# Settings that fix the shapes of what a checkpoint holds; `--resume` refuses a change to them.
FIXED_ON_RESUME = ("num_envs", "actor_hidden", "critic_hidden")


def build_config(config: str | None = None, overrides: dict[str, Any] | None = None,
                 resume: str = "") -> TrainHLCConfig:
    """defaults < `config` TOML < overrides; with `resume`, the run's saved config < overrides."""
    from anyskill_cli.config import load_config, refuse_shape_changes
    from anyskill_cli.runs.checkpoint import resolve

    overrides = dict(overrides or {})
    if resume:
        if config:
            raise AnyskillError("--resume uses the run's saved config; change settings with --set instead of --config")
        saved = json.loads(resolve(resume, "hlc").with_suffix(".json").read_text())["config"]
        known = {f.name for f in dataclasses.fields(TrainHLCConfig)}
        for key in ("llc", "reward_model"):  # a resumed run keeps its controller and scorer
            if key in overrides and overrides[key] != saved.get(key):
                raise AnyskillError(f"--resume {resume}: the run was trained with --{key.replace('_', '-')} "
                                    f"{saved.get(key)}, not {overrides[key]}; start a new run to change it")
        cfg = load_config(TrainHLCConfig, None, {**{k: v for k, v in saved.items() if k in known},
                                                 **overrides, "resume": resume})
        refuse_shape_changes(cfg, saved, FIXED_ON_RESUME)
        return cfg
    return load_config(TrainHLCConfig, config, overrides)


def read_texts(cfg: TrainHLCConfig) -> tuple[list[str], list[float]]:
    """The instructions and their weights from --text and --text-file; one line when there are none."""
    texts, weights = [t for t in cfg.texts], [1.0] * len(cfg.texts)
    if cfg.text_file:
        from anyskill_cli.prompts.format import read_prompts

        for p in read_prompts(cfg.text_file):
            if p.weight > 0:
                texts.append(p.text)
                weights.append(float(p.weight))
    if any(not t.strip() for t in texts):
        raise AnyskillError("--text: an instruction is empty; give the text to follow, e.g. "
                            "--text \"raise both arms above the head\"")
    if not texts:
        raise AnyskillError("--text: give the instruction to learn, e.g. --text \"raise both arms above the head\" "
                            "(or --text-file prompts/FILE.yaml)")
    return texts, weights


def load_llc(spec: str, device: str) -> Any:
    from anyskill_cli.llc.policy import FrozenLLC

    if not spec:
        raise AnyskillError("--llc is required: a train-llc run directory (or 'default', the shipped controller)")
    try:
        return FrozenLLC.load(spec, device)
    except AnyskillError as exc:
        raise AnyskillError(f"--llc: {exc}") from None


def load_reward_model(cfg: TrainHLCConfig, device: str) -> Any:
    from anyskill_cli.reward.base import load_scorer

    if cfg.clip_weights:
        if not Path(cfg.clip_weights).is_file():
            raise AnyskillError(f"--clip-weights {cfg.clip_weights}: file not found")
        os.environ["ANYSKILL_CLIP_WEIGHTS"] = str(cfg.clip_weights)
    return load_scorer(cfg.reward_model, device)


def latent_bank(llc: Any, cfg: TrainHLCConfig, control_dt: float, gen: torch.Generator) -> torch.Tensor:
    """`cfg.latent_bank` encodings of random 2-s windows of the controller's motion library (K, Z)."""
    from anyskill_cli.envs.interface import ENC_FRAMES
    from anyskill_cli.llc.setup import build_demo_table
    from anyskill_cli.motion.library import MotionLibrary

    motions = cfg.motions or llc.motions
    if not motions or not Path(motions, "library.toml").is_file():
        raise AnyskillError(f"--motions: the controller's motion library {motions or '(none recorded)'} is not here; "
                            "pass --motions DIR (the library it was trained on) for the latent bank")
    table = build_demo_table(MotionLibrary.load(motions), control_dt)
    clips, ends = table.sample_latent_sources(cfg.latent_bank, ENC_FRAMES, gen)
    return llc.encode(table.windows(clips, ends, ENC_FRAMES)).cpu()


def make_hlc_env(llc: Any, cfg: TrainHLCConfig, num_envs: int | None = None, seed: int | None = None) -> Any:
    """The controller's env with standing starts facing the camera, no reference or fall starts, and
    falls reported (the high-level episode rules decide what ends an episode)."""
    from anyskill_cli.llc.config import TrainLLCConfig
    from anyskill_cli.llc.setup import make_llc_env

    tcfg = TrainLLCConfig.from_saved(llc.config)
    tcfg = dataclasses.replace(tcfg, seed=cfg.seed if seed is None else seed, backend=cfg.backend).with_env(
        init_ref_prob=0.0, init_fall_prob=0.0, recovery_episode_prob=0.0,
        episode_length=cfg.episode_steps * cfg.llc_steps + 1, num_threads=cfg.physics_threads)
    return make_llc_env(tcfg, None, num_envs=num_envs or cfg.num_envs, terminate=False, random_heading=False)


def check_projection(scorer: Any, cfg: TrainHLCConfig, camera: Any) -> None:
    """A state projection fits the camera and frame size its data were rendered with: one line otherwise."""
    from anyskill_cli.projection.dataset import camera_key

    where = scorer.path.with_suffix(".json")
    ours = {"kind": "hlc", "eye": list(camera.eye), "fovy": camera.fovy}
    if camera_key(scorer.camera) != camera_key(ours):
        raise AnyskillError(f"{where}: the projection was trained for the camera {scorer.camera.get('kind')} eye "
                            f"{scorer.camera.get('eye')} fovy {scorer.camera.get('fovy')}, and train-hlc renders with eye "
                            f"{list(camera.eye)} fovy {camera.fovy}; collect data with the training camera and fine-tune")
    if cfg.image_size and cfg.image_size != scorer.image_size:
        raise AnyskillError(f"{where}: the projection was trained on {scorer.image_size} px frames of "
                            f"{scorer.base.name}, not the image_size {cfg.image_size} asked for; drop image_size or "
                            "collect data at that size")


def provenance(llc: Any, scorer: Any, texts: list[str], weights: list[float], image_size: int) -> dict[str, Any]:
    """What a checkpoint records about how it was trained: texts, controller and scorer (hashed once)."""
    return {"texts": texts, "text_weights": weights,
            "llc": {"path": str(llc.path), "hash": file_hash(llc.path)},
            "reward_model": {"name": scorer.name, "version": scorer.version, "is_random": bool(scorer.is_random),
                             "image_size": int(image_size)}}


def check_resume(meta: dict[str, Any], made_with: dict[str, Any]) -> None:
    """A resumed run must use the controller and the scorer it was trained with."""
    saved_llc, saved_rm = meta.get("llc", {}), meta.get("reward_model", {})
    llc, rm = made_with["llc"], made_with["reward_model"]
    if saved_llc.get("hash") and saved_llc["hash"] != llc["hash"]:
        raise AnyskillError(f"--resume: the run was trained with the controller {saved_llc.get('path')} "
                            f"(hash {saved_llc['hash']}), and {llc['path']} differs; resume with that controller")
    if saved_rm.get("version") and (saved_rm.get("name"), saved_rm.get("version")) != (rm["name"], rm["version"]):
        raise AnyskillError(f"--resume: the run was trained with the reward model {saved_rm.get('name')} "
                            f"({saved_rm.get('version')}), not {rm['name']} ({rm['version']}); start a new run")


def save_checkpoint(trainer: Any, run_dir: Path, name: str, full: bool, made_with: dict[str, Any]) -> Path:
    from anyskill_cli.runs import checkpoint
    from anyskill_cli.runs.rundir import code_version

    if full:
        tensors = trainer.state_dict()
    else:
        tensors = {"networks": {k: m.state_dict() for k, m in trainer.networks().items()},
                   "normalizers": {k: m.state_dict() for k, m in trainer.normalizers().items()},
                   "text_features": trainer.text_feat, "latent_bank": trainer.bank}
    meta = {"kind": "resumable" if full else "policy", "arch": trainer.arch(), "config": dataclasses.asdict(trainer.cfg),
            "counters": dict(trainer.counters), "code_version": code_version(), **made_with,
            "env": {"obs_dim": trainer.env.obs_dim, "control_dt": float(trainer.env.control_dt)}}
    return checkpoint.save(run_dir / "checkpoints" / name, tensors, meta, "hlc")


class _KeepBest:
    """Wraps the trainer for the loop: after each update, the policy with the best mean similarity is
    saved as checkpoints/best (policy only)."""

    def __init__(self, trainer: Any, save_best):
        self.trainer, self.save_best = trainer, save_best
        self.counters, self.steps_per_update = trainer.counters, trainer.steps_per_update
        self.best = float(trainer.counters.get("best_similarity", float("-inf")))

    def update(self) -> dict[str, float]:
        m = self.trainer.update()
        if m["similarity/mean"] > self.best:
            self.best = m["similarity/mean"]
            self.trainer.counters["best_similarity"] = self.best
            self.trainer.counters["best_update"] = self.trainer.counters["update"]
            self.save_best()
        m["similarity/best"] = self.best
        return m


def run(cfg: TrainHLCConfig, argv: list[str] | None = None) -> TrainResult:
    from anyskill_cli.render.gl import ensure_backend

    ensure_backend()  # before anything imports MuJoCo: the GL backend is chosen at its import
    from anyskill_cli.hlc.trainer import PANELS, HLCTrainer
    from anyskill_cli.render.batch import BatchRenderer
    from anyskill_cli.render.camera import Camera
    from anyskill_cli.reward.base import check_texts
    from anyskill_cli.runs import checkpoint, rundir

    if cfg.threads > 0:
        torch.set_num_threads(cfg.threads)
    torch.set_flush_denormal(True)
    device = cfg.resolved_device()
    texts, weights = read_texts(cfg)
    resume_state, resume_meta, resume_dir = None, None, None
    if cfg.resume:
        resume_state, resume_meta = checkpoint.load(cfg.resume, "hlc")
        resume_dir = checkpoint.resolve(cfg.resume, "hlc").parent.parent
    run_dir = rundir.plan(cfg.out, resume_dir, cfg.overwrite, "runs/train_hlc")
    llc = load_llc(cfg.llc, device)
    scorer = load_reward_model(cfg, device)
    check_texts(scorer, texts)
    from_states = bool(getattr(scorer, "from_states", False))
    if from_states:
        check_projection(scorer, cfg, Camera.hlc())
        if cfg.record_states:
            raise AnyskillError(f"--record-states {cfg.record_states}: records rendered frames and their features, and "
                                f"{scorer.name} renders none; record with the scorer the projection was trained for")
    size = cfg.image_size or scorer.image_size
    made_with = provenance(llc, scorer, texts, weights, size)
    if resume_meta is not None:
        check_resume(resume_meta, made_with)
    if scorer.is_random:
        print(f"train-hlc: {scorer.name} has RANDOM weights (tests and benchmarks only): its rewards mean nothing",
              file=sys.stderr)
    env = make_hlc_env(llc, cfg)
    renderer = recorder = None
    try:
        bank = resume_state["latent_bank"] if resume_state is not None else \
            latent_bank(llc, cfg, float(env.control_dt), torch.Generator().manual_seed(cfg.seed))
        if not from_states or cfg.projection_drift_every > 0:
            renderer = BatchRenderer(size, size)
        trainer = HLCTrainer(cfg, env, llc, scorer, texts, weights, bank, renderer, Camera.hlc(), device)
        exact = True
        if resume_state is not None:
            exact = trainer.load_state_dict(resume_state)
        elif cfg.start_search_steps > 0:
            st = trainer.search_start()
            print(f"train-hlc: start at demo latent {int(st['start/index'])} of {len(bank)}: similarity "
                  f"{st['start/similarity']:+.3f} over {cfg.start_search_steps} high-level steps (median "
                  f"{st['start/median']:+.3f}; {int(st['start/kept'])} kept the head up)", file=sys.stderr)
        if cfg.record_states:
            from anyskill_cli.projection.recorder import StateRecorder

            cam = Camera.hlc()
            recorder = StateRecorder.open(cfg.record_states, scorer, {"kind": "hlc", "eye": list(cam.eye), "fovy": cam.fovy},
                                          texts, "train-hlc", str(run_dir), size, env.num_envs)
            trainer.recorder = recorder
        rundir.create(run_dir, cfg.overwrite, resume_dir is not None and run_dir.resolve() == resume_dir.resolve())
        rundir.write_run_files(run_dir, dataclasses.asdict(cfg), argv, cfg.seed)
        save = lambda name, full: save_checkpoint(trainer, run_dir, name, full, made_with)  # noqa: E731
        keeper = _KeepBest(trainer, lambda: save("best", False))
        outcome = train_loop("train-hlc", keeper, run_dir, LoopSettings.from_config(cfg), save, PANELS,
                             lambda m: f"upd {trainer.counters['update']} sim {m.get('similarity/mean', 0):.3f}")
    finally:
        if recorder is not None:
            recorder.close()
        if renderer is not None:
            renderer.close()
        env.close()
    extra: dict[str, Any] = {"reward model": scorer.name + (" (RANDOM weights: test only)" if scorer.is_random else "")
                             + (f" (from states, no rendering; texts by {scorer.base.name})" if from_states else "")}
    if recorder is not None:
        extra["states"] = f"{recorder.records} records in {cfg.record_states} (finetune-projection {cfg.record_states})"
    if cfg.play and not outcome.interrupted and trainer.counters["update"] > 0:
        from anyskill_cli.eval.pose_checks import describe
        from anyskill_cli.stages.play_hlc import PlayHLCConfig, run as play

        res = play(PlayHLCConfig(run=str(run_dir), out=str(run_dir / "play"), episodes=min(4, cfg.num_envs),
                                 max_videos=cfg.play_videos),
                   scorer=scorer, llc=llc)
        extra["play"] = str(res.out)
        c = res.info["policies"]["latest"]["checks"]
        extra["state check"] = f"{describe(c)} (shares of frames; the final policy, from the simulator state)"
    return TrainResult("train-hlc", run_dir, outcome.checkpoint, run_dir / "metrics.jsonl",
                       run_dir / "learning_curves.png", trainer.counters["update"], trainer.counters["steps"],
                       outcome.seconds, outcome.interrupted, exact, outcome.last, outcome.time_limited,
                       SUMMARY_KEYS, extra)
