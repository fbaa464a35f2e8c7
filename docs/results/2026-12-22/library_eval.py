"""Session 23: one controller played on a library (held: `--latent spread`; tracked: `--latent track`),
summarised per clip, with the clips the balance teacher performs at least one window of apart from
the rest (`balance.balanced_windows`, teacher_kh 5 as in llc_cpu.toml).
    python docs/results/2026-12-22/library_eval.py LIB RUN/play_spread RUN/play_track"""
import json
import sys

import numpy as np

from anyskill_cli.envs.config import EnvConfig
from anyskill_cli.envs.mujoco_env import make_mujoco_env
from anyskill_cli.llc import balance
from anyskill_cli.motion.library import MotionLibrary

lib = MotionLibrary.load(sys.argv[1])
held, tracked = (json.load(open(f"{d}/eval_info.json")) for d in sys.argv[2:4])
env = make_mujoco_env(EnvConfig(num_envs=64, num_threads=1, terminate=False, init_ref_prob=0.0, init_fall_prob=0.0,
                                recovery_episode_prob=0.0), lib)
windows = balance.balanced_windows(env, lib, 1 / 30, balance.BalanceGains(kh=5.0), 10)
env.close()
per = held["envs_per_clip"]
f = lambda x: "   -" if x is None else f"{x:4.2f}"  # noqa: E731
print(f"{'clip':24s} {'windows':>8s}  held: fell acc  js   pe    | tracked: fell  js   pe")
groups = {True: [], False: []}
for k, name in enumerate(lib.names):
    h, t = held["per_clip"][name], tracked["per_clip"][name]
    ok = windows.ok[k]
    groups[bool(ok.any())].append((h, t))
    print(f"{name:24s} {int(ok.sum()):3d}/{len(ok):3d}        {h['falls']}/{per}  {h['accuracy']:.2f} {f(h['joint_speed_ratio'])} "
          f"{h['pose_error']:.3f} |          {t['falls']}/{per}  {f(t['joint_speed_ratio'])} {t['pose_error']:.3f}")
print(f"retrieval: held {held['retrieval']['accuracy']:.3f}, tracked {tracked['retrieval']['accuracy']:.3f} "
      f"(chance {held['retrieval']['chance']:.3f})")
for g, rows in groups.items():
    if not rows:
        continue
    hf = sum(h["falls"] for h, _ in rows)
    tf = sum(t["falls"] for _, t in rows)
    up = sum(h["falls"] == 0 for h, _ in rows)
    js = [h["joint_speed_ratio"] for h, _ in rows if h["joint_speed_ratio"] is not None]
    print(f"{'clips with a balanced window' if g else 'clips without one':30s}: {len(rows)} clips, held fell {hf}/{len(rows) * per}, "
          f"tracked fell {tf}/{len(rows) * per}, clips with no held fall {up}, held joint speed median x{np.median(js):.2f}")
