"""Session 41: would an update run faster with the discriminator and encoder terms computed in a
second thread, beside PPO's own forward and backward (each part on one torch thread), than with
both in turn on two? One prepared batch (llc_cpu.toml, the bench library), its 16 minibatches
timed three ways, alternating: serial on two torch threads, serial on one, and the two parts in
two Python threads on one torch thread each. Then the gradients of one minibatch, serial and
concurrent, compared.

    python docs/results/2026-12-25/concurrent_probe.py
"""
import argparse, tempfile, torch, time, statistics
from concurrent.futures import ThreadPoolExecutor
from anyskill_cli.bench.llc import ROOT, _library
from anyskill_cli.config import load_config
from anyskill_cli.llc.config import TrainLLCConfig
from anyskill_cli.llc.setup import build_demo_table, make_llc_env
from anyskill_cli.llc.trainer import Trainer
from anyskill_cli.motion.library import MotionLibrary
from anyskill_cli.rl import ppo
motions = _library(argparse.Namespace(motions=None), tempfile.mkdtemp())
cfg = load_config(TrainLLCConfig, ROOT / "pipelines" / "llc_cpu.toml", dict(motions=motions, actor_init="zero"))
torch.set_num_threads(2)
lib = MotionLibrary.load(motions); env = make_llc_env(cfg, lib)
tr = Trainer(cfg, env, build_demo_table(lib, float(env.control_dt)))
for _ in range(2): tr.update()
ro, m = tr.rollout(); batch = tr._prepare(ro, m)
tr._in_update = True
params = [p for g in tr.opt.param_groups for p in g["params"]]
pool = ThreadPoolExecutor(1)
def part_a(idx):
    z = tr.encode_sources(batch["src_clip"][idx], batch["src_end"][idx])
    obs_n = batch["obs_n"][idx]
    mean = tr.actor(obs_n, z)
    logp = tr.actor.log_prob(mean, batch["actions"][idx]); v = tr._values(obs_n, z)
    a, _ = ppo.ppo_actor_loss(logp, batch["old_logp"][idx], batch["adv"][idx], 0.2, batch["stochastic"][idx])
    c = ppo.value_loss(v, batch["old_values"][idx], batch["targets"][idx], 0.2)
    loss = a + 5 * c + 10 * ppo.bound_loss(mean)
    loss.backward(inputs=params)
    return z
def part_b(idx, z=None):
    if z is None:
        with torch.no_grad():
            z = tr.encode_sources(batch["src_clip"][idx], batch["src_end"][idx])
    e, terms = tr._disc_terms(batch, idx, z)
    e.backward(inputs=params)
def serial(idx):
    z = part_a(idx); part_b(idx, z.detach())
def concurrent(idx):
    f = pool.submit(part_b, idx)
    part_a(idx); f.result()
T = {"serial2": [], "serial1": [], "conc1": []}
idxs = [torch.randperm(2048)[:512] for _ in range(16)]
for r in range(5):
    for name in T:
        torch.set_num_threads(1 if name.endswith("1") else 2)
        fn = serial if name.startswith("serial") else concurrent
        t = time.perf_counter()
        for idx in idxs:
            tr.opt.zero_grad(set_to_none=True); fn(idx)
        T[name].append(time.perf_counter() - t)
print({k: round(statistics.median(v), 3) for k, v in T.items()})
# check equality of grads serial vs concurrent at 1 thread
torch.set_num_threads(1)
g = {}
for name, fn in (("s", serial), ("c", concurrent)):
    tr.gen.manual_seed(3); tr._disc_steps = 0
    tr.opt.zero_grad(set_to_none=True); fn(idxs[0])
    g[name] = [p.grad.clone() if p.grad is not None else None for p in params]
print("max grad diff", max(float((a - b).abs().max()) for a, b in zip(g["s"], g["c"]) if a is not None))
env.close()
