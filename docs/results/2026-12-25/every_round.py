"""Session 41: every round of keep_rule_ab.py's fits played, so that any rule for the round
`teacher_keep_best` keeps can be scored against what each round's actor does (the shipped
controller's recipe and clips, llc_cpu.toml, one thread).

    python docs/results/2026-12-25/every_round.py SEED [ROUNDS...]   (rounds 1-5; default all)

For each round R not already played as side A or B of keep_rule_ab.py, a new run directory
runs/keep_sSEED_rR holds the fit's saved state (runs/keep_sSEED_fit.pt) and A's config and is
resumed with the kept round forced to R (`teacher.keep_round` replaced in this process): the same
fit, R's actor and encoder, the same one update. Each is then played by eval_fit.sh (held and
tracked, 8 per clip, 10 s). Prints, per round, the fit's own validation and the played table.
"""
import json
import shutil
import subprocess
import sys
from pathlib import Path

from anyskill_cli.cli import main
from anyskill_cli.llc import teacher
from anyskill_cli.runs import checkpoint

seed = int(sys.argv[1])
root = Path(__file__).resolve().parents[3]
lib = "anyskill_cli/data/llc_default/motions"
a = root / f"runs/keep_s{seed}_a"
config = json.loads((a / "config.json").read_text())
rounds = [int(r) for r in sys.argv[2:]] or list(range(1, config["teacher_rounds"] + 1))


def kept(run: Path) -> int | None:
    path = run / "checkpoints" / "latest.json"
    return json.loads(path.read_text())["counters"]["fit_kept_round"] + 1 if path.is_file() else None


played = {kept(root / f"runs/keep_s{seed}_{side}"): root / f"runs/keep_s{seed}_{side}" for side in "ba"}
for r in rounds:
    run = played.get(r)
    if run is None or not (run / "library_eval.txt").is_file():
        run = root / f"runs/keep_s{seed}_r{r}"
        if kept(run) != r:
            shutil.rmtree(run, ignore_errors=True)
            run.mkdir(parents=True)
            (run / "config.json").write_text(json.dumps({**config, "out": str(run), "overwrite": False}, indent=2))
            shutil.copyfile(root / f"runs/keep_s{seed}_fit.pt", run / checkpoint.FIT_STATE)
            teacher.keep_round = lambda scores, keep_motion, keep_retrieval=0.0, r=r: r - 1
            assert main(["train-llc", "--resume", str(run), "--set", "progress=false"]) == 0
        if not (run / "library_eval.txt").is_file():
            subprocess.run(["docs/results/2026-12-23/eval_fit.sh", lib, str(run)], cwd=root, check=True,
                           stdout=subprocess.DEVNULL)
    state = json.loads((a / "metrics.jsonl").read_text().splitlines()[0])
    val = "  ".join(f"{k} {state[f'teacher/round{r - 1}_val_{k}']:.3f}" for k in ("held_falls", "tracked_falls", "retrieval"))
    print(f"seed {seed} round {r} ({run.name}): validation {val}")
    print("  " + "\n  ".join((run / "library_eval.txt").read_text().strip().splitlines()[-2:]))
