"""Session 33: ppo_precision_ab.sh's two runs, means over updates 101-150 (after the fit's update 1).

    python docs/results/2026-12-24/ppo_precision_table.py
"""
import json

import numpy as np

KEYS = ["reward/disc", "reward/track", "loss/disc", "loss/critic", "episode/length", "episode/length_deterministic",
        "episode/fall_rate", "disc/acc_agent", "ppo/clip_fraction", "ppo/approx_kl", "ppo/actor_lr", "time/steps_per_s"]
rows = {}
for p in ("fp32", "bf16"):
    with open(f"runs/ppo4_{p}/metrics.jsonl") as fh:
        lines = [json.loads(x) for x in fh]
    late = [x for x in lines if 101 <= x.get("update", 0) <= 150]
    rows[p] = {k: float(np.nanmean([float(x[k]) for x in late if x.get(k) is not None])) for k in KEYS}
print("| updates 101-150 | fp32 | bf16 |\n|---|---|---|")
for k in KEYS:
    print(f"| {k} | {rows['fp32'][k]:.4g} | {rows['bf16'][k]:.4g} |")
