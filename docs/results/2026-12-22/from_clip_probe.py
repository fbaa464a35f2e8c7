"""Session 20 probe (docs/results/2026-12-22): does a walk controller fitted by DAgger walk from
where its fit started its bodies (the walk's reference state at random frames of its first half)
rather than from standing? N bodies, STEPS control steps, the latent following the clip (the window
that starts at the body's clip frame, switched every 5 steps, as `play-llc --latent track`).
Prints the step of each body's first fall (- if none) and how far it went, and (session 22) the mean
distance of the hands and feet from the clip's (relative to the root, heading frame; train-llc's
`track/key_error_m`) over the bodies still up after 5, 10, 20 and 30 steps.
    python docs/results/2026-12-22/from_clip_probe.py RUN MOTIONS [N] [STEPS] [standing]"""
import sys

import numpy as np
import torch

from anyskill_cli.envs.interface import ENC_FRAMES
from anyskill_cli.envs.observations import AMP_KEY_POS, qpos_qvel_from_state
from anyskill_cli.llc.policy import FrozenLLC
from anyskill_cli.llc.setup import build_demo_table, make_play_env
from anyskill_cli.motion.library import MotionLibrary

run, motions = sys.argv[1], sys.argv[2]
n = int(sys.argv[3]) if len(sys.argv) > 3 else 8
steps = int(sys.argv[4]) if len(sys.argv) > 4 else 150
standing = len(sys.argv) > 5 and sys.argv[5] == "standing"
policy = FrozenLLC.load(run)
lib = MotionLibrary.load(motions)
k = list(lib.names).index("walk")
env = make_play_env(policy.config, lib, n, steps, 0)
dt = float(env.control_dt)
table = build_demo_table(lib, dt)
frames = int(table.lengths[k])
rng = np.random.default_rng(1)
f0 = np.zeros(n, int) if standing else rng.integers(0, frames // 2, n)
env.reset()
ids = np.arange(n)
if not standing:
    env.set_states(ids, *qpos_qvel_from_state(lib.state(np.full(n, k), f0 * dt)))
start = env.body_states.body_pos[:, 0, :2].copy()
first = np.full(n, -1)
errors = np.zeros((steps, n))
obs = env.observe()
for t in range(steps):
    if t % 5 == 0:
        ends = torch.from_numpy(np.minimum(f0 + t, frames - 1) + ENC_FRAMES - 1)
        with torch.no_grad():
            z = policy.encode(table.windows(torch.full((n,), k), ends, ENC_FRAMES))
    obs, _, _, info = env.step(policy.act(obs["obs"], z))
    fell = np.asarray(info["fallen"], bool) & (first < 0)
    first[fell] = t
    ref = table.data[int(table.starts[k]) + np.minimum(f0 + t + 1, frames - 1)].numpy()[:, AMP_KEY_POS]
    errors[t] = np.linalg.norm((obs["amp"][:, AMP_KEY_POS] - ref).reshape(n, -1, 3), axis=-1).mean(axis=-1)
went = np.linalg.norm(env.body_states.body_pos[:, 0, :2] - start, axis=-1)
print("first falls:", " ".join("-" if f < 0 else str(f) for f in first), "| went",
      " ".join(f"{d:.2f}" for d in went), "m | fell", int((first >= 0).sum()), "of", n)
up = [(t, (first < 0) | (first >= t)) for t in (5, 10, 20, 30) if t <= steps]
print("hand/foot error (m) of the bodies still up:", " | ".join(
    f"step {t}: {errors[t - 1][alive].mean():.3f} ({alive.sum()} up)" for t, alive in up if alive.any()))
env.close()
