#!/usr/bin/env bash
# quick_seeds.sh SEED...: the quickstart config at one thread, 600 updates, one job per seed, two at a time.
cd "$(git -C "$(dirname "$0")" rev-parse --show-toplevel)"; export MUJOCO_GL=egl
one() { anyskill train-hlc --text "raise both arms above the head" --config pipelines/hlc_quick.toml --out runs/qs_s$1 \
  --set seed=$1 --set threads=1 --set physics_threads=1 --set max_updates=600 --set max_minutes=30 > runs/qs_s$1.log 2>&1; }
while [ $# -gt 0 ]; do one $1 & if [ $# -gt 1 ]; then one $2 & fi; wait; shift; shift || true; done
