#!/usr/bin/env bash
# sweep.sh RUN [train flags...]: freeze-image text retrain on hc_data2, then zero-shot + path profile + held-out recall.
set -euo pipefail
RUN=$1; shift
export MUJOCO_GL=egl
anyskill reward-model train runs/hc_data2 --out runs/$RUN --init default --freeze-image \
  --batch-size 256 --captions-used 6 --threads 1 --quiet "$@" > runs/$RUN.train.log 2>&1
anyskill reward-model eval runs/$RUN --zero-shot --out runs/$RUN/eval > runs/$RUN.zs.log 2>&1
anyskill reward-model eval runs/$RUN --data runs/hc_data2 --procedural-only --out runs/$RUN/eval_proc --quiet > runs/$RUN.proc.log 2>&1
echo done > runs/$RUN.done
