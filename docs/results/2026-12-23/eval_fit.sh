#!/bin/bash
# usage: docs/results/2026-12-23/eval_fit.sh LIB RUN  (play held and tracked, 8 per clip, then the per-clip table)
set -e
export MUJOCO_GL=egl
LIB=$1; RUN=$2
for L in spread track; do
  anyskill play-llc $RUN --latent $L --envs-per-clip 8 --no-video --out $RUN/play_$L > $RUN/play_$L.log 2>&1
done
python docs/results/2026-12-22/library_eval.py $LIB $RUN/play_spread $RUN/play_track > $RUN/library_eval.txt 2>&1
grep -h "retrieval accuracy" $RUN/play_spread.log $RUN/play_track.log
tail -4 $RUN/library_eval.txt
