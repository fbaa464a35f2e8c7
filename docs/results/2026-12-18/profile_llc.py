"""Session 17 probe: torch.profiler over two train-llc updates of pipelines/llc_cpu.toml (after two
warm-up updates), matrix products grouped by the layer they belong to (by their 7,500-, 1,282-,
255- and 287-wide operands), with their time share, multiply-accumulates and rate.
    python docs/results/2026-12-18/profile_llc.py LIB THREADS"""
import sys, collections, torch
from pathlib import Path
from anyskill_cli.config import load_config
from anyskill_cli.llc.config import TrainLLCConfig
from anyskill_cli.llc.setup import build_demo_table, make_llc_env
from anyskill_cli.llc.trainer import Trainer
from anyskill_cli.motion.library import MotionLibrary
from torch.profiler import profile, ProfilerActivity
motions = sys.argv[1]; threads = int(sys.argv[2])
cfg = load_config(TrainLLCConfig, Path(__file__).resolve().parents[3] / "pipelines" / "llc_cpu.toml", {"motions": motions, "threads": threads, "env.num_threads": threads})
torch.set_num_threads(threads)
lib = MotionLibrary.load(motions); env = make_llc_env(cfg, lib); table = build_demo_table(lib, float(env.control_dt))
tr = Trainer(cfg, env, table)
for _ in range(2): tr.update()
with profile(activities=[ProfilerActivity.CPU], record_shapes=True) as p:
    for _ in range(2): tr.update()
tot = collections.Counter(); macs = collections.Counter(); total = 0.0
for e in p.events():
    if e.name not in ("aten::mm", "aten::addmm"): continue
    sh = [s for s in e.input_shapes if len(s) == 2]
    dims = set(d for s in sh for d in s)
    if 7500 in dims: key = "encoder first layer"
    elif 1282 in dims: key = "disc first layer"
    elif 255 in dims: key = "actor first layer"
    elif 287 in dims: key = "critic first layer"
    else: key = "other layers"
    t = e.self_cpu_time_total / 1e3
    tot[key] += t
    a, b = sh[-2], sh[-1]
    macs[key] += a[0] * a[1] * b[1]
self_total = sum(e.self_cpu_time_total for e in p.key_averages()) / 1e3
mm_total = sum(tot.values())
print(f"self cpu total {self_total:.0f} ms for 2 updates; mm+addmm {mm_total:.0f} ms ({mm_total/self_total:.0%})")
for k, v in tot.most_common():
    print(f"  {k:22s} {v:7.0f} ms  {v/self_total:5.1%}   {macs[k]/1e9:6.2f} GMAC  {2*macs[k]/1e9/(v/1e3):6.1f} GFLOP/s")
