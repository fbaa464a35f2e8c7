"""Session 23: where the balance teacher falls in the fit's round 0 (teacher acting, 64 envs, 300 steps,
holds U[5, 30), going on along the clip with probability CONTINUE, windows from the balanced set or
all, a new window jumped to where the body stands, to the nearest of 8 drawn, or restarted at its
reference state): falls by the steps since the env's last jump to a new window (no reset) or restart.
    python docs/results/2026-12-22/teacher_falls_probe.py LIB balanced|all CONTINUE [jump|nearest|restart]"""
import sys

import numpy as np
import torch

from anyskill_cli.envs.config import EnvConfig
from anyskill_cli.envs.mujoco_env import make_mujoco_env
from anyskill_cli.humanoid import spec
from anyskill_cli.llc import balance, teacher
from anyskill_cli.llc.setup import build_demo_table
from anyskill_cli.motion.library import MotionLibrary

lib = MotionLibrary.load(sys.argv[1])
mode, cont = sys.argv[2], float(sys.argv[3])
redraw = sys.argv[4] if len(sys.argv) > 4 else "jump"
reset_on_draw = redraw == "restart"
n, steps, dt = 64, 300, 1 / 30
gains = balance.BalanceGains(kh=5.0)
env = make_mujoco_env(EnvConfig(num_envs=n, num_threads=1, terminate=False, init_ref_prob=0.0, init_fall_prob=0.0,
                                recovery_episode_prob=0.0), lib)
table = build_demo_table(lib, dt)
windows = balance.balanced_windows(env, lib, dt, gains, 10) if mode == "balanced" else None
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
    act = spec.pose_action(balance.balance_targets(balance.height_targets(pose, st.body_pos[:, 0, 2], ref_pelvis, gains.kh),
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
    if redraw == "nearest" and len(drawn):  # the closest in joint angles of K windows drawn
        k = int(sys.argv[5]) if len(sys.argv) > 5 else 8
        c, e = windows.sample(table, len(drawn) * k, src.gen) if windows else table.sample_latent_sources(len(drawn) * k, 60, src.gen)
        first = np.maximum(e.numpy() - 59, 0)
        pose = lib.state(c.numpy(), first * dt).dof_pos.reshape(len(drawn), k, -1)
        pick = np.arange(len(drawn)) * k + ((pose - env.backend.qpos_qvel()[0][drawn, None, 7:]) ** 2).sum(-1).argmin(1)
        t = torch.from_numpy(drawn)
        src.clip[t], src.end[t], src.frame[drawn] = c[pick], e[pick], first[pick]
    restart = np.union1d(fell, drawn) if reset_on_draw else fell
    if len(restart):
        env.set_states(restart, *src.start_states(restart))
    jumps += len(np.setdiff1d(drawn, restart))
    since[np.union1d(drawn, fell)] = 0
    jumped[drawn] = not reset_on_draw
    jumped[fell] = False
env.close()
total = len(falls_after_jump) + len(falls_after_start)
print(f"{mode} continue {cont} redraw {redraw}: {total} falls in {n * steps} steps "
      f"({total / (n * steps) * 1000:.1f} per 1k), {jumps} jumps to a new window without reset")
for name, f in (("after a jump", falls_after_jump), ("after a (re)start or going on", falls_after_start)):
    f = np.array(f)
    if len(f):
        print(f"  {name:30s}: {len(f)} falls, steps since: median {np.median(f):.0f}, within 30 steps {int((f <= 30).sum())}")
