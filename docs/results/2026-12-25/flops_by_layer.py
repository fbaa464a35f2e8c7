"""Session 39: the floating-point work of one train-llc update's minibatches (llc_cpu.toml, the bench
library), by matrix-product shape and by the layer it belongs to (the discriminator's first layer
reads 1,282 columns, the encoder's 7,500, the actor's 287 and the critic's 255).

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
layers: collections.Counter = collections.Counter()
for (op, shapes), flop in by_shape.items():
    dims = {d for s in shapes for d in s}
    name = next((n for w, n in ((7500, "encoder, first layer"), (1282, "discriminator, first layer"),
                                (287, "actor, first layer"), (255, "critic, first layer")) if w in dims), "other layers")
    layers[name] += flop
print(f"GFLOP per update: {total / 1e9:.1f}")
for name, flop in layers.most_common():
    print(f"  {flop / 1e9:6.1f}  {flop / total:5.3f}  {name}")
print("largest products:")
for (op, shapes), flop in by_shape.most_common(8):
    print(f"  {flop / 1e9:6.2f}  {flop / total:5.3f}  {op} {shapes}")
