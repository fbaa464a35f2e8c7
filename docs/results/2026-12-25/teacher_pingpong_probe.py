"""Probe (session 45): the balance teacher from standing, playing one window of a clip back and
forth for 10 s (what a held latent asks of the actor with teacher_pingpong_prob), from 8 windows spread over each
clip as play-llc's held latents are. `mode` 'pingpong' plays each window back and forth, 'clip' goes
on along the clip from the window's first frame and holds its last frame (what a held latent was
fitted to before).

    python docs/results/2026-12-25/teacher_pingpong_probe.py LIBRARY squat,bow [pingpong|clip]
"""
import sys

import numpy as np
import torch

from anyskill_cli.envs.config import EnvConfig
from anyskill_cli.envs.mujoco_env import make_mujoco_env
from anyskill_cli.llc.balance import BalanceGains, teacher_targets
from anyskill_cli.llc.setup import build_demo_table
from anyskill_cli.llc.teacher import Sources
from anyskill_cli.motion.library import MotionLibrary

lib = MotionLibrary.load(sys.argv[1])
names = sys.argv[2].split(",")
mode = sys.argv[3] if len(sys.argv) > 3 else "pingpong"
per, dt, steps = 8, 1 / 30, 300
table = build_demo_table(lib, dt)
gains = BalanceGains(kh=5.0)
pairs = []
for nm in names:
    k = list(lib.names).index(nm)
    L = int(table.lengths[k])
    for j in range(per):
        pairs.append((k, round(59 + (j + 0.5) / per * (L - 1 - 59))))
n = len(pairs)
env = make_mujoco_env(EnvConfig(num_envs=n, num_threads=1, terminate=False, init_ref_prob=0.0, init_fall_prob=0.0,
                                recovery_episode_prob=0.0), lib)
src = Sources(table, lib, n, dt, torch.Generator(), np.random.default_rng(0), (5, 6), None,
              (1.0 if mode == "pingpong" else 0.0, 400, 401))
src.clip[:] = torch.tensor([p[0] for p in pairs])
ends = np.array([p[1] for p in pairs])
src.frame[:] = ends - 59
src.go_on(np.arange(n))
src.left[:] = 10**6
env.reset_idx(np.arange(n))
fell = np.zeros(n, dtype=bool)
when = np.full(n, np.nan)
for t in range(steps):
    pose, ref_pelvis = src.targets()
    now = env.body_states
    f = env.step(env.action_for(teacher_targets(pose, now, ref_pelvis, gains), now))[3]["fallen"]
    when[f & ~fell] = t * dt
    fell |= f
    src.advance()
for i, (k, e) in enumerate(pairs):
    print(lib.names[k], e, "fell at %.1f s" % when[i] if fell[i] else "up")
print("fell", fell.sum(), "of", n)
