"""`anyskill motions info|validate|render`: look at and check a motion library."""

from __future__ import annotations

import argparse
import json
from pathlib import Path


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser("motions", help="inspect, validate or render a motion library",
                       description="Look at and check a motion library made by `anyskill retarget` "
                       "(DIR/library.toml, DIR/clips/*.npz, DIR/report.json).")
    s = p.add_subparsers(dest="motions_command", metavar="ACTION", required=True)
    i = s.add_parser("info", help="table of clips, categories, weights and quality",
                     description="One row per clip of DIR/library.toml: frames, seconds, primary and secondary "
                     "category, sampling weight, and from DIR/report.json the mean segment-angle error (deg), "
                     "foot skate while planted (m/s) and the number of values clamped to joint ranges; then the "
                     "total duration, each clip counted as (frames - 1) / fps as `retarget` does.")
    i.add_argument("library", metavar="DIR", help="motion library directory")
    i.set_defaults(func=info)
    v = s.add_parser("validate", help="check every clip: schema, shapes, finite values, joint ranges, floor contact",
                     description="Check every clip listed in DIR/library.toml: readable and of the current schema, "
                     "array shapes, finite values, DoFs inside their ranges, body positions equal to the forward "
                     "kinematics of the DoFs, no geometry more than 1 cm below the floor. Every problem is one "
                     "line; a damaged clip is reported and the others are still checked. Exit code 2 if any.")
    v.add_argument("library", metavar="DIR", help="motion library directory")
    v.set_defaults(func=validate)
    c = s.add_parser("categories-check", help="confusion of the categoriser against a labelled clip index",
                     description="Classify every clip of DIR (a library retargeted from a labelled folder, such as "
                     "../shared/mocap) from its report.json features and compare with the categories of the index "
                     "table (--index, default the README.md of that folder): primary and secondary confusion "
                     "matrices and the agreement. The index-to-group mapping is anyskill_cli/motion/category_check.py.")
    c.add_argument("library", metavar="DIR", help="motion library directory")
    c.add_argument("--index", help="Markdown clip index with file, motion and category columns "
                   "(default: README.md of the folder the clips came from)")
    c.set_defaults(func=categories_check)
    r = s.add_parser("render", help="render a clip to a browser-playable MP4 (headless MuJoCo, tracking camera)",
                     description="Play a clip back kinematically in MuJoCo's offscreen renderer and write an H.264 "
                     "MP4 (yuv420p, plays in browsers); --sheet adds a contact sheet of six frames.")
    r.add_argument("clip", metavar="CLIP.npz")
    r.add_argument("--out", required=True, help="output .mp4 path")
    r.add_argument("--width", type=int, default=640, help="video width in pixels, even (default 640)")
    r.add_argument("--height", type=int, default=480, help="video height in pixels, even (default 480)")
    r.add_argument("--sheet", metavar="PNG", help="also write a contact sheet of six frames to this PNG")
    r.set_defaults(func=render)
    return p


def info(args: argparse.Namespace) -> int:
    from anyskill_cli.motion.library import MotionLibrary

    from anyskill_cli.errors import InputFileError

    lib = MotionLibrary.load(args.library)
    report_path = Path(args.library) / "report.json"
    try:
        report = json.loads(report_path.read_text()).get("clips", {}) if report_path.is_file() else {}
    except (ValueError, AttributeError) as exc:  # truncated or hand-edited: the quality columns need it whole
        raise InputFileError(report_path, f"not a retarget report ({exc}); re-run `anyskill retarget` to rewrite it") from None
    print(f"{'clip':40s} {'frames':>6s} {'sec':>6s} {'primary':8s} {'secondary':9s} {'weight':>7s} {'seg err':>7s} {'skate':>6s} {'clamps':>6s}")
    for name, e, w, d in zip(lib.names, lib.entries, lib.weights, lib.durations):
        q = report.get(name, {})
        seg = q.get("segment_angle_error_deg", {}).get("mean", float("nan"))
        print(f"{name[:40]:40s} {int(e.get('frames', 0)):6d} {d:6.1f} {e.get('primary', '?'):8s} {e.get('secondary', '?'):9s} "
              f"{w:7.4f} {seg:7.2f} {q.get('foot_skate_mps', float('nan')):6.3f} {q.get('limit_clamps', 0):6d}")
    print(f"{lib.num_clips} clips, {lib.durations.sum():.1f} s at {lib.fps:g} fps")
    return 0


def validate(args: argparse.Namespace) -> int:
    from anyskill_cli.errors import AnyskillError
    from anyskill_cli.motion.validate import validate_library

    report = validate_library(args.library)
    for problem in report.problems:
        print(problem)
    if report.problems:
        bad = report.clips - len(report.valid)
        raise AnyskillError(f"{args.library}: {bad} of {report.clips} clips invalid, {len(report.problems)} problem(s) "
                            "listed above; re-run `anyskill retarget` on their sources")
    print(f"{args.library}: {report.clips} clips valid")
    return 0


def render(args: argparse.Namespace) -> int:
    from anyskill_cli.errors import AnyskillError
    from anyskill_cli.motion.clipfile import load_clip
    from anyskill_cli.render.playback import render_clip

    if not args.out.lower().endswith(".mp4"):
        raise AnyskillError(f"--out {args.out}: the output must be an .mp4 file")
    if args.width % 2 or args.height % 2:
        raise AnyskillError("--width/--height must be even numbers (H.264 yuv420p)")
    clip = load_clip(args.clip)
    out = render_clip(clip, args.out, args.width, args.height)
    if args.sheet:
        from anyskill_cli.render.playback import render_strip

        print(f"wrote {render_strip(clip, args.sheet)}")
    print(f"wrote {out} ({clip.num_frames} frames, {clip.duration:.1f} s)")
    return 0


def categories_check(args: argparse.Namespace) -> int:
    from anyskill_cli.errors import AnyskillError
    from anyskill_cli.motion import category_check as cc
    from anyskill_cli.motion.categories import PRIMARY, SECONDARY

    report_path = Path(args.library) / "report.json"
    if not report_path.is_file():
        raise AnyskillError(f"{args.library}: no report.json; retarget the labelled folder with `anyskill retarget DIR --out LIB` first")
    report = json.loads(report_path.read_text())
    index = args.index
    if index is None:
        sources = [Path(c["source"]) for c in report.get("clips", {}).values()]
        roots = [q for p in sources for q in p.parents if (q / "README.md").is_file()]
        if not roots:
            raise AnyskillError(f"{args.library}: no README.md above the clips' sources; pass --index FILE")
        index = str(max(set(roots), key=lambda q: (sum(q in p.parents for p in sources), -len(q.parts))) / "README.md")
    res = cc.check(report, cc.read_index(index))
    print(f"index {index}: {len(res.clips)} clips of {args.library}")
    print(cc.format_matrix(res.primary, PRIMARY, "primary"))
    print(cc.format_matrix(res.secondary, SECONDARY, "secondary"))
    a = res.agreement()
    print(f"agreement: primary {a['primary']:.2f}, secondary {a['secondary']:.2f}, both {a['both']:.2f}")
    return 0
