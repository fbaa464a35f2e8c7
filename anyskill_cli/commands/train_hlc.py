"""`anyskill train-hlc --llc RUN --text "..."`: train a high-level policy for an instruction."""

from __future__ import annotations

import argparse
import sys

# The stage config this command reaches (--set reaches every key; tests/test_cli_config_flags.py checks it).
CONFIG = "anyskill_cli.hlc.config:TrainHLCConfig"


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "train-hlc",
        help="train a high-level policy that follows a text, rewarded by image-text similarity of rendered frames",
        description="Train pi_H(z | s) with PPO: its latents drive a frozen low-level controller for 5 control "
        "steps each, the characters are rendered with the training camera and scored against the text by the "
        "reward model. Writes RUN_DIR/config.json, metrics.jsonl, learning_curves.png, checkpoints/latest|best, "
        "and at the end RUN_DIR/play/ (motion files, captioned videos, contact sheets, state checks). Ctrl-C "
        "saves; --resume RUN_DIR continues bit for bit.",
    )
    p.add_argument("--llc", metavar="RUN", help="train-llc run directory or checkpoint (frozen), or 'default'")
    p.add_argument("--text", dest="texts", action="append", metavar="TEXT",
                   help="instruction to follow (repeatable: each env samples one)")
    p.add_argument("--text-file", metavar="YAML", help="prompt file (prompts/*.yaml) with texts and weights")
    p.add_argument("--reward-model", metavar="NAME", help="image-text scorer: openclip:ViT-B-32/laion2b_s34b_b79k "
                   "(as in the paper), humanoid-clip:default (offline), openclip-random:MODEL (tests only)")
    p.add_argument("--clip-weights", metavar="PATH", help="OpenCLIP weights file for --reward-model openclip:...")
    p.add_argument("--record-states", metavar="DIR", help="also record each rendered frame's state and image feature "
                   "in DIR (data for finetune-projection)")
    p.add_argument("--motions", metavar="DIR", help="the controller's motion library (default: the one it names)")
    p.add_argument("--general", action="store_true", default=None, help="general multi-text policy (text feature in the observation)")
    p.add_argument("--device", metavar="DEV", help="auto (default) | cpu | cuda")
    p.add_argument("--config", metavar="TOML", help="config file, e.g. pipelines/hlc_cpu.toml or pipelines/hlc_paper.toml")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="override any config key (repeatable)")
    p.add_argument("--out", metavar="RUN_DIR", help="run directory (default runs/train_hlc/<time>)")
    p.add_argument("--resume", metavar="RUN_DIR", help="continue a run (its saved config, then --set overrides)")
    p.add_argument("--overwrite", action="store_true", default=None, help="replace the run already in --out")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=main)
    return p


def build_config(args: argparse.Namespace):
    from anyskill_cli.config import parse_set
    from anyskill_cli.stages.train_hlc import build_config as resolve

    overrides: dict = dict(parse_set(args.set))
    for key in ("llc", "texts", "text_file", "reward_model", "clip_weights", "motions", "general", "device", "out",
                "overwrite", "record_states"):
        if getattr(args, key, None) is not None:
            overrides[key] = getattr(args, key)
    if args.quiet:
        overrides["progress"] = False
    return resolve(args.config, overrides, args.resume or "")


def main(args: argparse.Namespace) -> int:
    from anyskill_cli.stages.train_hlc import run

    res = run(build_config(args), argv=["anyskill"] + sys.argv[1:])
    print(res.summary())
    return 130 if res.interrupted else 0
