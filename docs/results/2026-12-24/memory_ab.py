"""Session 38: train-llc updates (llc_cpu.toml, bench library, two threads) with glibc's default
malloc thresholds and with `anyskill_cli.memory.keep_freed_memory`, each in a fresh process,
the two alternating ROUNDS times: seconds per update (median over updates 3-10 of each process),
minor page faults per update, peak resident memory.

    python docs/results/2026-12-24/memory_ab.py [ROUNDS] [CONFIG]
"""
import json
import statistics
import subprocess
import sys

CHILD = r'''
import argparse, json, resource, sys, tempfile, time, torch
from anyskill_cli.memory import keep_freed_memory
if sys.argv[1] == "kept":
    assert keep_freed_memory()
from anyskill_cli.bench.llc import ROOT, _library
from anyskill_cli.config import load_config
from anyskill_cli.llc.config import TrainLLCConfig
from anyskill_cli.llc.setup import build_demo_table, make_llc_env
from anyskill_cli.llc.trainer import Trainer
from anyskill_cli.motion.library import MotionLibrary
motions = _library(argparse.Namespace(motions=None), tempfile.mkdtemp())
cfg = load_config(TrainLLCConfig, ROOT / "pipelines" / f"llc_{sys.argv[2]}.toml", dict(motions=motions))
torch.set_num_threads(2)
lib = MotionLibrary.load(motions); env = make_llc_env(cfg, lib)
tr = Trainer(cfg, env, build_demo_table(lib, float(env.control_dt)))
tr.update(); tr.update()
ts, fs = [], []
for _ in range(8):
    f0 = resource.getrusage(resource.RUSAGE_SELF).ru_minflt; t0 = time.perf_counter()
    tr.update()
    ts.append(time.perf_counter() - t0); fs.append(resource.getrusage(resource.RUSAGE_SELF).ru_minflt - f0)
env.close()
print("@@" + json.dumps({"s": ts, "faults": fs, "rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}))
'''
rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 3
config = sys.argv[2] if len(sys.argv) > 2 else "cpu"
R = {"default": [], "kept": []}
for _ in range(rounds):
    for mode in R:
        out = subprocess.run([sys.executable, "-c", CHILD, mode, config], capture_output=True, text=True, check=True).stdout
        R[mode].append(json.loads([ln for ln in out.splitlines() if ln.startswith("@@")][-1][2:]))
        r = R[mode][-1]
        print(mode, "s/update", round(statistics.median(r["s"]), 3), "faults/update", int(statistics.median(r["faults"])),
              "peak MB", round(r["rss_mb"]), flush=True)
med = {m: statistics.median(statistics.median(r["s"]) for r in v) for m, v in R.items()}
print("median s/update", {m: round(v, 3) for m, v in med.items()}, "default / kept %.3f" % (med["default"] / med["kept"]))
