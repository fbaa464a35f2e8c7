"""Session 15 probe: the squat under play-llc's --latent track (4 envs, staggered switches every 30 steps): first fall and pelvis height every 10 steps.
    python docs/results/2026-12-18/track_probe.py CHECKPOINT [EVERY]   (reads runs/lib4, a copy of anyskill_cli/data/llc_default/motions)"""
import sys, numpy as np, torch
from anyskill_cli.eval.rollout import rollout
from anyskill_cli.eval.fidelity import clip_qpos
from anyskill_cli.llc.policy import FrozenLLC
from anyskill_cli.llc.setup import build_demo_table, make_play_env
from anyskill_cli.motion.library import MotionLibrary
from anyskill_cli.stages.play_llc import tracking_policy
pol = FrozenLLC.load(sys.argv[1]); lib = MotionLibrary.load("runs/lib4"); every = int(sys.argv[2]) if len(sys.argv) > 2 else 30
per = 4
env = make_play_env(pol.config, lib, lib.num_clips * per, 300, 0)
table = build_demo_table(lib, float(env.control_dt))
traj = rollout(env, tracking_policy(pol, table, per, every, 300), 300)
env.close()
refs = clip_qpos(lib, 1 / 30)
k = list(lib.names).index("squat")
print("clip pelvis every 10 frames:", np.round(refs[k][::10, 2], 2).tolist(), len(refs[k]))
for j in range(per):
    e = k * per + j
    f = np.flatnonzero(traj.fallen[:, e]) if hasattr(traj, "fallen") else []
    print(f"env {j}: first fall step {f[0] if len(f) else None}; pelvis", np.round(traj.qpos[:300:10, e, 2], 2).tolist())
