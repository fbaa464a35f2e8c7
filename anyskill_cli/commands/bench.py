"""`anyskill bench <name>`: benchmarks (not tests). Each prints a table and ends with one JSON line."""

from __future__ import annotations

import argparse
import importlib
import inspect
import json

BENCHES = {
    "retarget": "retarget the whole mocap set; source frames per second per core",
    "sim": "raw physics vs full environment step, threads, PyBullet beside MuJoCo",
    "llc": "end-to-end train-llc throughput and time shares",
    "render": "batched offscreen rendering, frames per second at 224 x 224",
    "hlc": "train-hlc: render and scorer rates, end-to-end control steps per second",
    "projection": "train-hlc with render + scorer against a state projection: control steps per second, ratio",
}


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser("bench", help="run a benchmark: " + ", ".join(BENCHES),
                       description="Benchmarks, separate from the tests: each prints a table and ends with one JSON "
                       "line of its figures. " + "; ".join(f"{k}: {v}" for k, v in BENCHES.items()) + ".")
    s = p.add_subparsers(dest="bench_name", metavar="NAME", required=True)
    for name, help_ in BENCHES.items():
        try:
            module = importlib.import_module(f"anyskill_cli.bench.{name}")
        except ModuleNotFoundError as exc:
            if exc.name == f"anyskill_cli.bench.{name}":
                continue
            raise
        # The module's docstring says what is measured and against which targets.
        b = s.add_parser(name, help=help_, description=inspect.cleandoc(module.__doc__ or help_),
                         formatter_class=argparse.RawDescriptionHelpFormatter)
        module.add_arguments(b)
        b.set_defaults(func=lambda a, m=module: _run(m, a))
    return p


def _run(module, args: argparse.Namespace) -> int:
    figures = module.run(args)
    print(json.dumps(figures))
    return 0
