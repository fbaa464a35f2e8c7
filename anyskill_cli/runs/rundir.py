"""The run directory: where a training stage keeps everything needed to read or continue a run.

    RUN/config.json        the resolved config          RUN/metrics.jsonl      one line per update
    RUN/command.txt        every command line used      RUN/learning_curves.png refreshed while training
    RUN/version.json       code version, seed, library versions
    RUN/checkpoints/       latest.pt|json (resumable) and snapshots

`plan` decides the folder and refuses, before any work starts, what would mix or lose runs: an
`--out` that is a file, or a folder that already holds a run, unless it is the run being resumed
or `overwrite` was asked for. `create` makes it once the stage has set up without error, so a
failed start leaves nothing behind.
"""

from __future__ import annotations

import json
import math
import shlex
import shutil
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

from anyskill_cli.errors import AnyskillError

RUN_MARKERS = ("config.json", "metrics.jsonl", "checkpoints")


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


def holds_run(path: Path) -> bool:
    return path.is_dir() and any((path / m).exists() for m in RUN_MARKERS)


def plan(out: str, resume_dir: Path | None, overwrite: bool, default_root: str) -> Path:
    """The run directory to write (not created yet): `out`, else the resumed run's, else
    `default_root/<time>`. One-line errors for an `out` that is a file or that holds another run."""
    if out:
        run_dir = Path(out)
    elif resume_dir is not None:
        run_dir = resume_dir
    else:
        run_dir = Path(default_root) / time.strftime("%Y%m%d-%H%M%S")
    if run_dir.exists() and not run_dir.is_dir():
        raise AnyskillError(f"--out {run_dir}: is an existing file, not a folder; pass a new folder for the run")
    resuming_here = resume_dir is not None and run_dir.resolve() == resume_dir.resolve()
    if holds_run(run_dir) and not resuming_here and not overwrite:
        raise AnyskillError(f"--out {run_dir}: already holds a run; continue it with --resume {run_dir}, replace it "
                            "with --overwrite, or pass another --out")
    return run_dir


def create(run_dir: Path, overwrite: bool, resuming_here: bool) -> None:
    """Make the folder; with `overwrite` (and not resuming into it) the old run is removed first."""
    if overwrite and not resuming_here and holds_run(run_dir):
        shutil.rmtree(run_dir)
    run_dir.mkdir(parents=True, exist_ok=True)


def write_run_files(run_dir: Path, config: dict[str, Any], argv: list[str] | None, seed: int) -> None:
    """config.json (this session's resolved config), command.txt (appended) and version.json."""
    import numpy as np
    import torch

    (run_dir / "config.json").write_text(json.dumps(config, indent=2))
    with (run_dir / "command.txt").open("a") as f:
        f.write(shlex.join(argv if argv is not None else sys.argv) + "\n")
    info = {"code_version": code_version(), "seed": seed, "torch": torch.__version__,
            "numpy": np.__version__, "python": sys.version.split()[0], "started": time.strftime("%Y-%m-%d %H:%M:%S")}
    (run_dir / "version.json").write_text(json.dumps(info, indent=2))


def jsonable(v: Any) -> Any:
    """NaN and infinities become null (JSON has neither)."""
    return v if not isinstance(v, float) or math.isfinite(v) else None


def append_metrics(path: Path, row: dict[str, Any]) -> None:
    with path.open("a") as f:
        f.write(json.dumps({k: jsonable(v) for k, v in row.items()}) + "\n")
