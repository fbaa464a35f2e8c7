"""train-hlc throughput, side by side in one run: where the time of a high-level step goes.

1. frames rendered per second at the scorer's size (batched renderer, training camera);
2. scorer images per second, fp32 and bf16 autocast, for each scorer given (`--scorers`; OpenCLIP
   ViT-B-32 with random weights costs what the real one costs);
3. end-to-end train-hlc control steps per second at N = 8, 32, 128 envs, rendering once per
   high-level step and after every low-level step (`--e2e-scorer`), with the controller of `--llc`
   (default: an untrained one with pipelines/llc_cpu.toml's network sizes, which costs the same).
These rates are the baseline the state projection must beat.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--scorers", default="openclip-random:ViT-B-32,humanoid-clip:default",
                   help="comma-separated scorers for the image-rate table (missing ones are reported and skipped)")
    p.add_argument("--e2e-scorer", default="humanoid-clip:default",
                   help="scorer for the end-to-end rows (falls back to openclip-random:anyskill-tiny when missing)")
    p.add_argument("--llc", default="", help="train-llc run for the end-to-end rows (default: an untrained llc_cpu-sized one)")
    p.add_argument("--envs", default="8,32,128", help="env counts for the end-to-end rows")
    p.add_argument("--updates", type=int, default=2, help="PPO updates per end-to-end row (the first is not timed)")
    p.add_argument("--images", type=int, default=64, help="images per scorer measurement")


def _untrained_llc(tmp: Path) -> str:
    """A train-llc checkpoint with llc_cpu.toml's network sizes and no training (it costs what a trained one does)."""
    import dataclasses

    import torch

    from anyskill_cli.config import load_config
    from anyskill_cli.envs import EnvConfig, make_env
    from anyskill_cli.llc.buffers import DemoTable
    from anyskill_cli.llc.config import TrainLLCConfig
    from anyskill_cli.llc.trainer import Trainer
    from anyskill_cli.stages.train_llc import save_checkpoint

    root = Path(__file__).resolve().parents[2]
    cfg = load_config(TrainLLCConfig, root / "pipelines" / "llc_cpu.toml", {"num_envs": 2, "env.num_threads": 1})
    env = make_env(EnvConfig(num_envs=2, num_threads=1, init_ref_prob=0.0, init_fall_prob=0.0))
    table = DemoTable([torch.zeros(90, env.amp_dim)], torch.ones(1), ["none"])
    trainer = Trainer(dataclasses.replace(cfg, demo_buffer_size=64, replay_buffer_size=64), env, table)
    save_checkpoint(trainer, tmp / "llc")
    env.close()
    return str(tmp / "llc")


def _scorer_rates(name: str, n: int, frames) -> dict | None:
    from anyskill_cli.errors import AnyskillError
    from anyskill_cli.reward.base import load_scorer

    try:
        s = load_scorer(name)
    except AnyskillError as exc:
        print(f"  {name}: skipped ({exc})")
        return None
    out = {"scorer": name, "image_size": s.image_size}
    imgs = frames(s.image_size, n)
    for prec in ("fp32", "bf16"):
        if hasattr(s, "precision"):
            s.precision = prec
        elif prec == "bf16":
            continue
        s.encode_images(imgs[:4])
        t0 = time.perf_counter()
        s.encode_images(imgs)
        out[prec] = round(n / (time.perf_counter() - t0), 1)
    return out


def _bundled_library(tmp: Path) -> str:
    from anyskill_cli.stages.retarget import RetargetConfig, run

    root = Path(__file__).resolve().parents[2]
    run(RetargetConfig(inputs=[str(root / "motions" / "default")], out=str(tmp / "motions")), progress=False)
    return str(tmp / "motions")


def _e2e(llc: str, scorer: str, n: int, every: bool, updates: int, tmp: Path, motions: str) -> float:
    from anyskill_cli.hlc.config import TrainHLCConfig
    from anyskill_cli.stages.train_hlc import run

    cfg = TrainHLCConfig(llc=llc, texts=["raise both arms above the head"], reward_model=scorer, num_envs=n, motions=motions,
                         horizon=4, epochs=2, minibatch=max(8, n), max_updates=updates, play=False, progress=False,
                         render_every_llc_step=every, out=str(tmp / f"hlc_{n}_{int(every)}"), physics_threads=0,
                         latent_bank=16, actor_hidden=[1024, 512], critic_hidden=[1024, 512], checkpoint_every=1000)
    res = run(cfg, argv=["bench"])
    import json

    rows = [json.loads(x) for x in (res.run_dir / "metrics.jsonl").read_text().splitlines()]
    timed = rows[1:] or rows
    return sum(cfg.horizon * n * cfg.llc_steps for _ in timed) / sum(r["time/update_s"] for r in timed)


def run(args: argparse.Namespace) -> dict:
    import os

    import numpy as np

    from anyskill_cli.render.gl import ensure_backend

    backend = ensure_backend()
    from anyskill_cli.render.batch import BatchRenderer
    from anyskill_cli.render.camera import Camera

    from anyskill_cli.bench.render import measure, poses

    def frames(size: int, n: int) -> np.ndarray:
        with BatchRenderer(size, size) as r:
            return r.render(poses(n), Camera.hlc())

    print(f"train-hlc throughput ({backend}, {os.cpu_count()} cpus; load average {os.getloadavg()[0]:.1f})")
    render = {size: round(measure(size, args.images, 1, False), 1) for size in (224, 128, 64)}
    print("  render frames/s: " + ", ".join(f"{k} px {v}" for k, v in render.items()))
    scorers = [r for r in (_scorer_rates(s.strip(), args.images, frames) for s in args.scorers.split(",") if s.strip()) if r]
    for r in scorers:
        print(f"  scorer {r['scorer']:36s} {r['image_size']:4d} px  fp32 {r.get('fp32', float('nan')):7.1f} img/s  "
              f"bf16 {r.get('bf16', float('nan')):7.1f} img/s")
    e2e = []
    with tempfile.TemporaryDirectory() as tmp:
        llc = args.llc or _untrained_llc(Path(tmp))
        motions = _bundled_library(Path(tmp))
        from anyskill_cli.errors import AnyskillError
        from anyskill_cli.reward.base import load_scorer

        scorer = args.e2e_scorer
        try:
            load_scorer(scorer)
        except AnyskillError:
            scorer = "openclip-random:anyskill-tiny"
        for n in [int(x) for x in args.envs.split(",") if x.strip()]:
            for every in (False, True):
                rate = _e2e(llc, scorer, n, every, args.updates, Path(tmp), motions)
                e2e.append({"envs": n, "render_every_llc_step": every, "control_steps_per_s": round(rate, 1)})
                print(f"  end to end ({scorer}) N={n:4d} render {'every LLC step ' if every else 'per HLC step   '}"
                      f"{rate:8.1f} control steps/s")
    return {"hlc": {"render_fps": render, "scorers": scorers, "e2e_scorer": scorer, "end_to_end": e2e}}
