"""`anyskill play-hlc RUN --out DIR`: roll out a trained high-level policy: motion files, captioned
videos, a contact sheet, state checks and scores."""

from __future__ import annotations

import argparse

CONFIG = "anyskill_cli.stages.play_hlc:PlayHLCConfig"


def add_parser(sub) -> argparse.ArgumentParser:
    from anyskill_cli.config import add_dataclass_flags
    from anyskill_cli.stages.play_hlc import PlayHLCConfig

    p = sub.add_parser(
        "play-hlc", help="roll out a trained high-level policy: motion files, captioned videos, state checks",
        description="For the final (latest) and best checkpoints of a train-hlc run: deterministic rollouts from "
        "the standing start, written as OUT/<which>/episode_NN.npz (anyskill.motion/1), captioned MP4s and "
        "sheet.png; OUT/play_info.json has state checks from the simulator (hands above the head, pelvis "
        "height, falls) and the reward model's similarity to the run's text and to contrasting texts.")
    p.add_argument("run", metavar="RUN_DIR", help="train-hlc run directory")
    add_dataclass_flags(p, PlayHLCConfig, skip=("run",))
    p.set_defaults(func=main)
    return p


def main(args: argparse.Namespace) -> int:
    from anyskill_cli.config import flags_to_overrides, load_config
    from anyskill_cli.stages.play_hlc import PlayHLCConfig, run

    overrides = flags_to_overrides(args, PlayHLCConfig)
    overrides["run"] = args.run
    res = run(load_config(PlayHLCConfig, None, overrides))
    print(res.summary())
    return 0
