"""Session 41: means over updates 41-60 of speed_ab.sh's runs with disc_minibatch 256 (llc_cpu.toml;
runs/speed_st3_s0-4 of session 39 and runs/speed_base41_s5-9) and 128 (runs/speed_dm128_s0-9), ten
seeds each, with each difference in standard errors.

    python docs/results/2026-12-25/disc_minibatch_table.py
"""
import json

import numpy as np

KEYS=[("reward/disc","discriminator reward"),("loss/disc","discriminator loss"),("disc/demo_logit","discriminator logit, demo"),("disc/agent_logit","discriminator logit, agent"),("loss/critic","critic loss"),("episode/length","episode length"),("episode/falls_per_1k_steps","falls per 1,000 steps"),("reward/track","tracking reward"),("disc/acc_agent","discriminator accuracy on the agent"),("ppo/clip_fraction","PPO clip fraction"),("loss/enc_uniformity","encoder uniformity")]
sides = {"256": [("st3", s) for s in range(5)] + [("base41", s) for s in range(5, 10)], "128": [("dm128", s) for s in range(10)]}
res = {}
for name, runs in sides.items():
    rows = []
    for p, s in runs:
        L = [json.loads(x) for x in open(f"runs/speed_{p}_s{s}/metrics.jsonl")]
        late = [x for x in L if 41 <= x.get("update", 0) <= 60]
        rows.append([np.mean([x[k] for x in late if k in x]) for k, _ in KEYS])
    res[name] = np.array(rows)
print("| updates 41-60, ten seeds each | disc_minibatch 256: mean (range) | 128: mean (range) | difference / its standard error |")
print("|---|---|---|---|")
for i, (k, label) in enumerate(KEYS):
    a, b = res["256"][:, i], res["128"][:, i]
    se = np.sqrt(a.var(ddof=1) / len(a) + b.var(ddof=1) / len(b))
    f = (lambda v: f"{v:.1f}") if abs(a.mean()) > 10 else (lambda v: f"{v:.3f}")
    print(f"| {label} | {f(a.mean())} ({f(a.min())} to {f(a.max())}) | {f(b.mean())} ({f(b.min())} to {f(b.max())}) | {(b.mean() - a.mean()) / se:+.1f} |")
# seeds 5-9 only: current code baseline vs st3 (drift check)
a = res["256"][:5]; c = res["256"][5:]
print("drift check st3(0-4) vs base41(5-9): disc loss", a[:,1].mean().round(3), c[:,1].mean().round(3), " disc reward", a[:,0].mean().round(3), c[:,0].mean().round(3))
