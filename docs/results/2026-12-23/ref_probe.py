"""Session 26 probe: a fitted controller in its fit's own conditions. N bodies start at the reference
state of clip CLIP at N frames spread over it (as train-llc's fall line does) and follow the clip
under the latent of the window that starts at their current frame, renewed every EVERY steps (the
fit's envs go on along their clip so), for SECONDS; prints each body's first fall (s) and the mean
pose error (m, positions relative to the pelvis in the heading frame) while up.
    python docs/results/2026-12-23/ref_probe.py RUN LIB CLIP N SECONDS [EVERY]"""
import sys

import numpy as np
import torch

from anyskill_cli.envs.interface import ENC_FRAMES
from anyskill_cli.envs.observations import qpos_qvel_from_state
from anyskill_cli.geometry.rotations import axis_rotation
from anyskill_cli.llc import mpc
from anyskill_cli.llc.policy import FrozenLLC
from anyskill_cli.llc.setup import build_demo_table, make_play_env
from anyskill_cli.motion.library import MotionLibrary

a = sys.argv[1:]
policy = FrozenLLC.load(a[0])
lib = MotionLibrary.load(a[1])
k, n, seconds = list(lib.names).index(a[2]), int(a[3]), float(a[4])
every = int(a[5]) if len(a) > 5 else 10
env = make_play_env(policy.config, lib, n, 10_000, 0)
dt = float(env.control_dt)
table = build_demo_table(lib, dt)
frames = int(table.lengths[k])
start = np.array([round((j + 0.5) / n * (frames - 1)) for j in range(n)])
ids = np.arange(n)
env.reset()
env.set_states(ids, *qpos_qvel_from_state(lib.state(np.full(n, k), start * dt)))
steps = int(round(seconds / dt))
fell_at = np.full(n, np.nan)
err, cnt = np.zeros(n), np.zeros(n)


def local(pos):
    r = axis_rotation("z", -mpc.hip_heading(pos))
    return np.einsum("nij,nbj->nbi", r, pos - pos[:, :1])


for t in range(steps):
    if t % every == 0:
        frame = np.minimum(start + t, frames - 1)
        z = policy.encode(table.windows(torch.full((n,), k), torch.from_numpy(frame + ENC_FRAMES - 1), ENC_FRAMES))
    _, _, _, info = env.step(policy.act(env.observe()["obs"], z))
    ref = lib.state(np.full(n, k), np.minimum((start + t + 1) * dt, lib.durations[k])).body_pos
    up = np.isnan(fell_at)
    e = np.sqrt(((local(env.body_states.body_pos) - local(ref)) ** 2).sum(-1)).mean(-1)
    err[up] += e[up]
    cnt[up] += 1
    fell_at[up & info["fallen"]] = (t + 1) * dt
env.close()
print(f"{a[0]} {a[2]}: starts (frames) {start.tolist()}")
print("first fall (s):", " ".join("-" if np.isnan(f) else f"{f:.1f}" for f in fell_at))
print(f"fell {int(np.isfinite(fell_at).sum())}/{n} within {seconds:g} s, {int((fell_at <= 3.0).sum())}/{n} within 3 s; "
      f"pose error while up {np.sum(err) / max(np.sum(cnt), 1):.3f} m")
