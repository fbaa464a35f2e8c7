#!/usr/bin/env bash
# img_eval.sh RUN: zero-shot + path profile + held-out recall of a trained run
set -euo pipefail
RUN=$1; export MUJOCO_GL=egl
anyskill reward-model eval runs/$RUN --zero-shot --out runs/$RUN/eval > runs/$RUN.zs.log 2>&1
anyskill reward-model eval runs/$RUN --data runs/hc_data2 --procedural-only --out runs/$RUN/eval_proc --quiet > runs/$RUN.proc.log 2>&1
echo done > runs/$RUN.done
