"""Session 40: which round `teacher_keep_best` keeps, by falls alone against `teacher_keep_retrieval`,
on one fit per seed (the shipped controller's recipe and clips, llc_cpu.toml, one thread).

    python docs/results/2026-12-25/keep_rule_ab.py SEED [SHARE]   (SHARE: default 0.9)

Side A is `anyskill train-llc ... --set teacher_keep_retrieval=0 --out runs/keep_sSEED_a` as in
stride_fit_ab.sh (llc_cpu.toml sets 0.9 since). The fit's state
after its last round (every round's actor and encoder, `teacher_fit.pt`, which the first checkpoint
removes) is copied aside as it is written; side B is a new run directory holding that state and
A's config, resumed with `--set teacher_keep_retrieval=SHARE`: the same fit, the kept round chosen
again, then the same one update. B is played only when it kept another round (else its networks
are A's). Each side is then played by session 28's eval_fit.sh (held and tracked, 8 per clip).
"""
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

from anyskill_cli.cli import main
from anyskill_cli.runs import checkpoint

seed, share = int(sys.argv[1]), float(sys.argv[2]) if len(sys.argv) > 2 else 0.9
root = Path(__file__).resolve().parents[3]
lib = "anyskill_cli/data/llc_default/motions"
a, b = root / f"runs/keep_s{seed}_a", root / f"runs/keep_s{seed}_b"
aside = root / f"runs/keep_s{seed}_fit.pt"
write = checkpoint.atomic_write


def copy_aside(path, fn):  # the fit state after each round, kept beside the run
    write(path, fn)
    if Path(path).name == checkpoint.FIT_STATE:
        shutil.copyfile(path, aside)


checkpoint.atomic_write = copy_aside
common = ["--set", "progress=false"]
extra = [x for kv in os.environ.get("KEEP_SET", "").split() for x in ("--set", kv)]  # a smoke run's smaller fit
if not (a / "checkpoints" / "latest.pt").is_file():
    assert main(["train-llc", "--motions", lib, "--config", "pipelines/llc_cpu.toml", "--set", "max_updates=1",
                 "--set", "threads=1", "--set", "env.num_threads=1", "--set", f"seed={seed}",
                 "--set", "teacher_keep_best=true", "--set", "teacher_keep_retrieval=0", *common, *extra, "--out", str(a), "--overwrite"]) == 0
checkpoint.atomic_write = write
if not (b / "checkpoints" / "latest.pt").is_file():
    shutil.rmtree(b, ignore_errors=True)
    b.mkdir(parents=True)
    config = json.loads((a / "config.json").read_text())
    (b / "config.json").write_text(json.dumps({**config, "out": str(b), "overwrite": False}, indent=2))
    shutil.copyfile(aside, b / checkpoint.FIT_STATE)
    assert main(["train-llc", "--resume", str(b), "--set", f"teacher_keep_retrieval={share}", *common]) == 0
kept = {side: json.loads((run / "checkpoints" / "latest.json").read_text())["counters"]["fit_kept_round"]
        for side, run in (("a", a), ("b", b))}
state = json.loads((a / "metrics.jsonl").read_text().splitlines()[0])
for r in range(json.loads((a / "config.json").read_text())["teacher_rounds"]):
    print(f"round {r + 1}: " + "  ".join(f"{k} {state[f'teacher/round{r}_val_{k}']:.3f}" for k in
                                          ("held_falls", "tracked_falls", "motion", "retrieval")))
print(f"seed {seed}: kept round {kept['a'] + 1} on falls alone, {kept['b'] + 1} with teacher_keep_retrieval={share}")
for side, run in (("a", a), ("b", b)):
    if side == "b" and kept["b"] == kept["a"]:
        continue
    if not (run / "library_eval.txt").is_file():
        subprocess.run(["docs/results/2026-12-23/eval_fit.sh", lib, str(run)], cwd=root, check=True)
    print(side, (run / "library_eval.txt").read_text().strip().splitlines()[-2:])
