"""Session 39: train-llc updates (llc_cpu.toml, the bench library, this machine's precision) with the
encoder reading every frame of its window and every third (`enc_frame_stride` 1 and 3): two
trainers in one process, alternating update by update, so that the machine's load falls on both
alike; then each one's minibatches alone (`_optimise` on one prepared batch, again alternating).

    python docs/results/2026-12-25/stride_ab.py [ROUNDS]
"""
import argparse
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
torch.set_num_threads(2)
lib = MotionLibrary.load(motions)
trainers, envs = {}, []
for stride in (1, 3):
    cfg = load_config(TrainLLCConfig, ROOT / "pipelines" / "llc_cpu.toml", dict(motions=motions, enc_frame_stride=stride))
    env = make_llc_env(cfg, lib)
    envs.append(env)
    trainers[f"stride {stride}"] = (Trainer(cfg, env, build_demo_table(lib, float(env.control_dt))), cfg)
alternate(trainers, rounds)
for env in envs:
    env.close()
