"""Session 37: train-llc control steps/s (llc_cpu.toml, bench library, 8 updates) with the rollout on
torch's two threads ("two": the wrapper undone, as before) or on one ("one", the code now). Run with
and without GOMP_SPINCOUNT set, alternating, as in the session's table:

    GOMP_SPINCOUNT=30000 python docs/results/2026-12-24/rollout_threads_probe.py two
"""
import argparse
import sys
import tempfile

from anyskill_cli.bench.llc import _library, bench_config
from anyskill_cli.llc import trainer as T

mode = sys.argv[1]
if mode == "two":
    T.Trainer.rollout = T.Trainer._rollout
motions = _library(argparse.Namespace(motions=None), tempfile.mkdtemp())
r = bench_config("cpu", motions, 8, {})
print(mode, r["steps_per_s_after_first"], r["sim_steps_per_s"], r["s_per_minibatch"], r["share"])
