#!/bin/bash
# Session 40: the teacher fit of the shipped recipe (llc_cpu.toml, its four clips, 2 rounds), the code
# of REV against this tree, side by side on one thread each; prints each side's wall time.
#   docs/results/2026-12-25/fit_speed_ab.sh REV "5 7"
export MUJOCO_GL=egl
HERE="$(git -C "$(dirname "$0")" rev-parse --show-toplevel)"
REV=${1:?usage: fit_speed_ab.sh REV [SEEDS]}
OUT=$(mktemp -d)
git -C "$HERE" worktree add --detach -q "$OUT/old" "$REV"
one() {  # one TREE NAME SEED
  ( cd "$1" && /usr/bin/time -f "%e" -o "$OUT/$2_s$3.time" python -c "import sys; sys.path.insert(0, '.'); from anyskill_cli.cli import main; sys.exit(main(sys.argv[1:]))" \
    train-llc --motions "$HERE/anyskill_cli/data/llc_default/motions" --config pipelines/llc_cpu.toml --set max_updates=1 \
    --set threads=1 --set env.num_threads=1 --set seed=$3 --set teacher_rounds=2 --set progress=false \
    --out "$OUT/$2_s$3" --overwrite > "$OUT/$2_s$3.log" 2>&1 )
}
for S in ${2:-5 7}; do
  one "$OUT/old" old $S & one "$HERE" new $S & wait
  echo "seed $S: $REV $(cat "$OUT/old_s$S.time") s, this tree $(cat "$OUT/new_s$S.time") s"
done
git -C "$HERE" worktree remove --force "$OUT/old"
echo "runs in $OUT"
