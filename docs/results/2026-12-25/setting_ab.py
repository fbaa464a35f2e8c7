"""Session 41: train-llc updates (llc_cpu.toml, the bench library, this machine's precision) under two
values of one setting, two trainers in one process alternating update by update (alternate.py), so
the machine's load falls on both alike; then each one's minibatches alone (session 39's
stride_ab.py was `setting_ab.py enc_frame_stride=1 enc_frame_stride=3`).

    python docs/results/2026-12-25/setting_ab.py KEY=OLD KEY=NEW [ROUNDS]
    e.g. python docs/results/2026-12-25/setting_ab.py disc_frame_stride=1 disc_frame_stride=2 10
"""
import argparse
import sys
import tempfile

import torch

from alternate import alternate

from anyskill_cli.bench.llc import ROOT, _library
from anyskill_cli.config import load_config, parse_set
from anyskill_cli.llc.config import TrainLLCConfig
from anyskill_cli.llc.setup import build_demo_table, make_llc_env
from anyskill_cli.llc.trainer import Trainer
from anyskill_cli.memory import keep_freed_memory
from anyskill_cli.motion.library import MotionLibrary

old, new = sys.argv[1], sys.argv[2]
rounds = int(sys.argv[3]) if len(sys.argv) > 3 else 10
keep_freed_memory()
motions = _library(argparse.Namespace(motions=None), tempfile.mkdtemp())
torch.set_num_threads(2)
lib = MotionLibrary.load(motions)
trainers, envs = {}, []
for setting in (old, new):
    cfg = load_config(TrainLLCConfig, ROOT / "pipelines" / "llc_cpu.toml", dict(parse_set([setting]), motions=motions))
    env = make_llc_env(cfg, lib)
    envs.append(env)
    trainers[setting] = (Trainer(cfg, env, build_demo_table(lib, float(env.control_dt))), cfg)
alternate(trainers, rounds)
for env in envs:
    env.close()
