"""train-hlc with render + scorer against train-hlc with a state projection, in one run.

The same train-hlc configuration (controller, envs, PPO sizes, text) is trained twice per env
count: once rendering every frame and scoring it with `--scorer`, once with a projection of that
scorer (`--projection RUN`, default: an untrained one with finetune-projection's default network,
which costs what a trained one costs). Printed: end-to-end control steps per second of each and
their ratio, for rewards once per high-level step and after every low-level step (the paper
reports about 10.4x for the published cadence on a GPU).
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--scorer", default="humanoid-clip:default",
                   help="image scorer of the render rows (falls back to openclip-random:anyskill-tiny when missing)")
    p.add_argument("--projection", default="", help="finetune-projection run of that scorer (default: an untrained one)")
    p.add_argument("--llc", default="", help="train-llc run (default: an untrained llc_cpu-sized one)")
    p.add_argument("--envs", default="8,32", help="env counts")
    p.add_argument("--updates", type=int, default=3, help="PPO updates per row (the first is not timed)")


def untrained_projection(scorer_name: str, out: Path) -> str:
    """A projection checkpoint of `scorer_name` with the default input and layers, not trained."""
    from anyskill_cli.projection.inputs import ARCHS, DEFAULT_ARCH
    from anyskill_cli.projection.model import ProjectionNet
    from anyskill_cli.render.camera import Camera
    from anyskill_cli.reward.base import load_scorer, scorer_record
    from anyskill_cli.runs import checkpoint
    from anyskill_cli.stages.finetune_projection import DEFAULT_HIDDEN

    s = load_scorer(scorer_name)
    net = ProjectionNet({"input": DEFAULT_ARCH, "in_dim": ARCHS[DEFAULT_ARCH], "hidden": DEFAULT_HIDDEN[DEFAULT_ARCH],
                         "out_dim": int(s.feature_dim)})
    cam = Camera.hlc()
    meta = {"kind": "projection", "arch": net.arch, "camera": {"kind": "hlc", "eye": list(cam.eye), "fovy": cam.fovy},
            "scorer": scorer_record(s), "note": "untrained (bench)"}
    checkpoint.save(out / "checkpoints" / "latest", {"networks": {"projection": net.state_dict()}}, meta, "projection")
    return str(out)


def run(args: argparse.Namespace) -> dict:
    import os

    from anyskill_cli.render.gl import ensure_backend

    ensure_backend()  # before anything imports MuJoCo
    from anyskill_cli.bench.hlc import _bundled_library, _e2e, _untrained_llc
    from anyskill_cli.errors import AnyskillError
    from anyskill_cli.reward.base import load_scorer

    print(f"train-hlc: render + scorer against a state projection ({os.cpu_count()} cpus; load average "
          f"{os.getloadavg()[0]:.1f})")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        t = Path(tmp)
        scorer = args.scorer
        try:
            load_scorer(scorer)
        except AnyskillError:
            scorer = "openclip-random:anyskill-tiny"
        proj = args.projection or untrained_projection(scorer, t / "projection")
        llc = args.llc or _untrained_llc(t)
        motions = _bundled_library(t)
        for n in [int(x) for x in args.envs.split(",") if x.strip()]:
            for every in (False, True):
                render = _e2e(llc, scorer, n, every, args.updates, t / "render", motions)
                projected = _e2e(llc, f"projection:{proj}", n, every, args.updates, t / "projection_runs", motions)
                rows.append({"envs": n, "render_every_llc_step": every, "render_steps_per_s": round(render, 1),
                             "projection_steps_per_s": round(projected, 1), "ratio": round(projected / render, 2)})
                print(f"  N={n:4d} reward {'every LLC step' if every else 'per HLC step  '}  render + {scorer} "
                      f"{render:8.1f}  projection {projected:8.1f} control steps/s  ratio {projected / render:5.2f}x")
    return {"projection": {"scorer": scorer, "projection": args.projection or "untrained", "rows": rows}}
