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
    p.add_argument("--overwrite", action="store_true", help="replace the run already in --out (default: refuse)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=main)
    return p


def build_config(args: argparse.Namespace):
    """The resolved TrainLLCConfig: defaults < --config < --set (or, with --resume, saved config < --set)."""
    from anyskill_cli.config import parse_set
    from anyskill_cli.stages.train_llc import build_config as resolve

    overrides: dict = dict(parse_set(args.set))
    for key in ("motions", "out"):
        if getattr(args, key):
            overrides[key] = getattr(args, key)
    if args.quiet:
        overrides["progress"] = False
    if args.overwrite:
        overrides["overwrite"] = True
    return resolve(args.config, overrides, args.resume or "")


def main(args: argparse.Namespace) -> int:
    from anyskill_cli.stages.train_llc import run

    cfg = build_config(args)
    res = run(cfg, argv=["anyskill"] + sys.argv[1:])
    print(res.summary())
    return 130 if res.interrupted else 0
