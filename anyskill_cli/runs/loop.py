"""One training loop for every stage: updates, metrics, curves, checkpoints, time limit, Ctrl-C.

A trainer is anything with `update() -> dict` (one update's metrics line), `counters` (a dict
with at least "update" and "steps") and `steps_per_update`. `train_loop` calls it until
`max_updates`, writes a metrics line every `log_every` updates, refreshes the curves PNG, saves a
resumable checkpoint every `checkpoint_every` updates and a policy snapshot every
`snapshot_every`, stops after `max_minutes` (with a checkpoint: resumable), and on the first
Ctrl-C finishes the update, saves and returns (a second Ctrl-C aborts).
"""

from __future__ import annotations

import signal
import sys
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Protocol

from anyskill_cli.runs.rundir import append_metrics


class Trainable(Protocol):
    counters: dict[str, Any]
    steps_per_update: int

    def update(self) -> dict[str, float]: ...


@dataclass
class LoopSettings:
    max_updates: int
    max_minutes: float = 0.0
    log_every: int = 1
    plot_every: int = 10
    checkpoint_every: int = 50
    snapshot_every: int = 0
    progress: bool = True

    @classmethod
    def from_config(cls, cfg: Any) -> "LoopSettings":
        return cls(cfg.max_updates, cfg.max_minutes, cfg.log_every, cfg.plot_every, cfg.checkpoint_every,
                   getattr(cfg, "snapshot_every", 0), cfg.progress)


@dataclass
class TrainResult:
    """What a training stage returns; `summary()` is what its command prints."""

    stage: str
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
    summary_keys: tuple[str, ...] = ()
    extra: dict[str, Any] = field(default_factory=dict)  # stage-specific outputs (videos, reports)
    step_unit: str = "control steps"  # what `steps` counts

    def summary(self) -> str:
        tail = ""
        if self.interrupted:
            tail = f" (interrupted; resume with --resume {self.run_dir})"
        elif self.time_limited:
            tail = f" (max_minutes reached; continue with --resume {self.run_dir})"
        lines = [f"{self.stage}: {self.updates} updates, {self.steps} {self.step_unit} in {self.seconds:.0f} s{tail}"]
        shown = [f"{k}={self.last[k]:.3g}" for k in self.summary_keys if isinstance(self.last.get(k), (int, float))]
        if shown:
            lines.append("  last update: " + ", ".join(shown))
        lines.append(f"  run directory: {self.run_dir}")
        lines.append(f"  checkpoint:    {self.checkpoint}")
        lines.append(f"  metrics:       {self.metrics}")
        lines.append(f"  curves:        {self.plot}")
        for name, value in self.extra.items():
            lines.append(f"  {name + ':':14s} {value}")
        return "\n".join(lines)


@dataclass
class LoopOutcome:
    checkpoint: Path | None
    last: dict[str, float]
    seconds: float
    interrupted: bool
    time_limited: bool


def train_loop(stage: str, trainer: Trainable, run_dir: Path, s: LoopSettings,
               save: Callable[[str, bool], Path], panels: tuple[str, ...],
               note: Callable[[dict[str, float]], str] = lambda m: "") -> LoopOutcome:
    """Run `trainer` to `s.max_updates`; `save(name, full)` writes checkpoint `name` (full: resumable)."""
    from anyskill_cli.progress import Progress
    from anyskill_cli.runs.plots import plot_learning_curves

    metrics_path, plot_path = run_dir / "metrics.jsonl", run_dir / "learning_curves.png"
    stop = {"requested": False}
    previous: dict[int, Any] = {}
    if threading.current_thread() is threading.main_thread():
        def _on_stop(signum, frame):  # first Ctrl-C or `kill`: finish this update, save, exit
            if stop["requested"]:
                raise KeyboardInterrupt
            stop["requested"] = True
            how = "Ctrl-C" if signum == signal.SIGINT else signal.Signals(signum).name
            print(f"\n{stage}: {how} - saving a checkpoint after this update (again to abort)", file=sys.stderr)
        # SIGTERM too: a run started in the background (nohup ... &) ignores SIGINT, and `kill`
        # is how it is stopped.
        previous = {sig: signal.signal(sig, _on_stop) for sig in (signal.SIGINT, signal.SIGTERM)}

    start_update = trainer.counters["update"]
    last: dict[str, float] = {}
    ckpt: Path | None = None
    t0 = time.perf_counter()
    timed_out = False
    if start_update == 0 and s.snapshot_every:  # the untrained policy, for judging snapshots later
        save("policy_000000", False)
    try:
        with Progress(max(s.max_updates - start_update, 0) * trainer.steps_per_update, stage, "steps",
                      enabled=None if s.progress else False, time_limit=60.0 * s.max_minutes or None) as bar:
            while trainer.counters["update"] < s.max_updates and not stop["requested"]:
                # the budget is checked after each update, so that at least one runs (a run resumed
                # with little time left still moves and saves), whatever the set-up cost
                if (s.max_minutes and trainer.counters["update"] > start_update
                        and time.perf_counter() - t0 >= 60.0 * s.max_minutes):
                    timed_out = True
                    break
                last = trainer.update()
                u = trainer.counters["update"]
                if u % s.log_every == 0 or u == s.max_updates:
                    append_metrics(metrics_path, last)
                if u % s.plot_every == 0 or u == s.max_updates:
                    plot_learning_curves(metrics_path, plot_path, panels)
                if u % s.checkpoint_every == 0:
                    ckpt = save("latest", True)
                if s.snapshot_every and u % s.snapshot_every == 0:
                    save(f"policy_{u:06d}", False)
                bar.update(trainer.steps_per_update, note=note(last))
        ckpt = save("latest", True)
        plot_learning_curves(metrics_path, plot_path, panels)
    finally:
        for sig, handler in previous.items():
            if handler is not None:  # None: a handler set outside Python, which cannot be put back
                signal.signal(sig, handler)
    return LoopOutcome(ckpt, last, time.perf_counter() - t0, stop["requested"], timed_out)
