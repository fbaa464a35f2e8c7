"""`anyskill motions info|validate|render`: look at and check a motion library."""

from __future__ import annotations

import argparse
import json
from pathlib import Path


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser("motions", help="inspect, validate or render a motion library")
    s = p.add_subparsers(dest="motions_command", metavar="ACTION", required=True)
    i = s.add_parser("info", help="table of clips, categories, weights and quality")
    i.add_argument("library", metavar="DIR")
    i.set_defaults(func=info)
    v = s.add_parser("validate", help="check every clip: schema, shapes, finite values, joint ranges, floor contact")
    v.add_argument("library", metavar="DIR")
    v.set_defaults(func=validate)
    r = s.add_parser("render", help="render a clip to a browser-playable MP4 (headless MuJoCo, tracking camera)")
    r.add_argument("clip", metavar="CLIP.npz")
    r.add_argument("--out", required=True, help="output .mp4 path")
    r.add_argument("--width", type=int, default=640)
    r.add_argument("--height", type=int, default=480)
    r.add_argument("--sheet", metavar="PNG", help="also write a contact sheet of six frames to this PNG")
    r.set_defaults(func=render)
    return p


def info(args: argparse.Namespace) -> int:
    from anyskill_cli.motion.library import MotionLibrary

    lib = MotionLibrary.load(args.library)
    report_path = Path(args.library) / "report.json"
    report = json.loads(report_path.read_text()).get("clips", {}) if report_path.is_file() else {}
    print(f"{'clip':40s} {'frames':>6s} {'sec':>6s} {'primary':8s} {'secondary':9s} {'weight':>7s} {'seg err':>7s} {'skate':>6s} {'clamps':>6s}")
    for name, e, w, d in zip(lib.names, lib.entries, lib.weights, lib.durations):
        q = report.get(name, {})
        seg = q.get("segment_angle_error_deg", {}).get("mean", float("nan"))
        print(f"{name[:40]:40s} {int(e.get('frames', 0)):6d} {d:6.1f} {e.get('primary', '?'):8s} {e.get('secondary', '?'):9s} "
              f"{w:7.4f} {seg:7.2f} {q.get('foot_skate_mps', float('nan')):6.3f} {q.get('limit_clamps', 0):6d}")
    print(f"{lib.num_clips} clips, {lib.durations.sum():.1f} s at {lib.fps:g} fps")
    return 0


def validate(args: argparse.Namespace) -> int:
    import numpy as np

    from anyskill_cli.errors import AnyskillError
    from anyskill_cli.humanoid import kinematics, spec
    from anyskill_cli.motion.library import MotionLibrary

    lib = MotionLibrary.load(args.library)
    problems = []
    for name, clip in zip(lib.names, lib.clips):
        T = clip.num_frames
        shapes = {"root_pos": (T, 3), "root_quat": (T, 4), "dof_pos": (T, spec.NUM_DOFS), "body_pos": (T, spec.NUM_BODIES, 3), "contacts": (T, 2)}
        for key, shape in shapes.items():
            if getattr(clip, key).shape != shape:
                problems.append(f"{name}: {key} has shape {getattr(clip, key).shape}, expected {shape}")
        for key in ("root_pos", "root_quat", "dof_pos", "dof_vel", "body_pos", "body_quat", "body_lin_vel", "body_ang_vel"):
            if not np.all(np.isfinite(getattr(clip, key))):
                problems.append(f"{name}: {key} has non-finite values")
        tol = 1e-4
        out = (clip.dof_pos < spec.DOF_LOWER - tol) | (clip.dof_pos > spec.DOF_UPPER + tol)
        if out.any():
            problems.append(f"{name}: {int(out.sum())} DoF values outside their ranges")
        from anyskill_cli.geometry.rotations import quat_to_matrix

        pos, rot = kinematics.forward(clip.root_pos.astype(float), quat_to_matrix(clip.root_quat.astype(float)), clip.dof_pos.astype(float))
        if np.abs(pos - clip.body_pos).max() > 1e-3:
            problems.append(f"{name}: body positions disagree with forward kinematics of the DoFs")
        pen = -kinematics.lowest_points(pos, rot).min()
        if pen > 0.01:
            problems.append(f"{name}: geometry {pen * 100:.1f} cm below the floor")
    for p in problems:
        print(p)
    if problems:
        raise AnyskillError(f"{args.library}: {len(problems)} problem(s) found (listed above); re-run `anyskill retarget`")
    print(f"{args.library}: {lib.num_clips} clips valid")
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
