"""Session 17 probe: a frozen controller from standing for 10 s while its latent switches every N steps
to the encoding of a random 2-s window of its library (clips by weight, windows uniform), as a
high-level policy that moves from one skill to another would drive it; 32 rollouts per interval.
    python docs/results/2026-12-18/switch_probe.py CKPT_OR_DEFAULT [EVERY,...]"""
import sys

import numpy as np
import torch

from anyskill_cli.eval.rollout import rollout
from anyskill_cli.llc.policy import FrozenLLC, resolve_llc
from anyskill_cli.llc.setup import build_demo_table, make_play_env
from anyskill_cli.motion.library import MotionLibrary

torch.set_num_threads(1)
llc = FrozenLLC.load(resolve_llc(sys.argv[1]))
lib = MotionLibrary.load(llc.motions)
n, steps = 32, 300
for every in [int(e) for e in (sys.argv[2] if len(sys.argv) > 2 else "15,30,60").split(",")]:
    env = make_play_env(llc.config, lib, n, steps, seed=0, num_threads=1)
    table = build_demo_table(lib, float(env.control_dt))
    gen = torch.Generator().manual_seed(0)
    z = [None]

    def act(t, obs):
        if t % every == 0:
            clips, ends = table.sample_latent_sources(n, 60, gen)
            z[0] = llc.encode(table.windows(clips, ends, 60))
        return llc.act(obs["obs"], z[0])

    tr = rollout(env, act, steps, record_qpos=False)
    env.close()
    first = np.nanmedian(tr.first_fall_time()) if tr.fell.any() else float("nan")
    print(f"switch every {every:3d} steps: {int(tr.fell.sum()):2d}/{n} fell, upright {tr.upright_share.mean():.3f}, "
          f"median first fall {first:.1f} s", flush=True)
