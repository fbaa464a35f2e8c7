"""Session 14 probe: replay every clip of a library from its first frame with the PD servos alone and
with the balance teacher (clip targets plus ankle feedback), up to 10 s; which clips stay up.
    python docs/results/2026-12-18/teacher_library_probe.py runs/lib_cmu"""
import sys

import numpy as np

from anyskill_cli.envs.config import EnvConfig
from anyskill_cli.envs.mujoco_env import make_mujoco_env
from anyskill_cli.envs.observations import qpos_qvel_from_state
from anyskill_cli.humanoid import spec
from anyskill_cli.llc import balance
from anyskill_cli.motion.library import MotionLibrary

lib = MotionLibrary.load(sys.argv[1])
dt, n = 1 / 30, lib.num_clips
ids = np.arange(n)
horizon = np.minimum(lib.durations, 10.0)
for feedback in (False, True):
    env = make_mujoco_env(EnvConfig(num_envs=n, num_threads=2, terminate=False, init_ref_prob=0.0, init_fall_prob=0.0,
                                    recovery_episode_prob=0.0), lib)
    env.reset()
    env.set_states(ids, *qpos_qvel_from_state(lib.state(ids, np.zeros(n))))
    fell_at = np.full(n, -1.0)
    for t in range(int(horizon.max() / dt)):
        pose = lib.state(ids, np.minimum((t + 1) * dt, lib.durations)).dof_pos
        target = balance.balance_targets(pose, env.body_states, balance.BalanceGains()) if feedback else pose
        fell = env.step(spec.pose_action(target))[3]["fallen"]
        new = fell & (fell_at < 0) & ((t + 1) * dt <= horizon)
        fell_at[new] = (t + 1) * dt
    env.close()
    print("teacher" if feedback else "servos only", f": {int((fell_at < 0).sum())}/{n} clips up to their end (or 10 s)")
    if feedback:
        for k in range(n):
            print(f"  {lib.names[k]:24s} {lib.durations[k]:5.1f} s  " + ("up" if fell_at[k] < 0 else f"fell at {fell_at[k]:.1f} s"))
