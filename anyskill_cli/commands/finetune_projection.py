"""`anyskill finetune-projection DATA... --out RUN_DIR`: train a state projection (state -> image feature)
on records from `anyskill collect-states`, for `train-hlc --reward-model projection:RUN_DIR`."""

from __future__ import annotations

import argparse
import sys

# The stage config this command reaches (tests/test_cli_config_flags.py checks every field).
CONFIG = "anyskill_cli.stages.finetune_projection:FinetuneProjectionConfig"


def add_parser(sub) -> argparse.ArgumentParser:
    from anyskill_cli.config import add_dataclass_flags
    from anyskill_cli.stages.finetune_projection import FinetuneProjectionConfig

    p = sub.add_parser(
        "finetune-projection", help="train an MLP that predicts the scorer's image feature from the state "
        "(train-hlc without rendering)",
        description="Train (or with --init fine-tune) a state projection on (state, image feature) records: squared "
        "error plus a cosine term, groups (clips, rollouts) held out for validation. Writes RUN_DIR/config.json, "
        "metrics.jsonl, learning_curves.png, checkpoints/latest.pt|json and heldout.json (held-out cosine, MSE, "
        "within-batch top-1 retrieval, correlation of predicted and true text similarity, a mean-feature baseline). "
        "Use it with `anyskill train-hlc --reward-model projection:RUN_DIR`. Ctrl-C saves; --resume continues.")
    p.add_argument("data", nargs="*", metavar="DATA", help="dataset folders from `anyskill collect-states` or .mcap shards")
    add_dataclass_flags(p, FinetuneProjectionConfig, skip=("data", "progress", "resume"))
    p.add_argument("--resume", metavar="RUN_DIR", help="continue a run (its saved config, then --set overrides)")
    p.add_argument("--config", metavar="TOML", help="config file")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="override any config key (repeatable)")
    p.add_argument("--export", metavar="DIR", help="write the projection as an inference-only folder (network, "
                   "description, model card) loadable as projection:DIR: the --resume run's as it is (nothing is "
                   "trained), else the one just trained")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=main)
    return p


def build_config(args: argparse.Namespace):
    from anyskill_cli.config import flags_to_overrides, parse_set
    from anyskill_cli.stages.finetune_projection import FinetuneProjectionConfig, build_config as resolve

    overrides = {**flags_to_overrides(args, FinetuneProjectionConfig), **parse_set(args.set)}
    overrides.pop("resume", None)
    overrides.pop("data", None)  # an empty DATA... keeps a resumed run's data
    if args.data:
        overrides["data"] = args.data
    if args.quiet:
        overrides["progress"] = False
    return resolve(args.config, overrides, args.resume or "")


def main(args: argparse.Namespace) -> int:
    from anyskill_cli.projection.scorer import export
    from anyskill_cli.stages.finetune_projection import run

    if args.export and args.resume:
        path = export(args.resume, args.export)
        print(f"exported {args.resume} to {path.parent}/ ({path.stat().st_size / 1e6:.1f} MB); "
              f"use it as --reward-model projection:{path.parent}")
        return 0
    res = run(build_config(args), argv=["anyskill"] + sys.argv[1:])
    print(res.summary())
    if args.export and not res.interrupted:
        path = export(res.run_dir, args.export)
        print(f"exported to {path.parent}/ ({path.stat().st_size / 1e6:.1f} MB)")
    return 130 if res.interrupted else 0
