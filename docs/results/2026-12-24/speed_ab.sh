#!/usr/bin/env bash
# speed_ab.sh OLD_REV: train-llc llc_cpu.toml from scratch (actor_init zero), 60 updates at two threads,
# the code of OLD_REV and of this checkout one after the other, seeds 0-2 (session 37: what is learned
# with rollouts on one torch thread and one bf16 cast per minibatch; precision_table.py's keys).
# SEEDS="0 1 2" and SIDES="old new" by default; NEW=name names the new code's runs (speed_NAME_sS);
# NEW_SET="--set key=value ..." adds settings to the new code's runs (session 39: disc_grad_penalty_rows).
set -e
ROOT=$(git -C "$(dirname "$0")" rev-parse --show-toplevel); cd "$ROOT"; export MUJOCO_GL=egl
OLD=${1:?usage: speed_ab.sh OLD_REV}
[ -d runs/lib_default ] || anyskill retarget motions/default --out runs/lib_default > /dev/null
rm -rf ${TMPDIR:-/tmp}/speed_ab_old && git worktree add --detach ${TMPDIR:-/tmp}/speed_ab_old "$OLD" > /dev/null
run() {  # run TREE NAME SEED [--set key=value ...]
  (cd "$1" && PYTHONPATH="$1" python -m anyskill_cli train-llc --motions $ROOT/runs/lib_default \
    --config pipelines/llc_cpu.toml --out $ROOT/runs/speed_$2_s$3 --overwrite --set actor_init=zero \
    --set actor_warmup_updates=10 --set max_updates=60 --set threads=2 --set env.num_threads=2 \
    --set progress=false --set seed=$3 "${@:4}" > $ROOT/runs/speed_$2_s$3.log 2>&1)
}
for s in ${SEEDS:-0 1 2}; do
  for side in ${SIDES:-old new}; do
    if [ "$side" = old ]; then run ${TMPDIR:-/tmp}/speed_ab_old old $s; else run "$ROOT" "${NEW:-new}" $s ${NEW_SET:-}; fi
  done
done
git worktree remove --force ${TMPDIR:-/tmp}/speed_ab_old
