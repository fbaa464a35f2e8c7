"""Session 20 probe (docs/results/2026-12-22): the walk labels of one teacher round (saved by
`heldout_probe.py` with SAVE) fitted in several ways, each from the same fresh actor and encoder,
on three envs in four; prints the held-out envs' walk MSE beside the training rows'.
    python docs/results/2026-12-22/fit_variants.py DATA.pt MOTIONS [STEPS]"""
import sys

import torch

from anyskill_cli.config import load_config
from anyskill_cli.llc import losses as L
from anyskill_cli.llc.config import TrainLLCConfig
from anyskill_cli.llc.setup import build_demo_table, make_llc_env
from anyskill_cli.llc.trainer import Trainer
from anyskill_cli.motion.library import MotionLibrary

data = torch.load(sys.argv[1])
lib = MotionLibrary.load(sys.argv[2])
steps = int(sys.argv[3]) if len(sys.argv) > 3 else 3000
cfg = load_config(TrainLLCConfig, "pipelines/llc_cpu.toml", dict(num_envs=4, seed=1, threads=2))
obs, clips, ends, target = data["obs"], data["clips"], data["ends"], data["target"]
n = data["num_envs"]
held = torch.arange(len(obs)) % n % 4 == 0
walk = clips == list(lib.names).index("walk")
tr = torch.nonzero(~held).squeeze(1)


def fit(name, noise=0.0, decay=0.0, hidden_z=False):
    env = make_llc_env(cfg, lib, 4)
    torch.manual_seed(0)
    trainer = Trainer(cfg, env, build_demo_table(lib, float(env.control_dt)))
    env.close()
    gen = torch.Generator().manual_seed(0)
    params = [*trainer.actor.parameters(), *trainer.encoder.parameters()]
    opt = torch.optim.AdamW(params, lr=cfg.imitate_lr, weight_decay=decay) if decay else torch.optim.Adam(params, lr=cfg.imitate_lr)
    e = torch.full_like(ends, 59) if hidden_z else ends  # hidden_z: every window of a clip its first: z names the clip
    for _ in range(steps):
        i = tr[torch.randint(0, len(tr), (512,), generator=gen)]
        z = trainer.encode_sources(clips[i], e[i])
        o = obs[i] + noise * torch.randn(obs[i].shape, generator=gen) if noise else obs[i]
        loss = (trainer.actor(o, z) - target[i]).pow(2).mean() + cfg.enc_uniform_coef * L.uniformity_loss(z)
        opt.zero_grad()
        loss.backward()
        opt.step()
    with torch.no_grad():
        def mse(rows):
            return float((trainer.actor(obs[rows], trainer.encode_sources(clips[rows], e[rows])) - target[rows]).pow(2).mean())
        print(f"{name:32s} train walk {mse(~held & walk):.5f} | held-out walk {mse(held & walk):.5f} idle {mse(held & ~walk):.5f}",
              flush=True)


print(f"walk labels' variance {float(target[walk].var(0).mean()):.5f}, {int(walk.sum())} walk rows")
fit("as the fit")
fit("state noise 0.3 (normalised units)", noise=0.3)
fit("weight decay 0.01", decay=0.01)
fit("one window per clip (z: the clip)", hidden_z=True)
fit("state noise 1.0", noise=1.0)
