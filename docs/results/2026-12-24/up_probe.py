"""How long does a controller stay up on one clip? (session 34) N bodies, STEPS control steps, the
latent following the clip (the window that starts at the body's clip frame, switched every 5 steps,
as `play-llc --latent track`), from the clip's reference state at frames spread over its first half
and from standing at its first frame. Prints, per start kind, the median and each first fall step
(- none), the number fallen, and how far the pelvis went.

    python docs/results/2026-12-24/up_probe.py CKPT LIB CLIP [N [STEPS]]
"""
import sys

import numpy as np
import torch

from anyskill_cli.envs.interface import ENC_FRAMES
from anyskill_cli.envs.observations import qpos_qvel_from_state
from anyskill_cli.llc.policy import FrozenLLC
from anyskill_cli.llc.setup import build_demo_table, make_play_env
from anyskill_cli.motion.library import MotionLibrary


def rollouts(policy, lib, table, k: int, n: int, steps: int, from_clip: bool) -> tuple[np.ndarray, np.ndarray]:
    env = make_play_env(policy.config, lib, n, steps, 0)
    dt, frames = float(env.control_dt), int(table.lengths[k])
    f0 = np.linspace(0, frames // 2, n).astype(int) if from_clip else np.zeros(n, int)
    env.reset()
    if from_clip:
        env.set_states(np.arange(n), *qpos_qvel_from_state(lib.state(np.full(n, k), f0 * dt)))
    start = env.body_states.body_pos[:, 0, :2].copy()
    first = np.full(n, -1)
    obs = env.observe()
    for t in range(steps):
        if t % 5 == 0:
            ends = torch.from_numpy((f0 + t) % frames + ENC_FRAMES - 1)
            with torch.no_grad():
                z = policy.encode(table.windows(torch.full((n,), k), ends, ENC_FRAMES))
        obs, _, _, info = env.step(policy.act(obs["obs"], z))
        fell = np.asarray(info["fallen"], bool) & (first < 0)
        first[fell] = t
    went = np.linalg.norm(env.body_states.body_pos[:, 0, :2] - start, axis=-1)
    env.close()
    return first, went


def main() -> None:
    ckpt, motions, clip = sys.argv[1:4]
    n = int(sys.argv[4]) if len(sys.argv) > 4 else 16
    steps = int(sys.argv[5]) if len(sys.argv) > 5 else 300
    torch.set_num_threads(1)
    policy, lib = FrozenLLC.load(ckpt), MotionLibrary.load(motions)
    table = build_demo_table(lib, 1.0 / lib.fps)
    k = list(lib.names).index(clip)
    for kind in ("clip", "standing"):
        first, went = rollouts(policy, lib, table, k, n, steps, kind == "clip")
        up = np.where(first < 0, steps, first)
        print(f"{ckpt} {clip} from {kind:8s}: median up {np.median(up) / 30:.2f} s, mean {up.mean() / 30:.2f} s, "
              f"fell {int((first >= 0).sum())} of {n}; first falls " + " ".join("-" if f < 0 else str(f) for f in first)
              + f"; went {np.median(went):.2f} m (median)", flush=True)


if __name__ == "__main__":
    main()
