"""Session 37: whole train-llc updates (llc_cpu.toml, bench library) with one bf16 cast of each weight
per minibatch ("cached", the code now) or a cast per pass ("plain"), alternating 8 times each.

    python docs/results/2026-12-24/cast_ab.py
"""
import argparse
import contextlib
import statistics
import tempfile
import time

import torch

from anyskill_cli.bench.llc import _library, ROOT
from anyskill_cli.config import load_config
from anyskill_cli.llc.config import TrainLLCConfig
from anyskill_cli.llc.setup import build_demo_table, make_llc_env
from anyskill_cli.llc.trainer import Trainer
from anyskill_cli.motion.library import MotionLibrary
tmp = tempfile.mkdtemp()
motions = _library(argparse.Namespace(motions=None), tmp)
cfg = load_config(TrainLLCConfig, ROOT / "pipelines" / "llc_cpu.toml", dict(motions=motions))
torch.set_num_threads(2)
lib = MotionLibrary.load(motions); env = make_llc_env(cfg, lib)
tr = Trainer(cfg, env, build_demo_table(lib, float(env.control_dt)))
tr.update(); tr.update()
T = {"cached": [], "plain": []}
for i in range(16):
    mode = "cached" if i % 2 else "plain"
    if mode == "plain": tr._one_cast = contextlib.nullcontext
    else: tr.__dict__.pop("_one_cast", None)
    t0 = time.perf_counter(); tr.update(); T[mode].append(time.perf_counter() - t0)
print({k: round(statistics.median(v), 4) for k, v in T.items()}, "ratio", statistics.median(T["plain"]) / statistics.median(T["cached"]))
