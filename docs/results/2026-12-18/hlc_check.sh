#!/usr/bin/env bash
# hlc_check.sh PROJ OUT TEXT SEED UPDATES [--set ...]: train-hlc (hlc_quick, one thread) through projection PROJ.
set -euo pipefail
PROJ=$1; OUT=$2; TEXT=$3; SEED=$4; UPD=$5; shift 5
export MUJOCO_GL=egl
anyskill train-hlc --text "$TEXT" --config pipelines/hlc_quick.toml --out $OUT \
  --set reward_model=projection:$PROJ --set seed=$SEED --set threads=1 \
  --set physics_threads=1 --set max_updates=$UPD --set max_minutes=30 --quiet "$@" > $OUT.log 2>&1
