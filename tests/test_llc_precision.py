"""precision (train-llc): the update's encoder, critic and discriminator in bf16, the actor in fp32."""

from __future__ import annotations

import math

import pytest
import torch

from anyskill_cli import config as C

TOY = {"num_envs": 4, "horizon": 8, "enc_hidden": [32], "style_hidden": [16], "style_dim": 8, "actor_hidden": [64],
       "critic_hidden": [16], "disc_hidden": [16], "latent_dim": 16, "actor_init": "zero", "epochs": 1, "minibatch": 16,
       "disc_minibatch": 8, "threads": 1}


def test_auto_is_bf16_only_where_the_cpu_computes_it(monkeypatch):
    assert C.resolve_precision("fp32", torch.device("cpu")) == "fp32"
    assert C.resolve_precision("bf16", torch.device("cpu")) == "bf16"
    for native, want in ((True, "bf16"), (False, "fp32")):
        monkeypatch.setattr(C, "cpu_has_bf16", lambda native=native: native)
        assert C.resolve_precision("auto", torch.device("cpu")) == want


def _trainer(lib, precision: str):
    from anyskill_cli.envs.config import EnvConfig
    from anyskill_cli.envs.mujoco_env import make_mujoco_env
    from anyskill_cli.llc.config import TrainLLCConfig
    from anyskill_cli.llc.setup import build_demo_table
    from anyskill_cli.llc.trainer import Trainer

    cfg = C.load_config(TrainLLCConfig, None, dict(TOY, precision=precision))
    env = make_mujoco_env(EnvConfig(num_envs=4, num_threads=1, init_fall_prob=0.0), lib)
    return Trainer(cfg, env, build_demo_table(lib, 1 / 30)), env


def _dtypes(trainer) -> dict[str, set]:
    """The output dtypes each network's first layer produced, recorded by forward hooks."""
    seen: dict[str, set] = {}
    for name, net in trainer.networks().items():
        first = next(m for m in net.modules() if isinstance(m, torch.nn.Linear))
        first.register_forward_hook(lambda m, i, o, name=name: seen.setdefault(name, set()).add(o.dtype))
    return seen


@pytest.mark.parametrize("precision", ["fp32", "bf16"])
def test_bf16_runs_the_updates_encoder_critic_and_discriminator_in_bf16_and_nothing_else(bundled_library, precision):
    from anyskill_cli.motion.library import MotionLibrary

    trainer, env = _trainer(MotionLibrary.load(bundled_library), precision)
    try:
        seen = _dtypes(trainer)
        trainer.rollout()  # acting and drawing latents: fp32 in both
        assert seen == {"actor": {torch.float32}, "encoder": {torch.float32}}, seen
        seen.clear()
        metrics = trainer.update()
    finally:
        env.close()
    low = {torch.bfloat16} if precision == "bf16" else {torch.float32}
    # the update's own rollout acts in fp32 too, so the encoder is seen in both when bf16
    assert seen["actor"] == {torch.float32}, seen
    assert seen["critic"] == low and seen["discriminator"] == low and low <= seen["encoder"], seen
    assert all(math.isfinite(metrics[k]) for k in ("loss/disc", "loss/critic", "loss/actor", "reward/disc")), metrics
    for net in trainer.networks().values():  # the weights stay fp32
        assert all(p.dtype == torch.float32 for p in net.parameters())


def test_bf16_changes_the_first_updates_losses_by_rounding_only(bundled_library):
    """Same seed, same rollout (the actor acts in fp32): the first update's losses agree to 1%
    (measured: to 0.1%)."""
    from anyskill_cli.motion.library import MotionLibrary

    lib = MotionLibrary.load(bundled_library)
    out = {}
    for precision in ("fp32", "bf16"):
        trainer, env = _trainer(lib, precision)
        try:
            out[precision] = trainer.update()
        finally:
            env.close()
    a, b = out["fp32"], out["bf16"]
    for k in ("loss/disc", "loss/grad_penalty", "loss/critic", "reward/disc", "value/return_mean", "loss/enc_uniformity"):
        assert abs(a[k] - b[k]) <= 0.01 * abs(a[k]) + 1e-3, (k, a[k], b[k])


def _weight_casts(trainer, run) -> dict[int, int]:
    """How many times `run()` casts each encoder, critic and discriminator weight to bf16."""
    from torch.utils._python_dispatch import TorchDispatchMode

    weights = {p.data_ptr() for name, net in trainer.networks().items() if name != "actor" for p in net.parameters()}
    counts: dict[int, int] = {}

    class Casts(TorchDispatchMode):
        def __torch_dispatch__(self, func, types, args=(), kwargs=None):
            kwargs = kwargs or {}
            if func is torch.ops.aten._to_copy.default and kwargs.get("dtype") == torch.bfloat16:
                ptr = args[0].data_ptr()
                if ptr in weights:
                    counts[ptr] = counts.get(ptr, 0) + 1
            return func(*args, **kwargs)

    with Casts():
        run()
    return counts


def test_bf16_casts_each_weight_once_per_minibatch(bundled_library, monkeypatch):
    """The encoder runs two or three times in a minibatch and the discriminator twice; autocast's
    cache, kept for the whole minibatch (Trainer._one_cast), casts each weight once there, and once
    for the rewards and values before the minibatches. Without it, each pass casts again."""
    import contextlib

    from anyskill_cli.motion.library import MotionLibrary

    lib = MotionLibrary.load(bundled_library)
    minibatches = TOY["epochs"] * (TOY["num_envs"] * TOY["horizon"] // TOY["minibatch"])
    out, casts = {}, {}
    for cached in (True, False):
        trainer, env = _trainer(lib, "bf16")
        if not cached:
            monkeypatch.setattr(trainer, "_one_cast", contextlib.nullcontext)
        try:
            casts[cached] = _weight_casts(trainer, lambda: out.__setitem__(cached, trainer.update()))
        finally:
            env.close()
    assert casts[True] and max(casts[True].values()) == 1 + minibatches, casts[True]
    assert max(casts[False].values()) > 1 + minibatches, casts[False]
    for k in ("loss/disc", "loss/grad_penalty", "loss/critic", "reward/disc", "loss/enc_uniformity"):
        a, b = out[True][k], out[False][k]
        assert abs(a - b) <= 1e-3 * abs(b) + 1e-5, (k, a, b)
