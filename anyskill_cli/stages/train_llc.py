"""The train-llc stage: motion library -> environment -> `llc.trainer.Trainer` -> run directory.

`run(cfg)` wires a Trainer to the motion library, the env and a run directory (resolved config,
command line, code version, metrics JSONL, learning curves, checkpoints), handles `--resume`,
`max_minutes` and Ctrl-C. `build_demo_table`, `llc_env_config` and `make_llc_env` are shared with
play-llc, the snapshot judge, crosscheck and bench llc.
"""

from __future__ import annotations

import json
import math
import shlex
import signal
import subprocess
import sys
import threading
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch

from anyskill_cli.errors import AnyskillError
from anyskill_cli.llc.buffers import DemoTable
from anyskill_cli.llc.config import TrainLLCConfig
from anyskill_cli.llc.trainer import Trainer


@dataclass
class TrainLLCResult:
    run_dir: Path
    checkpoint: Path | None
    metrics: Path
    plot: Path
    updates: int
    steps: int
    seconds: float
    interrupted: bool
    exact_resume: bool
    last: dict[str, float]
    time_limited: bool = False  # stopped by max_minutes (resumable, not an error)

    def summary(self) -> str:
        lines = [f"train-llc: {self.updates} updates, {self.steps} control steps in {self.seconds:.0f} s"
                 + (" (interrupted; resume with --resume " + str(self.run_dir) + ")" if self.interrupted else "")
                 + (" (max_minutes reached; continue with --resume " + str(self.run_dir) + ")" if self.time_limited else "")]
        keys = ("reward/disc", "episode/length", "episode/fall_rate", "disc/acc_demo", "disc/acc_agent", "time/steps_per_s")
        lines.append("  last update: " + ", ".join(f"{k}={self.last[k]:.3g}" for k in keys if k in self.last))
        lines.append(f"  run directory: {self.run_dir}")
        lines.append(f"  checkpoint:    {self.checkpoint}")
        lines.append(f"  metrics:       {self.metrics}")
        lines.append(f"  curves:        {self.plot}")
        return "\n".join(lines)


def code_version() -> str:
    """`git describe` of the source tree when available, else the package version."""
    from anyskill_cli import __version__

    try:
        res = subprocess.run(["git", "describe", "--always", "--dirty", "--tags"], cwd=Path(__file__).parent,
                             capture_output=True, text=True, timeout=5)
        if res.returncode == 0 and res.stdout.strip():
            return f"{__version__}+git.{res.stdout.strip()}"
    except (OSError, subprocess.TimeoutExpired):
        pass
    return __version__


def build_demo_table(lib: Any, control_dt: float) -> DemoTable:
    """Every clip's motion frames at the control rate, from the env's own frame function."""
    from anyskill_cli.envs.observations import demo_windows

    frames = []
    for k in range(lib.num_clips):
        times = np.arange(int(np.floor(lib.durations[k] / control_dt + 1e-6)) + 1) * control_dt
        w = demo_windows(lib, np.full(len(times), k), times, 1, dt=control_dt)
        frames.append(torch.from_numpy(np.ascontiguousarray(w[:, 0], dtype=np.float32)))
    return DemoTable(frames, torch.as_tensor(lib.weights), list(lib.names))


def llc_env_config(cfg: TrainLLCConfig, num_envs: int | None = None, **overrides: Any) -> Any:
    """The run's EnvConfig: env_ settings go to EnvConfig fields of the same name; `overrides` last."""
    import dataclasses as dc

    from anyskill_cli.envs import EnvConfig

    names = {f.name for f in dc.fields(EnvConfig)}
    unknown = sorted(k for k in cfg.env_extra if k not in names)
    if unknown:
        raise AnyskillError(f"env_extra: unknown environment settings {unknown} (known: {', '.join(sorted(names))})")
    wanted = dict(cfg.env_fields(), num_envs=num_envs or cfg.num_envs, seed=cfg.seed, backend=cfg.backend)
    wanted.update(overrides)
    return EnvConfig(**{k: v for k, v in wanted.items() if k in names})


def make_llc_env(cfg: TrainLLCConfig, lib: Any, num_envs: int | None = None) -> Any:
    """The run's environment through the package factory."""
    from anyskill_cli.envs import make_env

    return make_env(llc_env_config(cfg, num_envs), lib)


def _write_run_files(run_dir: Path, cfg: TrainLLCConfig, argv: list[str] | None) -> None:
    import dataclasses as dc

    run_dir.mkdir(parents=True, exist_ok=True)
    (run_dir / "config.json").write_text(json.dumps(dc.asdict(cfg), indent=2))
    with (run_dir / "command.txt").open("a") as f:
        f.write(shlex.join(argv if argv is not None else sys.argv) + "\n")
    info = {"code_version": code_version(), "seed": cfg.seed, "torch": torch.__version__,
            "numpy": np.__version__, "python": sys.version.split()[0], "started": time.strftime("%Y-%m-%d %H:%M:%S")}
    (run_dir / "version.json").write_text(json.dumps(info, indent=2))


def save_checkpoint(trainer: Trainer, run_dir: Path, name: str = "latest", full: bool = True) -> Path:
    import dataclasses as dc

    from anyskill_cli.llc import checkpoint

    if full:
        tensors = trainer.state_dict()
    else:
        tensors = {"networks": {k: m.state_dict() for k, m in trainer.networks().items()},
                   "normalizers": {k: m.state_dict() for k, m in trainer.normalizers().items()}}
    meta = {"kind": "resumable" if full else "policy", "arch": trainer.arch(), "config": dc.asdict(trainer.cfg),
            "counters": dict(trainer.counters), "code_version": code_version(),
            "env": {"obs_dim": trainer.env.obs_dim, "amp_dim": trainer.env.amp_dim,
                    "num_actions": trainer.env.num_actions, "control_dt": trainer.dt},
            "clips": list(trainer.table.names)}
    return checkpoint.save(run_dir / "checkpoints" / name, tensors, meta)


def _jsonable(v: Any) -> Any:
    return v if not isinstance(v, float) or math.isfinite(v) else None


def run(cfg: TrainLLCConfig, env: Any = None, table: DemoTable | None = None,
        argv: list[str] | None = None) -> TrainLLCResult:
    """Train (or continue) a low-level controller; everything lands in the run directory.

    `env` and `table` may be injected (tests); by default they come from `cfg.motions`.
    """
    from anyskill_cli.llc import checkpoint
    from anyskill_cli.llc.plots import plot_learning_curves
    from anyskill_cli.progress import Progress

    if cfg.threads > 0:
        torch.set_num_threads(cfg.threads)
    torch.set_flush_denormal(True)  # denormal floats slow CPU matmuls by orders of magnitude
    resume_state = None
    if cfg.resume:
        resume_state, _ = checkpoint.load(cfg.resume)
    run_dir = Path(cfg.out) if cfg.out else (
        checkpoint.resolve(cfg.resume).parent.parent if cfg.resume else Path("runs/train_llc") / time.strftime("%Y%m%d-%H%M%S"))
    if env is None or table is None:
        from anyskill_cli.motion.library import MotionLibrary

        if not cfg.motions:
            raise AnyskillError("--motions DIR is required (a motion library made by `anyskill retarget`)")
        lib = MotionLibrary.load(cfg.motions)
        env = env or make_llc_env(cfg, lib)
        table = table or build_demo_table(lib, float(env.control_dt))
    trainer = Trainer(cfg, env, table)
    exact = True
    if resume_state is not None:
        exact = trainer.load_state_dict(resume_state)
        if not exact:
            print("train-llc: this env cannot save its state; resuming from freshly reset envs "
                  "(not bit-for-bit)", file=sys.stderr)
    _write_run_files(run_dir, cfg, argv)
    metrics_path, plot_path = run_dir / "metrics.jsonl", run_dir / "learning_curves.png"

    stop = {"requested": False}
    previous = None
    if threading.current_thread() is threading.main_thread():
        def _on_sigint(signum, frame):  # first Ctrl-C: finish this update, save, exit
            if stop["requested"]:
                raise KeyboardInterrupt
            stop["requested"] = True
            print("\ntrain-llc: Ctrl-C - saving a checkpoint after this update (again to abort)", file=sys.stderr)
        previous = signal.signal(signal.SIGINT, _on_sigint)

    start_update = trainer.counters["update"]
    steps_per_update = cfg.horizon * env.num_envs
    last: dict[str, float] = {}
    ckpt: Path | None = None
    t0 = time.perf_counter()
    timed_out = False
    if start_update == 0 and cfg.snapshot_every:  # the untrained policy, for `play-llc --snapshots`
        save_checkpoint(trainer, run_dir, "policy_000000", full=False)
    try:
        with Progress(max(cfg.max_updates - start_update, 0) * steps_per_update, "train-llc", "steps",
                      enabled=None if cfg.progress else False) as bar:
            while trainer.counters["update"] < cfg.max_updates and not stop["requested"]:
                if cfg.max_minutes and time.perf_counter() - t0 >= 60.0 * cfg.max_minutes:
                    timed_out = True
                    break
                last = trainer.update()
                u = trainer.counters["update"]
                if u % cfg.log_every == 0 or u == cfg.max_updates:
                    with metrics_path.open("a") as f:
                        f.write(json.dumps({k: _jsonable(v) for k, v in last.items()}) + "\n")
                if u % cfg.plot_every == 0 or u == cfg.max_updates:
                    plot_learning_curves(metrics_path, plot_path)
                if u % cfg.checkpoint_every == 0:
                    ckpt = save_checkpoint(trainer, run_dir)
                if cfg.snapshot_every and u % cfg.snapshot_every == 0:
                    save_checkpoint(trainer, run_dir, f"policy_{u:06d}", full=False)
                bar.update(steps_per_update, note=f"upd {u} r {last.get('reward/disc', 0):.2f} "
                                                  f"len {last.get('episode/running_length', 0):.0f}")
        ckpt = save_checkpoint(trainer, run_dir)
        plot_learning_curves(metrics_path, plot_path)
    finally:
        if previous is not None:
            signal.signal(signal.SIGINT, previous)
        close = getattr(env, "close", None)
        if callable(close):
            close()
    return TrainLLCResult(run_dir, ckpt, metrics_path, plot_path, trainer.counters["update"], trainer.counters["steps"],
                          time.perf_counter() - t0, stop["requested"], exact, last, timed_out)
