"""`anyskill play-llc RUN_DIR --motions DIR --out DIR`: videos of a trained low-level controller and
the latent-retrieval evaluation (does a rollout under E(clip k) encode back near clip k?)."""

from __future__ import annotations

import argparse

# The stage config whose every field this command's flags reach (tests/test_cli_config_flags.py checks it).
CONFIG = "anyskill_cli.stages.play_llc:PlayLLCConfig"


def add_parser(sub) -> argparse.ArgumentParser:
    from anyskill_cli.config import add_dataclass_flags
    from anyskill_cli.stages.play_llc import PlayLLCConfig

    p = sub.add_parser(
        "play-llc",
        help="roll out a trained low-level controller under each clip's latent: videos + latent retrieval",
        description="For every clip k: z = E(window of clip k), roll the policy out with z held, encode the "
        "rollout's own 2-s windows and report how often the nearest demo encoding belongs to clip k (retrieval "
        "accuracy; chance is 1/number of clips), and how closely the rollouts perform the clip: DTW-aligned "
        "body-position error (m) and the rollouts' joint speed, root speed (clips that travel) and pelvis height "
        "range (clips that go down) as multiples of the clip's. Writes OUT/NN_<clip>.mp4 (NN: the clip's index in the library, "
        "at most --max-videos), OUT/sheet.png (reference and policy frames per clip) and OUT/eval_info.json; "
        "OUT defaults to RUN_DIR/play. On a CPU the videos take most of the time (a progress bar shows them). "
        "With --snapshots: roll out every policy snapshot the same way and score all of them with the run's last "
        "discriminator, so the reward is judged by one fixed judge (OUT/judge.jsonl, OUT/judge.png; no videos).",
    )
    p.add_argument("run", metavar="RUN_DIR", help="train-llc run directory (or a checkpoint .pt)")
    add_dataclass_flags(p, PlayLLCConfig, skip=("run",))
    p.set_defaults(func=main)
    return p


def main(args: argparse.Namespace) -> int:
    from anyskill_cli.config import flags_to_overrides, load_config
    from anyskill_cli.stages.judge_llc import judge_snapshots
    from anyskill_cli.stages.play_llc import PlayLLCConfig, run

    overrides = flags_to_overrides(args, PlayLLCConfig)
    overrides["run"] = args.run
    cfg = load_config(PlayLLCConfig, None, overrides)
    res = judge_snapshots(cfg) if cfg.snapshots else run(cfg)
    print(res.summary())
    if getattr(res, "info", {}).get("export"):
        print(f"exported the controller to {res.info['export']} (model card: README.md beside it)")
    return 0
