"""Session 20 probe (docs/results/2026-12-22): is the walk fit short of data or of capacity? Runs
train-llc's teacher fit for one round (the teacher acting) with its arguments, and fits the actor on
the labels of three envs in four, measuring the action MSE every 500 steps on the training rows and on
the held-out envs' rows, the walk's and the idle's apart. Then train-llc goes on as usual.
With SAVE set (a path), the round's data are also saved there (obs normalised, clips, window ends,
labels) for `fit_variants.py`.
With TABLE set (a walk table written by `frames_probe.py`), the sampling teacher's table of offsets
starts as it and stays fixed (teacher_sampling_centre "frames" without learning).
    [SAVE=PATH] [TABLE=PATH] python docs/results/2026-12-22/heldout_probe.py FIT_STEPS -- TRAIN-LLC ARGS..."""
import os
import sys

import torch

from anyskill_cli import cli
from anyskill_cli.llc import mpc
from anyskill_cli.llc.trainer import Trainer

steps = int(sys.argv[1])
args = sys.argv[sys.argv.index("--") + 1:]
original = Trainer.fit_actor


def fit_actor(self, opt, obs_n, clips, ends, target, *a, **k):
    n = self.cfg.num_envs
    if os.environ.get("SAVE"):
        torch.save(dict(obs=obs_n, clips=clips, ends=ends, target=target, num_envs=n), os.environ["SAVE"])
    env = torch.arange(len(obs_n)) % n  # rows are step-major, n envs a step
    held = env % 4 == 0
    walk = clips == 1  # runs/lib_walk: idle is clip 0, the walk clip 1
    tr = ~held

    def mse(rows):
        with torch.no_grad():
            z = self.encode_sources(clips[rows], ends[rows])
            return float((self.actor(obs_n[rows], z) - target[rows]).pow(2).mean())

    done = 0
    while done < steps:
        original(self, opt, obs_n[tr], clips[tr], ends[tr], target[tr], 500, *a[1:], **k)
        done += 500
        print(f"fit step {done}: train walk {mse(tr & walk):.5f} idle {mse(tr & ~walk):.5f} | held-out walk "
              f"{mse(held & walk):.5f} idle {mse(held & ~walk):.5f}", flush=True)
    return [mse(tr)], []


if steps:  # FIT_STEPS 0: the fit as train-llc does it (with TABLE: a fit on the fixed table)
    Trainer.fit_actor = fit_actor
if os.environ.get("TABLE"):
    import numpy as np

    walk_table = np.load(os.environ["TABLE"])
    init = mpc.SamplingTeacher.__init__

    def frozen(self, *a, **k):
        init(self, *a, **k)
        idle = len(self.table) - (len(walk_table) - 16)  # lib_walk's demo table: idle's rows, then the walk's
        self.table[idle:] = walk_table[: len(self.table) - idle]

    mpc.SamplingTeacher.__init__ = frozen
    mpc.SamplingTeacher._learn = lambda self, rows, best: None
sys.argv = ["anyskill", *args]
cli.main()
