"""Session 41: rules for the round `teacher_keep_best` keeps, scored on what every round's actor
does when played (every_round.py's runs: 8 seeds x 5 rounds, each played held and tracked, 8 per
clip, 10 s), against the best round in hindsight.

    python docs/results/2026-12-25/keep_rules.py [SEEDS...]   (default: 5 7 8 9 10 11 12 13)

A rule sees only the fit's own validation (4 rollouts per clip held and tracked, its retrieval);
the played numbers score its choice: retrieval held and tracked, and falls of 64 (32 held, 32
tracked).
"""
import json
import re
import sys
from pathlib import Path

import numpy as np

from anyskill_cli.llc.teacher import keep_round

root = Path(__file__).resolve().parents[3]
seeds = [int(s) for s in sys.argv[1:]] or [5, 7, 8, 9, 10, 11, 12, 13]


def played(seed: int, r: int) -> tuple[float, float, int]:
    """(retrieval held, tracked, falls of 64) of round r (1-based) as played."""
    runs = [root / f"runs/keep_s{seed}_{side}" for side in ("a", "b")] + [root / f"runs/keep_s{seed}_r{r}"]
    for run in runs:
        meta = run / "checkpoints" / "latest.json"
        if (run / "library_eval.txt").is_file() and meta.is_file() and \
                json.loads(meta.read_text())["counters"]["fit_kept_round"] == r - 1:
            text = (run / "library_eval.txt").read_text()
            held, tracked = map(float, re.search(r"retrieval: held ([\d.]+), tracked ([\d.]+)", text).groups())
            fh, ft = map(int, re.search(r"held fell (\d+)/32, tracked fell (\d+)/32", text).groups())
            return held, tracked, fh + ft
    raise SystemExit(f"seed {seed} round {r}: not played (run every_round.py {seed} first)")


table = {}
for seed in seeds:
    state = json.loads((root / f"runs/keep_s{seed}_a/metrics.jsonl").read_text().splitlines()[0])
    n = sum(1 for k in state if re.fullmatch(r"teacher/round\d+_val_retrieval", k))
    val = [(int(state[f"teacher/round{r}_val_held_falls"] + state[f"teacher/round{r}_val_tracked_falls"]),
            state[f"teacher/round{r}_val_motion"], state[f"teacher/round{r}_val_retrieval"]) for r in range(n)]
    table[seed] = (val, [played(seed, r + 1) for r in range(n)])


def score(p: tuple[float, float, int]) -> float:  # hindsight: mean retrieval less the fall rate
    return (p[0] + p[1]) / 2 - p[2] / 64


rules = {
    "falls alone": lambda v: keep_round(v, 0.0, 0.0),
    "retrieval >= 0.9 x best, then falls (llc_cpu.toml)": lambda v: keep_round(v, 0.0, 0.9),
    "retrieval >= 0.8 x best, then falls": lambda v: keep_round(v, 0.0, 0.8),
    "last round": lambda v: len(v) - 1,
    "best validation retrieval": lambda v: int(np.argmax([x[2] for x in v])),
    **{f"validation retrieval - {lam} x falls / 32": (lambda v, lam=lam: int(np.argmax([x[2] - lam * x[0] / 32 for x in v])))
       for lam in (0.5, 1.0, 2.0)},
    "hindsight (played: mean retrieval - falls / 64)": None,
}
print("| rule | rounds kept (seeds " + ", ".join(map(str, seeds)) + ") | retrieval held | retrieval tracked | falls of 64 (mean) |")
print("|---|---|---|---|---|")
for name, rule in rules.items():
    picks = [rule(table[s][0]) if rule else int(np.argmax([score(p) for p in table[s][1]])) for s in seeds]
    got = np.array([table[s][1][k] for s, k in zip(seeds, picks)])
    print(f"| {name} | {' '.join(str(k + 1) for k in picks)} | {got[:, 0].mean():.3f} | {got[:, 1].mean():.3f} | {got[:, 2].mean():.2f} |")
print("\nevery round, played (retrieval held / tracked, falls of 64):")
for s in seeds:
    print(f"  seed {s}: " + "  ".join(f"r{r + 1} {h:.2f}/{t:.2f} {f:2d}" for r, (h, t, f) in enumerate(table[s][1])))
