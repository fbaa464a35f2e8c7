"""Session 37: the envs of llc_cpu.toml (bench library, 64 envs, two MuJoCo threads) stepped alone
and with torch products between the steps: the steps' own rate drops when torch's OpenMP workers
spin. `GOMP_SPINCOUNT=0 python docs/results/2026-12-24/sim_contention_probe.py` for the comparison.
"""
import argparse
import tempfile
import time

import numpy as np
import torch

from anyskill_cli.bench.llc import ROOT, _library
from anyskill_cli.config import load_config
from anyskill_cli.humanoid import spec
from anyskill_cli.llc.config import TrainLLCConfig
from anyskill_cli.llc.setup import make_llc_env
from anyskill_cli.motion.library import MotionLibrary

motions = _library(argparse.Namespace(motions=None), tempfile.mkdtemp())
cfg = load_config(TrainLLCConfig, ROOT / "pipelines" / "llc_cpu.toml", dict(motions=motions))
torch.set_num_threads(2)
env = make_llc_env(cfg, MotionLibrary.load(motions))
env.reset()
rest = np.tile(spec.pose_action(np.zeros(env.num_actions)), (env.num_envs, 1))
rng = np.random.default_rng(0)
x, w = torch.randn(512, 1282), torch.randn(1282, 512)


def run(label, actions, between=None, steps=96):
    t_sim = 0.0
    for _ in range(steps):
        a = actions()
        if between:
            between()
        t1 = time.perf_counter()
        env.step(a)
        t_sim += time.perf_counter() - t1
    print(f"{label:32s} steps/s of the steps alone {steps * env.num_envs / t_sim:8.0f}")


for _ in range(2):
    run("rest pose", lambda: rest)
    run("random actions", lambda: rng.uniform(-1, 1, rest.shape))
    run("rest pose, torch products between", lambda: rest, lambda: [torch.mm(x, w) for _ in range(3)])
