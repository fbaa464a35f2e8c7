"""Session 15 probe: the squat under play-llc --latent track (8 envs, every 5 steps, 10 s): each env's first fall step, and how many
   finish one and two passes through the clip.  python docs/results/2026-12-18/squat_passes.py CHECKPOINT...  (reads runs/lib4)"""
import sys, numpy as np
from anyskill_cli.eval.rollout import rollout
from anyskill_cli.llc.policy import FrozenLLC
from anyskill_cli.llc.setup import build_demo_table, make_play_env
from anyskill_cli.motion.library import MotionLibrary
from anyskill_cli.stages.play_llc import tracking_policy
lib = MotionLibrary.load("runs/lib4"); per = 8
for ck in sys.argv[1:]:
    pol = FrozenLLC.load(ck)
    env = make_play_env(pol.config, lib, lib.num_clips * per, 300, 0)
    table = build_demo_table(lib, float(env.control_dt))
    traj = rollout(env, tracking_policy(pol, table, per, 5, 300), 300)
    env.close()
    k = list(lib.names).index("squat"); n = int(table.lengths[k])
    first = np.array([np.flatnonzero(traj.fallen[:, k * per + j])[0] if traj.fallen[:, k * per + j].any() else 300 for j in range(per)])
    print(f"{ck.split('/')[1]:14s} squat (n={n}) first falls {sorted(first.tolist())}: one pass {int((first >= n).sum())}/8, two {int((first >= 2 * n).sum())}/8")
