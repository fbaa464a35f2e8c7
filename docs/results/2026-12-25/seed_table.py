"""Session 41: means over updates 41-60 of speed_ab.sh's runs (runs/speed_NAME_sSEED), two sides of
any number of seeds each, with each difference in standard errors of the difference.

    python docs/results/2026-12-25/seed_table.py SIDE SIDE
    SIDE = LABEL=NAME:FIRST-LAST[,NAME:FIRST-LAST...]

    e.g. (disc_minibatch 256 against 128, ten seeds each):
    python docs/results/2026-12-25/seed_table.py "256=st3:0-4,base41:5-9" "128=dm128:0-9"
"""
import json
import sys

import numpy as np

KEYS = [("reward/disc", "discriminator reward"), ("loss/disc", "discriminator loss"),
        ("disc/demo_logit", "discriminator logit, demo"), ("disc/agent_logit", "discriminator logit, agent"),
        ("loss/critic", "critic loss"), ("episode/length", "episode length"),
        ("episode/falls_per_1k_steps", "falls per 1,000 steps"), ("reward/track", "tracking reward"),
        ("disc/acc_agent", "discriminator accuracy on the agent"), ("ppo/clip_fraction", "PPO clip fraction"),
        ("loss/enc_uniformity", "encoder uniformity")]


def side(spec: str) -> tuple[str, np.ndarray]:
    label, parts = spec.split("=", 1)
    rows = []
    for part in parts.split(","):
        name, seeds = part.split(":")
        first, last = map(int, seeds.split("-"))
        for s in range(first, last + 1):
            with open(f"runs/speed_{name}_s{s}/metrics.jsonl") as fh:
                late = [x for x in map(json.loads, fh) if 41 <= x.get("update", 0) <= 60]
            rows.append([np.mean([x[k] for x in late if k in x]) for k, _ in KEYS])
    return label, np.array(rows)


(la, a), (lb, b) = side(sys.argv[1]), side(sys.argv[2])
print(f"| updates 41-60 | {la} ({len(a)} seeds): mean (range) | {lb} ({len(b)} seeds): mean (range) "
      "| difference / its standard error |")
print("|---|---|---|---|")
for i, (_, label) in enumerate(KEYS):
    x, y = a[:, i], b[:, i]
    se = np.sqrt(x.var(ddof=1) / len(x) + y.var(ddof=1) / len(y))
    f = (lambda v: f"{v:.1f}") if abs(x.mean()) > 10 else (lambda v: f"{v:.3f}")
    print(f"| {label} | {f(x.mean())} ({f(x.min())} to {f(x.max())}) | {f(y.mean())} ({f(y.min())} to {f(y.max())}) "
          f"| {(y.mean() - x.mean()) / se:+.1f} |")
