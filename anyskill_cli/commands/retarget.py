"""`anyskill retarget INPUT... --out DIR`: mocap clips -> a motion library for the humanoid."""

from __future__ import annotations

import argparse

from anyskill_cli.config import add_dataclass_flags, config_class, flags_to_overrides, load_config

# The stage config whose every field this command's flags reach (checked by tests/test_cli_config_flags.py).
CONFIG = "anyskill_cli.stages.retarget:RetargetConfig"


def add_parser(sub) -> argparse.ArgumentParser:
    RetargetConfig = config_class(CONFIG)
    p = sub.add_parser(
        "retarget",
        help="retarget BVH / ASF-AMC clips to the 15-body humanoid (categories, weights, quality report)",
        description="Retarget BVH or ASF/AMC clips (files or directories) into a motion library: "
        "DIR/library.toml, DIR/clips/*.npz and DIR/report.json.",
    )
    p.add_argument("inputs", nargs="+", metavar="INPUT", help="mocap files (.bvh, .amc) or directories")
    add_dataclass_flags(p, RetargetConfig, skip=("inputs",))
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=main)
    return p


def main(args: argparse.Namespace) -> int:
    from anyskill_cli.stages.retarget import run

    RetargetConfig = config_class(CONFIG)
    overrides = flags_to_overrides(args, RetargetConfig)
    overrides["inputs"] = args.inputs
    cfg = load_config(RetargetConfig, None, overrides)
    res = run(cfg, progress=not args.quiet)
    o = res.overall
    print(f"retargeted {o['clips']} clips ({o['duration_s']:.1f} s of motion at {cfg.fps:g} fps) into {res.out}/")
    print(f"  conventions: {', '.join(o['conventions'])}")
    seg = o["segment_angle_error_deg"]
    print(f"  max penetration {o['max_penetration_m'] * 100:.2f} cm | foot skate {o['foot_skate_mps']:.3f} m/s "
          f"(source {o['source_foot_skate_mps']:.3f}) | segment error mean {seg['mean']:.2f} deg, p95 <= {seg['p95_upper_bound']:.0f} deg "
          f"| keypoint error {o['keypoint_error_m']['mean'] * 100:.1f} cm | {o['limit_clamps']} clamped values")
    for level in ("primary", "secondary"):
        groups = o["groups"][level]
        cells = "  ".join(f"{g} {v['clips']} ({v['before'] * 100:.0f}% -> {v['after'] * 100:.0f}%)" for g, v in groups.items())
        print(f"  {level:9s} clips (share by count -> by weight): {cells}")
    d = o["discontinuities"]
    print(f"  {len(d['clips'])} clips with discontinuities ({d['frames']} frame steps) | calibration frames dropped in "
          f"{len(o['calibration_clips'])} | raised supports in {len(o['raised_support_clips'])} | frame-rate flags in "
          f"{len(o['timing_flag_clips'])}{': ' + ', '.join(o['timing_flag_clips'][:3]) if o['timing_flag_clips'] else ''}"
          f" | standing still off balance in {len(o['off_balance_clips'])}"
          f"{': ' + ', '.join(o['off_balance_clips'][:3]) if o['off_balance_clips'] else ''}")
    print(f"  index {res.out / 'library.toml'}, report {res.out / 'report.json'}")
    for f in res.failed:
        print(f"  skipped: {f['error']}")
    return 1 if res.failed else 0
