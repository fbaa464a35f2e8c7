#!/bin/bash
# Session 39: the encoder's frame stride on the shipped controller's recipe (its four clips), more
# seeds than session 28's stride_ab.sh: one lane per stride, one thread each, side by side.
#   STRIDES="1 3" SEEDS="4 5 6" docs/results/2026-12-25/stride_fit_ab.sh
export MUJOCO_GL=egl
cd "$(git -C "$(dirname "$0")" rev-parse --show-toplevel)"
LIB=anyskill_cli/data/llc_default/motions
lane() {  # lane STRIDE
  for SEED in ${SEEDS:-4 5 6}; do
    RUN=runs/stride$1_s$SEED
    [ -f $RUN/library_eval.txt ] && continue
    /usr/bin/time -f "%e s" -o $RUN.time anyskill train-llc --motions $LIB --config pipelines/llc_cpu.toml \
      --set max_updates=1 --set threads=1 --set env.num_threads=1 --set seed=$SEED --set teacher_keep_best=true \
      --set enc_frame_stride=$1 --set progress=false --out $RUN --overwrite > $RUN.log 2>&1
    docs/results/2026-12-23/eval_fit.sh $LIB $RUN > $RUN.eval 2>&1
  done
}
for S in ${STRIDES:-1 3}; do lane $S & done
wait
