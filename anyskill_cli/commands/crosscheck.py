"""`anyskill crosscheck --motions DIR | --checkpoint RUN --out OUT`: the same motions in MuJoCo and PyBullet,
tracked by PD or run by a trained low-level controller, and how far the engines diverge."""

from __future__ import annotations

import argparse

# The stage config this command reaches (its own flags plus --set; tests/test_cli_config_flags.py checks every field).
CONFIG = "anyskill_cli.stages.crosscheck:CrosscheckConfig"


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "crosscheck",
        help="run a motion library (PD tracking, or a policy with --checkpoint) in MuJoCo and PyBullet; "
        "report falls, errors and divergence",
        description="Start every clip (or the first --clips) from its first reference frame, track it by PD in each "
        "engine (or, with --checkpoint, act with a trained low-level controller under the clip's latent) and write "
        "OUT/crosscheck.json plus one PNG per clip.",
    )
    p.add_argument("--motions", help="motion library directory (made by `anyskill retarget`); "
                   "with --checkpoint, default: the library the run was trained on")
    p.add_argument("--out", help="output directory (default: crosscheck)")
    p.add_argument("--clips", type=int, help="number of clips to check (default: all)")
    p.add_argument("--seconds", type=float, help="seconds of each clip to track (default 4)")
    p.add_argument("--checkpoint", metavar="RUN_DIR_OR_PT",
                   help="a train-llc run directory or checkpoint .pt: run that policy deterministically under each "
                   "clip's latent (as play-llc does) instead of PD tracking")
    p.add_argument("--config", help="TOML file with crosscheck settings")
    p.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a setting, e.g. --set pb_substeps=4")
    p.set_defaults(func=main)
    return p


def main(args: argparse.Namespace) -> int:
    from anyskill_cli.config import load_config, parse_set
    from anyskill_cli.stages.crosscheck import CrosscheckConfig, run

    overrides = {k: getattr(args, k) for k in ("motions", "out", "clips", "seconds", "checkpoint") if getattr(args, k) is not None}
    overrides.update(parse_set(args.set))
    cfg = load_config(CrosscheckConfig, args.config, overrides)
    report = run(cfg)
    engines = list(cfg.backends)
    what = f"policy {report['checkpoint']['path']}" if report["mode"] == "policy" else "PD tracking"
    print(f"cross-checked {len(report['clips'])} clips ({what}) in {', '.join(engines)} -> {cfg.out}/crosscheck.json")
    for c in report["clips"]:
        cells = "  ".join(
            f"{b}: {'fell at %.2f s' % e['fall_time_s'] if e['fall_time_s'] is not None else 'no fall'}, err {e['body_pos_error_m']['mean'] * 100:.1f} cm, "
            f"|tau| {e['mean_abs_torque_nm']:.1f}"
            for b, e in c["engines"].items()
        )
        div = f"  divergence {c['divergence']['body_pos_m']['mean'] * 100:.1f} cm" if "divergence" in c else ""
        print(f"  {c['name']} ({c['tracked_s']:.1f} s)  {cells}{div}")
    return 0
