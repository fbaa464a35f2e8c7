"""Session 18 probe (docs/results/2026-12-22): a controller driven along its library's walk (play-llc
--latent track, a new latent every 5 steps), 8 rollouts from standing for 10 s: each one's first fall
step and how far its pelvis had moved from the start by then.
    python docs/results/2026-12-22/walk_falls.py CKPT LIBRARY"""
import sys, numpy as np, torch
from anyskill_cli.eval.rollout import rollout
from anyskill_cli.llc.policy import FrozenLLC
from anyskill_cli.llc.setup import build_demo_table, make_play_env
from anyskill_cli.motion.library import MotionLibrary
from anyskill_cli.stages.play_llc import tracking_policy
torch.set_num_threads(1)
lib = MotionLibrary.load(sys.argv[2]); per = 8
pol = FrozenLLC.load(sys.argv[1])
env = make_play_env(pol.config, lib, lib.num_clips * per, 300, 0)
table = build_demo_table(lib, float(env.control_dt))
tr = rollout(env, tracking_policy(pol, table, per, 5, 300), 300, record_qpos=True)
env.close()
k = list(lib.names).index("walk")
for j in range(per):
    e = k * per + j; f = np.flatnonzero(tr.fallen[:, e]); first = int(f[0]) if len(f) else 300
    d = np.linalg.norm(tr.qpos[min(first, 299), e, :2] - tr.qpos[0, e, :2])
    print(f"tracked walk env {j}: first fall at step {first}, {d:.2f} m from the start by then")
