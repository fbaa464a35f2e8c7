#!/usr/bin/env bash
# precision_ab.sh: train-llc llc_cpu.toml from scratch (actor_init zero), 60 updates, precision fp32 vs bf16,
# seeds 0-2, the two precisions side by side at one thread each (session 33).
cd "$(git -C "$(dirname "$0")" rev-parse --show-toplevel)"; export MUJOCO_GL=egl
[ -d runs/lib_default ] || anyskill retarget motions/default --out runs/lib_default > /dev/null
run() { anyskill train-llc --motions runs/lib_default --config pipelines/llc_cpu.toml --out runs/prec_$1_s$2 --overwrite \
  --set actor_init=zero --set actor_warmup_updates=10 --set max_updates=60 --set threads=1 --set env.num_threads=1 \
  --set progress=false --set seed=$2 --set precision=$1 > runs/prec_$1_s$2.log 2>&1; }
for s in ${SEEDS:-0 1 2}; do run fp32 $s & run bf16 $s & wait; done
