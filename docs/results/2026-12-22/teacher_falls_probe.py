"""Session 23: where the balance teacher falls in the fit's round 0 (teacher acting, 64 envs, 300 steps,
holds U[5, 30), going on along the clip with probability CONTINUE, windows from the balanced set or
all): falls by the steps since the env's last jump to a new window (no reset) or restart.
    python docs/results/2026-12-22/teacher_falls_probe.py LIB balanced|all CONTINUE [RESET_ON_DRAW]"""
import sys

import numpy as np
import torch

from anyskill_cli.envs.config import EnvConfig
from anyskill_cli.envs.mujoco_env import make_mujoco_env
from anyskill_cli.humanoid import spec
from anyskill_cli.llc import teacher
from anyskill_cli.llc.setup import build_demo_table
from anyskill_cli.motion.library import MotionLibrary

lib = MotionLibrary.load(sys.argv[1])
mode, cont = sys.argv[2], float(sys.argv[3])
reset_on_draw = len(sys.argv) > 4 and sys.argv[4] == "1"
n, steps, dt = 64, 300, 1 / 30
gains = teacher.BalanceGains(kh=5.0)
env = make_mujoco_env(EnvConfig(num_envs=n, num_threads=1, terminate=False, init_ref_prob=0.0, init_fall_prob=0.0,
                                recovery_episode_prob=0.0), lib)
table = build_demo_table(lib, dt)
windows = teacher.balanced_windows(env, lib, dt, gains, 10) if mode == "balanced" else None
rng = np.random.default_rng(3)
src = teacher.Sources(table, lib, n, dt, torch.Generator().manual_seed(1), rng, (5, 30), windows)
ids = np.arange(n)
env.reset()
src.draw(ids)
env.set_states(ids, *src.start_states(ids))
since = np.zeros(n, dtype=np.int64)  # steps since the last draw without reset (or a restart)
jumped = np.zeros(n, dtype=bool)  # that draw was a jump (no reset)
falls_after_jump, falls_after_start, jumps = [], [], 0
for _ in range(steps):
    pose, ref_pelvis = src.targets()
    st = env.body_states
    act = spec.pose_action(teacher.balance_targets(teacher.height_targets(pose, st.body_pos[:, 0, 2], ref_pelvis, gains.kh),
                                                   st, gains))
    fell = np.flatnonzero(env.step(act)[3]["fallen"])
    since += 1
    for i in fell:
        (falls_after_jump if jumped[i] else falls_after_start).append(int(since[i]))
    expired = np.setdiff1d(src.advance(), fell)
    go_on = expired[(rng.random(len(expired)) < cont) & src.can_go_on(expired)]
    src.go_on(go_on)
    drawn = np.setdiff1d(expired, go_on)
    src.draw(np.union1d(drawn, fell))
    restart = np.union1d(fell, drawn) if reset_on_draw else fell
    if len(restart):
        env.set_states(restart, *src.start_states(restart))
    jumps += len(np.setdiff1d(drawn, restart))
    since[np.union1d(drawn, fell)] = 0
    jumped[drawn] = not reset_on_draw
    jumped[fell] = False
env.close()
total = len(falls_after_jump) + len(falls_after_start)
print(f"{mode} continue {cont} reset_on_draw {reset_on_draw}: {total} falls in {n * steps} steps "
      f"({total / (n * steps) * 1000:.1f} per 1k), {jumps} jumps to a new window without reset")
for name, f in (("after a jump", falls_after_jump), ("after a (re)start or going on", falls_after_start)):
    f = np.array(f)
    if len(f):
        print(f"  {name:30s}: {len(f)} falls, steps since: median {np.median(f):.0f}, within 30 steps {int((f <= 30).sum())}")
