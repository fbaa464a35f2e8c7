"""Session 33: the means over updates 41-60 of precision_ab.sh's runs, per precision and seed.

    python docs/results/2026-12-24/precision_table.py [SEEDS...]
    PAIR=speed:old:new python docs/results/2026-12-24/precision_table.py [SEEDS...]

PAIR (prefix:a:b) reads runs/<prefix>_<a>_s<seed> and runs/<prefix>_<b>_s<seed> instead (session 37:
speed_ab.sh's old and new code).
"""
import json
import os
import sys

import numpy as np

KEYS = [("reward/disc", "discriminator reward"), ("loss/disc", "discriminator loss"), ("loss/critic", "critic loss"),
        ("episode/length", "episode length"), ("disc/acc_agent", "discriminator accuracy on the agent"),
        ("ppo/clip_fraction", "PPO clip fraction"), ("ppo/approx_kl", "PPO approx. KL"), ("loss/enc_uniformity", "encoder uniformity"),
        ("time/steps_per_s", "control steps/s")]
seeds = sys.argv[1:] or ["0", "1", "2"]
prefix, *pair = os.environ.get("PAIR", "prec:fp32:bf16").split(":")
cols = [(p, s) for p in pair for s in seeds]
rows = {}
for p, s in cols:
    with open(f"runs/{prefix}_{p}_s{s}/metrics.jsonl") as fh:
        lines = [json.loads(x) for x in fh]
    late = [x for x in lines if 41 <= x.get("update", 0) <= 60]
    rows[(p, s)] = {k: float(np.mean([x[k] for x in late if k in x])) for k, _ in KEYS}
print("| updates 41-60 | " + " | ".join(f"{p}, seed {s}" for p, s in cols) + " |")
print("|---|" + "---|" * len(cols))
for k, name in KEYS:
    print(f"| {name} | " + " | ".join(f"{rows[c][k]:.3f}" if abs(rows[c][k]) < 100 else f"{rows[c][k]:.0f}" for c in cols) + " |")
