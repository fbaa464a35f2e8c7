"""Which 2-s windows the balance teacher performs from their reference state and from standing.

    python docs/results/2026-12-23/reachable_probe.py LIB [STRIDE]

Per clip: windows (first frames every STRIDE = 10), how many the teacher follows for 2 s without
falling from the reference state ('balanced'), from the standing start ('from standing'), both.
"""

from __future__ import annotations

import sys

import numpy as np

from anyskill_cli.envs.config import EnvConfig
from anyskill_cli.envs.interface import ENC_FRAMES
from anyskill_cli.envs.mujoco_env import make_mujoco_env
from anyskill_cli.llc import balance
from anyskill_cli.motion.library import MotionLibrary


def main() -> None:
    lib = MotionLibrary.load(sys.argv[1])
    stride = int(sys.argv[2]) if len(sys.argv) > 2 else 10
    env = make_mujoco_env(EnvConfig(num_envs=64, num_threads=1, terminate=False, init_ref_prob=0.0, init_fall_prob=0.0,
                                    recovery_episode_prob=0.0), lib)
    gains = balance.BalanceGains(kh=5.0)  # llc_cpu.toml's teacher_kh; kp, kd the defaults
    dt = float(env.control_dt)
    grids = [np.arange(0, max(int(lib.num_frames[k]) - ENC_FRAMES, 0) + 1, stride) for k in range(lib.num_clips)]
    pairs = np.array([(k, f) for k, g in enumerate(grids) for f in g], dtype=np.int64)
    env.reset()
    ref = ~balance.teacher_falls(env, lib, dt, gains, pairs)
    stand = ~balance.teacher_falls(env, lib, dt, gains, pairs, from_standing=True)
    env.close()
    print(f"{'clip':24s} windows balanced from-standing both")
    for k, name in enumerate(lib.names):
        m = pairs[:, 0] == k
        print(f"{name:24s} {m.sum():7d} {ref[m].sum():8d} {stand[m].sum():13d} {(ref & stand)[m].sum():4d}")
    print(f"{'all':24s} {len(pairs):7d} {ref.sum():8d} {stand.sum():13d} {(ref & stand).sum():4d}")


if __name__ == "__main__":
    main()
