#!/usr/bin/env bash
# gp_ab.sh: train-llc llc_cpu.toml from scratch (actor_init zero), 60 updates, GP every 1 vs every 4, two seeds.
cd "$(git -C "$(dirname "$0")" rev-parse --show-toplevel)"; export MUJOCO_GL=egl
run() { anyskill train-llc --motions runs/lib_default --config pipelines/llc_cpu.toml --out runs/gp_e$1_s$2 \
  --set actor_init=zero --set actor_warmup_updates=10 --set max_updates=60 --set threads=1 --set env.num_threads=1 \
  --set progress=false --set seed=$2 --set disc_grad_penalty_every=$1 > runs/gp_e$1_s$2.log 2>&1; }
run 1 0 & run 4 0 & wait
run 1 1 & run 4 1 & wait
