"""Session 32: does a support band (`teacher_sole_band`) let the balance teacher follow more clips?

    python docs/results/2026-12-24/band_probe.py LIB SECONDS BAND [BAND ...]

Per clip, of 8 starts spread over it (the reference state there), how many the balance teacher
(llc_cpu.toml's gains: kp 6, kd 1, kh 5) falls from following the clip for SECONDS, per band.
"""

from __future__ import annotations

import sys

from anyskill_cli.envs.config import EnvConfig
from anyskill_cli.envs.mujoco_env import make_mujoco_env
from anyskill_cli.llc import balance
from anyskill_cli.motion.library import MotionLibrary


def main() -> None:
    lib = MotionLibrary.load(sys.argv[1])
    seconds, bands = float(sys.argv[2]), [float(b) for b in sys.argv[3:]]
    env = make_mujoco_env(EnvConfig(num_envs=64, num_threads=1, terminate=False, init_ref_prob=0.0, init_fall_prob=0.0,
                                    recovery_episode_prob=0.0), lib)
    dt = float(env.control_dt)
    env.reset()
    per = 8
    falls = [balance.clip_falls(env, lib, dt, balance.BalanceGains(kh=5.0, band=b), per, round(seconds / dt))
             for b in bands]
    env.close()
    print(f"falls of {per} starts following each clip for {seconds:g} s, per band (m)")
    print(f"{'clip':24s} " + " ".join(f"{b:6g}" for b in bands))
    for k, name in enumerate(lib.names):
        print(f"{name:24s} " + " ".join(f"{f[k]:6d}" for f in falls))
    print(f"{'all':24s} " + " ".join(f"{f.sum():6d}" for f in falls) + f"   of {per * lib.num_clips}")
    print(f"{'clips with most fallen':24s} " + " ".join(f"{(f >= per // 2).sum():6d}" for f in falls))


if __name__ == "__main__":
    main()
