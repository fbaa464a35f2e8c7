#!/usr/bin/env bash
# text_check.sh RUN OUT TEXT SEED [UPDATES]: train-hlc (hlc_quick, one thread) through the shipped
# projection with RUN's text tower (same image tower: image_version checked on load).
set -euo pipefail
RUN=$1; OUT=$2; TEXT=$3; SEED=$4; UPD=${5:-400}; shift 5 || true
P=/tmp/proj_$(basename $RUN)_$(basename $OUT)
rm -rf $P && cp -r anyskill_cli/data/projection_default $P
python - "$P" "$RUN" <<'PY'
import json, sys
p = sys.argv[1] + "/latest.json"; m = json.load(open(p)); m["scorer"]["name"] = "humanoid-clip:" + sys.argv[2]
json.dump(m, open(p, "w"), indent=1)
PY
export MUJOCO_GL=egl
anyskill train-hlc --text "$TEXT" --config pipelines/hlc_quick.toml --out $OUT \
  --set reward_model=projection:$P --set seed=$SEED --set threads=1 \
  --set physics_threads=1 --set max_updates=$UPD --set max_minutes=30 "$@"
