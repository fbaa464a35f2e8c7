"""`anyskill bench llc`: end-to-end train-llc throughput for pipelines/llc_cpu.toml and llc_paper.toml.

For each config: build the real env and networks, run a few updates, and report control steps
per second with the time share of simulation, inference (acting, latents, rewards, GAE) and each
part of the update (PPO forward, discriminator + encoder forward, backward + Adam, replay push).
The paper config runs at full size but with fewer epochs by default (one update takes minutes on
a CPU otherwise); shares scale accordingly, and per-minibatch costs are reported to extrapolate.
It also counts the floating-point work of one update's minibatches and sets their rate against
this machine's matrix products at the update's shapes: near 1, only fewer operations per sample
(which changes what is learned) can make the update faster.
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
    p.add_argument("--compare", metavar="REV", help="also run the code of git revision REV (its own pipelines/"
                   "llc_<name>.toml) side by side, alternating, and print new / old throughput ratios")
    p.add_argument("--rounds", type=int, default=2, help="with --compare: old/new alternations (the median counts)")
    p.add_argument("--new-set", action="append", default=[], metavar="KEY=VALUE",
                   help="with --compare: overrides for this code's side only (a setting against the same code "
                        "without it: --compare HEAD --new-set KEY=VALUE)")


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
    from anyskill_cli.memory import keep_freed_memory
    from anyskill_cli.motion.library import MotionLibrary

    keep_freed_memory()  # as the CLI does (for --compare, in the new code's process only)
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
        totals = dict(trainer.timer.totals)  # before the counted update, which is not timed
        env_only = env_only_rate(env, cfg.horizon)
        learn_flops = update_flops(trainer)
    finally:
        env.close()
    wall = sum(walls)
    steps = cfg.horizon * cfg.num_envs * updates
    mb = max(1, (cfg.horizon * cfg.num_envs) // min(cfg.minibatch, cfg.horizon * cfg.num_envs)) * cfg.epochs
    shares = {k: v / wall for k, v in sorted(totals.items())}
    shares["other"] = max(0.0, 1.0 - sum(shares.values()))
    learn_s = sum(totals.get(k, 0.0) for k in ("update/ppo_forward", "update/disc_encoder_forward", "update/backward_step"))
    learn_rate = learn_flops * updates / learn_s / 1e9 if learn_s > 0 else float("nan")
    matmul = matmul_rate()
    return {
        "config": name, "num_envs": cfg.num_envs, "horizon": cfg.horizon, "epochs": cfg.epochs,
        "precision": "bf16" if trainer.bf16 else "fp32",
        "minibatches_per_update": mb, "updates": updates, "setup_s": round(setup, 2),
        "wall_s": round(wall, 2), "steps_per_s": round(steps / wall, 1),
        "steps_per_s_after_first": round(cfg.horizon * cfg.num_envs * (updates - 1) / sum(walls[1:]), 1) if updates > 1 else None,
        "sim_steps_per_s": round(steps / totals.get("simulation", float("nan")), 1),
        "env_only_steps_per_s": round(env_only, 1),
        "s_per_minibatch": round((totals.get("update/ppo_forward", 0) + totals.get("update/disc_encoder_forward", 0)
                                  + totals.get("update/backward_step", 0)) / (mb * updates), 4),
        "share": {k: round(v, 3) for k, v in shares.items()},
        "update_gflop": round(learn_flops / 1e9, 2),
        "update_gflop_per_s": round(learn_rate, 1),
        "matmul_gflop_per_s": round(matmul, 1),
        "update_over_matmul": round(learn_rate / matmul, 2),
    }


def update_flops(trainer) -> float:
    """Floating-point operations of one update's epochs of minibatches (forward, backward and the
    gradient penalty's second-order terms; matrix products, which torch's counter sees): one more
    update, untimed, with the rollout outside the count."""
    from torch.utils._python_dispatch import TorchDispatchMode
    from torch.utils.flop_counter import flop_registry

    class Count(TorchDispatchMode):  # torch's FlopCounterMode, less its module hooks (which the
        total = 0.0                  # gradient penalty's autograd.grad does not support)

        def __torch_dispatch__(self, func, types, args=(), kwargs=None):
            kwargs = kwargs or {}
            out = func(*args, **kwargs)
            formula = flop_registry.get(func._overloadpacket)
            if formula is not None:
                self.total += formula(*args, **kwargs, out_val=out)
            return out

    ro, metrics = trainer.rollout()
    batch = trainer._prepare(ro, metrics)
    with Count() as counter:
        trainer._optimise(batch)
    return float(counter.total)


def matmul_rate(seconds: float = 1.0) -> float:
    """This machine's float32 matrix-product rate (GFLOP/s) at the update's shapes (a minibatch of
    512 through a 1,282 x 512 layer, its transposes for the gradients), on the threads in use: the
    ceiling for an update made of such products."""
    import torch

    x, w, g = torch.randn(512, 1282), torch.randn(1282, 512), torch.randn(512, 512)
    ops = [(x, w), (g, w.T), (x.T, g)]
    flops, t0 = 0.0, time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        for a, b in ops:
            torch.mm(a, b)
            flops += 2.0 * a.shape[0] * a.shape[1] * b.shape[1]
    return flops / (time.perf_counter() - t0) / 1e9


def env_only_rate(env, steps: int) -> float:
    """Control steps/s of the same envs stepped with a trivial policy (the rest pose): the physics
    and observation limit that end-to-end training approaches."""
    import numpy as np

    from anyskill_cli.humanoid import spec

    act = np.tile(spec.pose_action(np.zeros(env.num_actions)), (env.num_envs, 1))
    env.step(act)
    t0 = time.perf_counter()
    for _ in range(steps):
        env.step(act)
    return steps * env.num_envs / (time.perf_counter() - t0)


def _worktree(rev: str, tmp: str) -> str:
    """A checkout of `rev` (any git revision) in tmp, for --compare."""
    import subprocess

    from anyskill_cli.errors import AnyskillError

    tree = str(Path(tmp) / "old")
    done = subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", tree, rev],
                          capture_output=True, text=True)
    if done.returncode != 0:
        raise AnyskillError(f"--compare {rev}: git cannot check it out ({done.stderr.strip().splitlines()[-1:]}); "
                            "pass a commit of this repository")
    return tree


def _bench_in(tree: str, name: str, motions: str, updates: int, overrides: dict) -> dict:
    """bench_config of the code in `tree`, in a fresh interpreter (that tree's modules only)."""
    import json
    import subprocess
    import sys

    from anyskill_cli.errors import AnyskillError

    code = ("import json, sys; sys.path.insert(0, sys.argv[1]); from anyskill_cli.bench.llc import bench_config; "
            "print('@@' + json.dumps(bench_config(sys.argv[2], sys.argv[3], int(sys.argv[4]), json.loads(sys.argv[5]))))")
    done = subprocess.run([sys.executable, "-c", code, tree, name, motions, str(updates), json.dumps(overrides)],
                          capture_output=True, text=True, cwd=tree)
    lines = [ln for ln in done.stdout.splitlines() if ln.startswith("@@")]
    if done.returncode != 0 or not lines:
        raise AnyskillError(f"bench llc in {tree} failed: {(done.stderr.strip().splitlines() or ['no output'])[-1]}")
    return json.loads(lines[-1][2:])


def compare(args: argparse.Namespace, motions: str, tmp: str, names: list[str], common: dict) -> list[dict]:
    """Old (REV) and new code alternately, `rounds` times per config; median steps/s of each. The
    new side also takes `--new-set`."""
    import statistics

    from anyskill_cli.config import parse_set

    old_tree = _worktree(args.compare, tmp)
    out = []
    try:
        for name in names:
            over = dict(common, **(parse_paper(args) if name == "paper" else {}))
            new_over = dict(over, **parse_set(args.new_set))
            updates = args.paper_updates if name == "paper" else args.updates
            runs: dict[str, list[dict]] = {"old": [], "new": []}
            for _ in range(max(1, args.rounds)):
                runs["old"].append(_bench_in(old_tree, name, motions, updates, over))
                runs["new"].append(_bench_in(str(ROOT), name, motions, updates, new_over))
            med = {k: statistics.median(r["steps_per_s_after_first"] or r["steps_per_s"] for r in v) for k, v in runs.items()}
            env_only = statistics.median(r.get("env_only_steps_per_s") or float("nan") for r in runs["new"])
            out.append({"config": name, "rev": args.compare, "old_steps_per_s": med["old"], "new_steps_per_s": med["new"],
                        "ratio": med["new"] / med["old"], "env_only_steps_per_s": env_only,
                        "new_over_env_only": med["new"] / env_only, "runs": runs})
    finally:
        import subprocess

        subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", old_tree], capture_output=True)
    return out


def parse_paper(args: argparse.Namespace) -> dict:
    from anyskill_cli.config import parse_set

    return parse_set(args.paper_set)


def run(args: argparse.Namespace) -> dict:
    import os

    from anyskill_cli.config import parse_set

    common = parse_set(args.set)
    if args.new_set and not args.compare:
        from anyskill_cli.errors import AnyskillError

        raise AnyskillError("--new-set applies to this code's side of --compare REV; add --compare (HEAD: the same "
                            "code without the setting) or use --set")
    rows = []
    names = [c.strip() for c in args.configs.split(",") if c.strip()]
    with tempfile.TemporaryDirectory() as tmp:
        motions = _library(args, tmp)
        if args.compare:
            result = compare(args, str(Path(motions).resolve()), tmp, names, common)
            extra = f", this code with {' '.join(args.new_set)}" if args.new_set else ""
            print(f"train-llc throughput, this code against {args.compare}, {args.rounds} alternations each "
                  f"(median control steps/s after the first update; {os.cpu_count()} cpus{extra})")
            print(f"{'config':8s} {'old':>8s} {'new':>8s} {'new/old':>8s} {'env-only':>9s} {'new/env':>8s}")
            for r in result:
                print(f"{r['config']:8s} {r['old_steps_per_s']:8.1f} {r['new_steps_per_s']:8.1f} {r['ratio']:8.2f} "
                      f"{r['env_only_steps_per_s']:9.1f} {r['new_over_env_only']:8.2f}")
            return {"llc_compare": result}
        for name in names:
            over = dict(common)
            updates = args.updates
            if name == "paper":
                over.update(parse_set(args.paper_set))
                updates = args.paper_updates
            rows.append(bench_config(name, motions, updates, over))
    print(f"train-llc throughput on {os.cpu_count()} cpus (control steps/s; time shares of the update wall time)")
    print(f"{'config':8s} {'envs':>5s} {'upd':>4s} {'prec':>5s} {'steps/s':>8s} {'sim/s':>8s} {'s/minib':>8s}  shares")
    for r in rows:
        sh = " ".join(f"{k.replace('update/', '')}={v:.2f}" for k, v in r["share"].items())
        print(f"{r['config']:8s} {r['num_envs']:5d} {r['updates']:4d} {r['precision']:>5s} {r['steps_per_s']:8.1f} "
              f"{r['sim_steps_per_s']:8.1f} {r['s_per_minibatch']:8.3f}  {sh}")
    print("the update's minibatches: GFLOP per update, GFLOP/s, and that rate against this machine's fp32 matrix products")
    for r in rows:
        print(f"{r['config']:8s} {r['update_gflop']:8.1f} GFLOP {r['update_gflop_per_s']:8.1f} GFLOP/s "
              f"{r['matmul_gflop_per_s']:8.1f} GFLOP/s in products alone: {r['update_over_matmul']:.2f}")
    return {"llc": rows}
