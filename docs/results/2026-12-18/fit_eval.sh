#!/bin/bash
# usage: LIB=MOTIONS docs/results/2026-12-18/fit_eval.sh RUN (LIB: a copy of anyskill_cli/data/llc_default/motions)  -> spread and track summaries (8 envs per clip), one line per clip
r=$1
for l in spread track; do
  anyskill play-llc $r/checkpoints/policy_000000.pt --motions ${LIB:-runs/lib4} --latent $l --envs-per-clip 8 --no-video --out $r/play_$l > $r/play_$l.txt 2>&1
  python - "$r/play_$l/eval_info.json" "$l" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); f = lambda x: "-" if x is None else f"{x:.2f}"
print(f"{sys.argv[2]:6s} retrieval {d['retrieval']['accuracy']:.3f} | " + " | ".join(
    f"{n} fell {c['falls']} js {f(c['joint_speed_ratio'])} pr {f(c['pelvis_range_ratio'])} hs {c['hand_speed']:.2f} pe {c['pose_error']:.3f}"
    for n, c in d['per_clip'].items()))
PY
done
