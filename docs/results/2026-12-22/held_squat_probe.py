"""Session 18 probe (docs/results/2026-12-22): a controller under each of 8 spread windows' latents of
one clip (play-llc --latent spread), held from standing for 10 s: each window's first frame, the step
it first fell at, and the pelvis height every 15 steps.
    python docs/results/2026-12-22/held_squat_probe.py CKPT_OR_DEFAULT [CLIP]   (reads runs/lib4)"""
import sys, numpy as np, torch
from anyskill_cli.eval.rollout import rollout, latent_policy
from anyskill_cli.llc.policy import FrozenLLC, resolve_llc
from anyskill_cli.llc.setup import build_demo_table, make_play_env
from anyskill_cli.llc.evaluation import clip_encodings
from anyskill_cli.motion.library import MotionLibrary
from anyskill_cli.stages.play_llc import spread_positions
torch.set_num_threads(1)
pol = FrozenLLC.load(resolve_llc(sys.argv[1])); lib = MotionLibrary.load("runs/lib4"); per = 8
k = list(lib.names).index(sys.argv[2] if len(sys.argv) > 2 else "squat")
env = make_play_env(pol.config, lib, per, 300, 0)
table = build_demo_table(lib, float(env.control_dt))
enc = clip_encodings(pol, table, 1)[k]
n = len(enc); pos = [round(f * (n - 1)) for f in spread_positions(per)]
z = enc[pos]
tr = rollout(env, latent_policy(pol, z), 300, record_qpos=True)
env.close()
ph = lib.state(np.full(int(table.lengths[k]), k), np.arange(int(table.lengths[k])) * float(env.control_dt)).root_pos[:, 2]
print("clip pelvis per 10 frames:", np.round(ph[::10], 2))
for j in np.argsort(pos):
    f = np.flatnonzero(tr.fallen[:, j]); first = int(f[0]) if len(f) else 300
    h = tr.qpos[:, j, 2]
    print(f"window end {pos[j]:3d} (first frame {max(pos[j]-59,0)}; ref pelvis {ph[max(pos[j]-59,0)]:.2f}..{ph[min(pos[j], len(ph)-1)]:.2f}): fell at {first:3d}; pelvis every 15 steps {np.round(h[:min(first+1,300):15],2)}")
