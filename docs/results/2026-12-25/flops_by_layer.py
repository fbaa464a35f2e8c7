"""Session 39: the floating-point work of one train-llc update's minibatches (llc_cpu.toml, the bench
library), by matrix-product shape and by the layer it belongs to (a first layer is told by its width:
the discriminator's reads 1,282 columns, the encoder's 7,500 (2,500 at stride 3), the critic's 287
and the actor's 255).

    python docs/results/2026-12-25/flops_by_layer.py [KEY=VALUE ...]   (settings as with --set)
"""
import argparse
import collections
import sys
import tempfile

import torch
from torch.utils._python_dispatch import TorchDispatchMode
from torch.utils.flop_counter import flop_registry

from anyskill_cli.bench.llc import ROOT, _library
from anyskill_cli.config import load_config, parse_set
from anyskill_cli.llc.config import TrainLLCConfig
from anyskill_cli.llc.setup import build_demo_table, make_llc_env
from anyskill_cli.llc.trainer import Trainer
from anyskill_cli.motion.library import MotionLibrary

motions = _library(argparse.Namespace(motions=None), tempfile.mkdtemp())
cfg = load_config(TrainLLCConfig, ROOT / "pipelines" / "llc_cpu.toml", dict(parse_set(sys.argv[1:]), motions=motions))
torch.set_num_threads(2)
lib = MotionLibrary.load(motions)
env = make_llc_env(cfg, lib)
trainer = Trainer(cfg, env, build_demo_table(lib, float(env.control_dt)))
trainer.update()  # the replay buffer filled as in a running update
by_shape: collections.Counter = collections.Counter()


class Count(TorchDispatchMode):
    def __torch_dispatch__(self, func, types, args=(), kwargs=None):
        kwargs = kwargs or {}
        out = func(*args, **kwargs)
        formula = flop_registry.get(func._overloadpacket)
        if formula is not None:
            shapes = tuple(tuple(a.shape) for a in args if isinstance(a, torch.Tensor))
            by_shape[(str(func._overloadpacket), shapes)] += formula(*args, **kwargs, out_val=out)
        return out


ro, metrics = trainer.rollout()
batch = trainer._prepare(ro, metrics)
with Count():
    trainer._optimise(batch)
env.close()
total = sum(by_shape.values())
widths = {name: net.in_features for name, net in (("encoder", trainer.encoder.net[0]), ("discriminator", trainer.disc.trunk[0]),
                                                  ("actor", trainer.actor.net[0]), ("critic", trainer.critic.net[0]))}
layers: collections.Counter = collections.Counter()
for (op, shapes), flop in by_shape.items():
    dims = {d for s in shapes for d in s}
    name = next((f"{n}, first layer" for n, w in widths.items() if w in dims), "other layers")
    layers[name] += flop
print(f"GFLOP per update: {total / 1e9:.1f}")
for name, flop in layers.most_common():
    print(f"  {flop / 1e9:6.1f}  {flop / total:5.3f}  {name}")
print("largest products:")
for (op, shapes), flop in by_shape.most_common(8):
    print(f"  {flop / 1e9:6.2f}  {flop / total:5.3f}  {op} {shapes}")
