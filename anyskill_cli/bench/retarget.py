"""`anyskill bench retarget`: retarget a whole mocap folder and report source frames per second per core."""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path


def add_arguments(p: argparse.ArgumentParser) -> None:
    default = Path(__file__).resolve().parents[3] / "shared" / "mocap"
    p.add_argument("--input", default=str(default), help="directory of .bvh/.amc clips (default: ../shared/mocap)")
    p.add_argument("--jobs", type=int, default=2, help="worker processes")


def run(args: argparse.Namespace) -> dict:
    from anyskill_cli.errors import AnyskillError
    from anyskill_cli.stages.retarget import RetargetConfig, collect_inputs, read_source
    from anyskill_cli.stages.retarget import run as retarget

    if not Path(args.input).is_dir():
        raise AnyskillError(f"--input {args.input}: not a directory of mocap clips")
    files = collect_inputs([args.input])
    t0 = time.perf_counter()
    src_frames = sum(read_source(f).num_frames for f, _ in files)
    read_s = time.perf_counter() - t0
    rows = []
    for jobs in sorted({1, args.jobs}) if args.jobs > 1 else [1]:
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            res = retarget(RetargetConfig(inputs=[args.input], out=tmp, jobs=jobs), progress=False)
            wall = time.perf_counter() - t0
        rows.append({"jobs": jobs, "wall_s": round(wall, 2), "src_fps": round(src_frames / wall, 1), "src_fps_per_core": round(src_frames / wall / jobs, 1), "failed": len(res.failed)})
    print(f"input {args.input}: {len(files)} clips, {src_frames} source frames (parsing alone {read_s:.1f} s), {os.cpu_count()} cpus")
    print(f"{'jobs':>4s} {'wall s':>8s} {'src frames/s':>13s} {'per core':>9s}")
    for r in rows:
        print(f"{r['jobs']:4d} {r['wall_s']:8.2f} {r['src_fps']:13.1f} {r['src_fps_per_core']:9.1f}")
    if len(rows) > 1:
        print(f"speed-up with {rows[-1]['jobs']} workers: {rows[0]['wall_s'] / rows[-1]['wall_s']:.2f}x")
    return {"bench": "retarget", "clips": len(files), "source_frames": src_frames, "runs": rows,
            "speedup": round(rows[0]["wall_s"] / rows[-1]["wall_s"], 3), "target_wall_s": 60.0}
