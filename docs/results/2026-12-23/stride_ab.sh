#!/bin/bash
# Encoder frame stride A/B on the shipped controller's recipe (lib4), one thread, sequential.
export MUJOCO_GL=egl
cd "$(git -C "$(dirname "$0")" rev-parse --show-toplevel)"
IFS=,; for R in ${PAIRS:-3 1,3 2,1 2,1 1}; do IFS=" "
  set -- $R; S=$1; SEED=$2; RUN=runs/stride${S}_s${SEED}
  [ -f $RUN/library_eval.txt ] && continue
  anyskill train-llc --motions runs/lib4 --config pipelines/llc_cpu.toml --set max_updates=1 --set threads=1 \
    --set env.num_threads=1 --set seed=$SEED --set teacher_keep_best=true --set enc_frame_stride=$S --out $RUN > $RUN.log 2>&1
  docs/results/2026-12-23/eval_fit.sh runs/lib4 $RUN > $RUN.eval 2>&1
done
