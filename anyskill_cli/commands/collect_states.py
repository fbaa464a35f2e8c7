"""`anyskill collect-states --motions DIR --reward-model NAME --out DATA_DIR`: states and the image
features of their renders, the training data of a state projection (finetune-projection)."""

from __future__ import annotations

import argparse

CONFIG = "anyskill_cli.stages.collect_states:CollectStatesConfig"


def add_parser(sub) -> argparse.ArgumentParser:
    from anyskill_cli.config import add_dataclass_flags
    from anyskill_cli.stages.collect_states import CollectStatesConfig

    p = sub.add_parser(
        "collect-states", help="render every frame of a motion library (and controller rollouts) and record the "
        "scorer's image features: data for finetune-projection",
        description="Replay every frame of --motions with the training camera, as recorded and with random root "
        "yaws and camera eyes, optionally roll out a controller (--llc RUN) under random latents, render each state, "
        "encode it with --reward-model and write (state, camera, image feature) records to DATA_DIR/dataset.json + "
        "DATA_DIR/shards/*.mcap (schema in anyskill_cli/projection/dataset.py). Rerun with the same flags to continue.")
    add_dataclass_flags(p, CollectStatesConfig, skip=("progress",))
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=main)
    return p


def main(args: argparse.Namespace) -> int:
    from anyskill_cli.config import flags_to_overrides, load_config
    from anyskill_cli.stages.collect_states import CollectStatesConfig, run

    overrides = flags_to_overrides(args, CollectStatesConfig)
    overrides["progress"] = not args.quiet
    print(run(load_config(CollectStatesConfig, None, overrides)).summary())
    return 0
