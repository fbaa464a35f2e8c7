"""Session 14 probe: the balance teacher (clip PD targets, one frame per step, plus ankle feedback) from
the standing pose, on 8 windows spread over each of a library's gesture clips, for 10 s.
    python docs/results/2026-12-18/teacher_windows_probe.py anyskill_cli/data/llc_default/motions
Prints falls and each window's lowest pelvis height."""
import sys

import numpy as np

from anyskill_cli.envs.config import EnvConfig
from anyskill_cli.envs.mujoco_env import make_mujoco_env
from anyskill_cli.humanoid import spec
from anyskill_cli.llc import balance
from anyskill_cli.motion.library import MotionLibrary

lib = MotionLibrary.load(sys.argv[1])
dt = 1 / 30
for name in ("squat", "raise_arms", "wave"):
    k = list(lib.names).index(name)
    n_frames = int(np.floor(lib.durations[k] / dt + 1e-6)) + 1
    ends = np.round(59 + (np.arange(8) + 0.5) / 8 * (n_frames - 1 - 59)).astype(int)
    firsts = ends - 59
    env = make_mujoco_env(EnvConfig(num_envs=8, num_threads=1, terminate=False, init_ref_prob=0.0, init_fall_prob=0.0,
                                    recovery_episode_prob=0.0, random_heading=False), lib)
    env.reset()
    fell, low = np.zeros(8, bool), np.full(8, 9.0)
    for t in range(300):
        pose = lib.state(np.full(8, k), np.minimum(firsts + t + 1, n_frames - 1) * dt).dof_pos
        target = balance.balance_targets(pose, env.body_states, balance.BalanceGains())
        fell |= env.step(spec.pose_action(target))[3]["fallen"]
        low = np.minimum(low, env.body_states.body_pos[:, 0, 2])
    env.close()
    print(f"{name:10s} fell {int(fell.sum())}/8  pelvis min {np.round(low, 2).tolist()}  (windows from frames {firsts.tolist()})")
