"""Session 39: train-llc updates (llc_cpu.toml, the bench library, this machine's precision) with the
gradient penalty on all 256 demo windows of each minibatch and on 64 of them
(`disc_grad_penalty_rows`), alternating update by update in one trainer, so that the machine's load
falls on both alike; then the update's minibatches alone (`_optimise` on one prepared batch, again
alternating), which leaves out the simulator's share of the noise.

    python docs/results/2026-12-25/gp_rows_ab.py [ROUNDS]
"""
import argparse
import dataclasses
import sys
import tempfile

import torch

from alternate import alternate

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
cfg = load_config(TrainLLCConfig, ROOT / "pipelines" / "llc_cpu.toml", dict(motions=motions))
torch.set_num_threads(2)
lib = MotionLibrary.load(motions)
env = make_llc_env(cfg, lib)
tr = Trainer(cfg, env, build_demo_table(lib, float(env.control_dt)))
print("precision", "bf16" if tr.bf16 else "fp32")
alternate({"all 256": (tr, dataclasses.replace(cfg, disc_grad_penalty_rows=0)),
           "64 rows": (tr, dataclasses.replace(cfg, disc_grad_penalty_rows=64))}, rounds)
env.close()
