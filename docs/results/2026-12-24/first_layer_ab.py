"""Session 38: whole train-llc updates (llc_cpu.toml, bench library, this machine's precision) with
the first-layer changes on and off, alternating update by update in one process (so the machine's
load falls on all modes alike), then the update's minibatches alone (`_optimise` on one prepared
batch, again alternating), which leaves out the simulator's share of the noise:
  now       the code as committed: `mlp_on_parts` skips the observations' input gradient, and the
            mismatched pairs take their first layer from the demo windows' (`with_pairs`);
  no_pairs  the mismatched pairs through their own pass (the same products as before);
  plain     no_pairs, and every first layer autograd's own (the code before this session).

    python docs/results/2026-12-24/first_layer_ab.py [ROUNDS]
"""
import argparse
import statistics
import sys
import tempfile
import time

import torch

from anyskill_cli.bench.llc import ROOT, _library
from anyskill_cli.config import load_config
from anyskill_cli.llc import networks as N
from anyskill_cli.llc.config import TrainLLCConfig
from anyskill_cli.llc.setup import build_demo_table, make_llc_env
from anyskill_cli.llc.trainer import Trainer
from anyskill_cli.motion.library import MotionLibrary

rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 8
motions = _library(argparse.Namespace(motions=None), tempfile.mkdtemp())
cfg = load_config(TrainLLCConfig, ROOT / "pipelines" / "llc_cpu.toml",  # the penalty on every window, as in session 38
                  dict(motions=motions, disc_grad_penalty_rows=0))
torch.set_num_threads(2)
lib = MotionLibrary.load(motions)
env = make_llc_env(cfg, lib)
tr = Trainer(cfg, env, build_demo_table(lib, float(env.control_dt)))
print("precision", "bf16" if tr.bf16 else "fp32")
own_parts, own_pairs = N.mlp_on_parts, N.Discriminator.with_pairs


def two_passes(self, windows, z, rows, z_rows, split=0):
    return self(windows, z), self(windows.detach()[rows], z_rows)


def plain(net, parts):
    return net(torch.cat(parts, dim=-1))


MODES = {"now": (own_parts, own_pairs), "no_pairs": (own_parts, two_passes), "plain": (plain, two_passes)}
tr.update(); tr.update()
T = {m: [] for m in MODES}
for i in range(rounds * len(MODES)):
    mode = list(MODES)[i % len(MODES)]
    N.mlp_on_parts, N.Discriminator.with_pairs = MODES[mode]
    t0 = time.perf_counter()
    tr.update()
    T[mode].append(time.perf_counter() - t0)


def report(T, what):
    med = {m: statistics.median(v) for m, v in T.items()}
    print(what, {m: round(v, 3) for m, v in med.items()}, "s (median of", rounds, ")")
    print("  plain / now %.3f   no_pairs / now %.3f   plain / no_pairs %.3f" % (
        med["plain"] / med["now"], med["no_pairs"] / med["now"], med["plain"] / med["no_pairs"]))


report(T, "whole update")
ro, metrics = tr.rollout()
tr._in_update = True
with tr._one_cast():
    batch = tr._prepare(ro, metrics)
M = {m: [] for m in MODES}
for i in range(rounds * len(MODES)):
    mode = list(MODES)[i % len(MODES)]
    N.mlp_on_parts, N.Discriminator.with_pairs = MODES[mode]
    t0 = time.perf_counter()
    tr._optimise(batch)
    M[mode].append(time.perf_counter() - t0)
env.close()
report(M, "minibatches of one update")
