"""`anyskill train-llc --motions DIR`: train the low-level controller (CALM-style adversarial imitation)."""

from __future__ import annotations

import argparse
import sys

# The stage config this command reaches (--set reaches every key; tests/test_cli_config_flags.py checks it).
CONFIG = "anyskill_cli.llc.config:TrainLLCConfig"


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "train-llc",
        help="train the low-level controller pi_L(a | s, z) on a motion library (adversarial latent imitation)",
        description="Train the latent-conditioned low-level controller (encoder, actor, critic, conditional "
        "discriminator) with PPO. Writes RUN_DIR/config.json, metrics.jsonl, learning_curves.png and "
        "checkpoints/latest.pt|json. Ctrl-C saves a checkpoint; --resume RUN_DIR continues from it.",
    )
    p.add_argument("--motions", metavar="DIR", help="motion library directory (from `anyskill retarget`)")
    p.add_argument("--config", metavar="TOML", help="config file, e.g. pipelines/llc_cpu.toml or pipelines/llc_paper.toml")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="override any config key, e.g. --set max_updates=2 (repeatable)")
    p.add_argument("--out", metavar="RUN_DIR", help="run directory (default runs/train_llc/<time>)")
    p.add_argument("--resume", metavar="RUN_DIR", help="continue a run from its latest checkpoint (its saved config, "
                   "then --set overrides)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=main)
    return p


def build_config(args: argparse.Namespace):
    """The resolved TrainLLCConfig: defaults < --config < --set (or, with --resume, saved config < --set)."""
    import json

    from anyskill_cli.config import load_config, parse_set
    from anyskill_cli.errors import AnyskillError
    from anyskill_cli.llc.config import TrainLLCConfig

    overrides: dict = dict(parse_set(args.set))
    for key in ("motions", "out"):
        if getattr(args, key):
            overrides[key] = getattr(args, key)
    if args.quiet:
        overrides["progress"] = False
    if args.resume:
        from anyskill_cli.llc.checkpoint import resolve

        meta = resolve(args.resume).with_suffix(".json")
        if not meta.is_file():
            raise AnyskillError(f"--resume {args.resume}: {meta} is missing; pass a train-llc run directory")
        saved = json.loads(meta.read_text())["config"]
        if args.config:
            raise AnyskillError("--resume uses the run's saved config; change settings with --set instead of --config")
        return load_config(TrainLLCConfig, None, {**saved, **overrides, "resume": args.resume})
    if "motions" not in overrides:
        raise AnyskillError("--motions DIR is required (a motion library made by `anyskill retarget CLIPS --out DIR`)")
    return load_config(TrainLLCConfig, args.config, overrides)


def main(args: argparse.Namespace) -> int:
    from anyskill_cli.stages.train_llc import run

    cfg = build_config(args)
    res = run(cfg, argv=["anyskill"] + sys.argv[1:])
    print(res.summary())
    return 130 if res.interrupted else 0
