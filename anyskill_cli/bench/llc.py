"""`anyskill bench llc`: end-to-end train-llc throughput for pipelines/llc_cpu.toml and llc_paper.toml.

For each config: build the real env and networks, run a few updates, and report control steps
per second with the time share of simulation, inference (acting, latents, rewards, GAE) and each
part of the update (PPO forward, discriminator + encoder forward, backward + Adam, replay push).
The paper config runs at full size but with fewer epochs by default (one update takes minutes on
a CPU otherwise); shares scale accordingly, and per-minibatch costs are reported to extrapolate.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DEFAULT_CLIPS = (
    "cmu_bvh/07_05.bvh",
    "bandai_bvh/dataset-2/dataset-2_wave-right-hand_normal_018.bvh",
    "bandai_bvh/dataset-1/dataset-1_bow_normal_001.bvh",
)


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--motions", help="motion library (default: retarget walk, wave and bow from ../shared/mocap)")
    p.add_argument("--configs", default="cpu,paper", help="comma-separated pipelines/llc_<name>.toml to run")
    p.add_argument("--updates", type=int, default=3, help="updates per config (the first includes warm-up)")
    p.add_argument("--paper-updates", type=int, default=1, help="updates for the paper config")
    p.add_argument("--paper-set", action="append", default=["epochs=1"], metavar="KEY=VALUE",
                   help="overrides for the paper config (default epochs=1)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="overrides for every config")


def _library(args: argparse.Namespace, tmp: str) -> str:
    if args.motions:
        return args.motions
    from anyskill_cli.errors import AnyskillError
    from anyskill_cli.stages.retarget import RetargetConfig
    from anyskill_cli.stages.retarget import run as retarget

    mocap = ROOT.parent / "shared" / "mocap"
    files = [str(mocap / c) for c in DEFAULT_CLIPS if (mocap / c).is_file()]
    if not files:
        raise AnyskillError(f"no default clips under {mocap}; pass --motions DIR")
    out = str(Path(tmp) / "motions")
    retarget(RetargetConfig(inputs=files, out=out), progress=False)
    return out


def bench_config(name: str, motions: str, updates: int, overrides: dict) -> dict:
    import torch

    from anyskill_cli.config import load_config
    from anyskill_cli.llc.config import TrainLLCConfig
    from anyskill_cli.llc.setup import build_demo_table, make_llc_env
    from anyskill_cli.llc.trainer import Trainer
    from anyskill_cli.motion.library import MotionLibrary

    cfg = load_config(TrainLLCConfig, ROOT / "pipelines" / f"llc_{name}.toml", dict(overrides, motions=motions))
    if cfg.threads > 0:
        torch.set_num_threads(cfg.threads)
    lib = MotionLibrary.load(motions)
    t0 = time.perf_counter()
    env = make_llc_env(cfg, lib)
    table = build_demo_table(lib, float(env.control_dt))
    trainer = Trainer(cfg, env, table)
    setup = time.perf_counter() - t0
    walls = []
    try:
        for _ in range(updates):
            m = trainer.update()
            walls.append(m["time/update_s"])
    finally:
        env.close()
    totals = dict(trainer.timer.totals)
    wall = sum(walls)
    steps = cfg.horizon * cfg.num_envs * updates
    mb = max(1, (cfg.horizon * cfg.num_envs) // min(cfg.minibatch, cfg.horizon * cfg.num_envs)) * cfg.epochs
    shares = {k: v / wall for k, v in sorted(totals.items())}
    shares["other"] = max(0.0, 1.0 - sum(shares.values()))
    return {
        "config": name, "num_envs": cfg.num_envs, "horizon": cfg.horizon, "epochs": cfg.epochs,
        "minibatches_per_update": mb, "updates": updates, "setup_s": round(setup, 2),
        "wall_s": round(wall, 2), "steps_per_s": round(steps / wall, 1),
        "steps_per_s_after_first": round(cfg.horizon * cfg.num_envs * (updates - 1) / sum(walls[1:]), 1) if updates > 1 else None,
        "sim_steps_per_s": round(steps / totals.get("simulation", float("nan")), 1),
        "s_per_minibatch": round((totals.get("update/ppo_forward", 0) + totals.get("update/disc_encoder_forward", 0)
                                  + totals.get("update/backward_step", 0)) / (mb * updates), 4),
        "share": {k: round(v, 3) for k, v in shares.items()},
    }


def run(args: argparse.Namespace) -> dict:
    import os

    from anyskill_cli.config import parse_set

    common = parse_set(args.set)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        motions = _library(args, tmp)
        for name in [c.strip() for c in args.configs.split(",") if c.strip()]:
            over = dict(common)
            updates = args.updates
            if name == "paper":
                over.update(parse_set(args.paper_set))
                updates = args.paper_updates
            rows.append(bench_config(name, motions, updates, over))
    print(f"train-llc throughput on {os.cpu_count()} cpus (control steps/s; time shares of the update wall time)")
    print(f"{'config':8s} {'envs':>5s} {'upd':>4s} {'steps/s':>8s} {'sim/s':>8s} {'s/minib':>8s}  shares")
    for r in rows:
        sh = " ".join(f"{k.replace('update/', '')}={v:.2f}" for k, v in r["share"].items())
        print(f"{r['config']:8s} {r['num_envs']:5d} {r['updates']:4d} {r['steps_per_s']:8.1f} "
              f"{r['sim_steps_per_s']:8.1f} {r['s_per_minibatch']:8.3f}  {sh}")
    return {"llc": rows}
