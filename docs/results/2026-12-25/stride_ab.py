"""Session 39: train-llc updates (llc_cpu.toml, the bench library, this machine's precision) with the
encoder reading every frame of its window and every third (`enc_frame_stride` 1 and 3): two
trainers in one process, alternating update by update, so that the machine's load falls on both
alike; then each one's minibatches alone (`_optimise` on one prepared batch, again alternating).

    python docs/results/2026-12-25/stride_ab.py [ROUNDS]
"""
import argparse
import statistics
import sys
import tempfile
import time

import torch

from anyskill_cli.bench.llc import ROOT, _library
from anyskill_cli.config import load_config
from anyskill_cli.llc.config import TrainLLCConfig
from anyskill_cli.llc.setup import build_demo_table, make_llc_env
from anyskill_cli.llc.trainer import Trainer
from anyskill_cli.memory import keep_freed_memory
from anyskill_cli.motion.library import MotionLibrary

rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 10
keep_freed_memory()
motions = _library(argparse.Namespace(motions=None), tempfile.mkdtemp())
torch.set_num_threads(2)
lib = MotionLibrary.load(motions)
trainers, envs = {}, []
for stride in (1, 3):
    cfg = load_config(TrainLLCConfig, ROOT / "pipelines" / "llc_cpu.toml", dict(motions=motions, enc_frame_stride=stride))
    env = make_llc_env(cfg, lib)
    envs.append(env)
    trainers[f"stride {stride}"] = Trainer(cfg, env, build_demo_table(lib, float(env.control_dt)))
for tr in trainers.values():
    tr.update()  # warm-up
whole: dict[str, list[float]] = {m: [] for m in trainers}
for _ in range(rounds):
    for name, tr in trainers.items():
        whole[name].append(tr.update()["time/update_s"])
batches = {}
for name, tr in trainers.items():
    ro, metrics = tr.rollout()
    with tr._one_cast():
        batches[name] = tr._prepare(ro, metrics)
mini: dict[str, list[float]] = {m: [] for m in trainers}
for _ in range(rounds):
    for name, tr in trainers.items():
        t0 = time.perf_counter()
        tr._optimise(batches[name])
        mini[name].append(time.perf_counter() - t0)
for env in envs:
    env.close()
a, b = "stride 1", "stride 3"
for label, times in (("whole update", whole), ("minibatches", mini)):
    ratios = [x / y for x, y in zip(times[a], times[b])]
    print(f"{label}: median {statistics.median(times[a]):.3f} s -> {statistics.median(times[b]):.3f} s, "
          f"{statistics.median(times[a]) / statistics.median(times[b]):.2f}x; pairs {min(ratios):.2f}-{max(ratios):.2f}")
