"""Checks of a motion library's clips (`anyskill motions validate`).

    report = validate_library("lib/")    # every clip checked; a damaged one is a problem, not a stop
    report.problems                      # ["walk: dof_pos has shape ...", "lib/clips/x.npz: damaged ..."]
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from anyskill_cli.errors import InputFileError
from anyskill_cli.humanoid import kinematics, spec
from anyskill_cli.motion.clipfile import Clip, load_clip

# Tolerances: float32 storage rounds DoFs and positions at about 1e-6; the retargeter lifts every
# frame clear of the floor, so a centimetre below it means the file was changed or badly made.
DOF_TOLERANCE = 1e-4
FK_TOLERANCE_M = 1e-3
PENETRATION_TOLERANCE_M = 0.01
FINITE = ("root_pos", "root_quat", "dof_pos", "dof_vel", "body_pos", "body_quat", "body_lin_vel", "body_ang_vel")


@dataclass
class LibraryReport:
    directory: Path
    clips: int = 0
    valid: list[str] = field(default_factory=list)
    problems: list[str] = field(default_factory=list)


def check_clip(name: str, clip: Clip) -> list[str]:
    """Problems of one loaded clip: shapes, finite values, joint ranges, kinematics, floor."""
    from anyskill_cli.geometry.rotations import quat_to_matrix

    T = clip.num_frames
    problems = []
    shapes = {"root_pos": (T, 3), "root_quat": (T, 4), "dof_pos": (T, spec.NUM_DOFS), "body_pos": (T, spec.NUM_BODIES, 3),
              "body_quat": (T, spec.NUM_BODIES, 4), "contacts": (T, 2)}
    for key, shape in shapes.items():
        if getattr(clip, key).shape != shape:
            problems.append(f"{name}: {key} has shape {getattr(clip, key).shape}, expected {shape}")
    if problems:  # the checks below index these arrays
        return problems
    for key in FINITE:
        if not np.all(np.isfinite(getattr(clip, key))):
            problems.append(f"{name}: {key} has non-finite values")
    if problems:
        return problems
    out = (clip.dof_pos < spec.DOF_LOWER - DOF_TOLERANCE) | (clip.dof_pos > spec.DOF_UPPER + DOF_TOLERANCE)
    if out.any():
        problems.append(f"{name}: {int(out.sum())} DoF values outside their ranges")
    pos, rot = kinematics.forward(clip.root_pos.astype(float), quat_to_matrix(clip.root_quat.astype(float)), clip.dof_pos.astype(float))
    if np.abs(pos - clip.body_pos).max() > FK_TOLERANCE_M:
        problems.append(f"{name}: body positions disagree with forward kinematics of the DoFs")
    pen = -kinematics.lowest_points(pos, rot).min()
    if pen > PENETRATION_TOLERANCE_M:
        problems.append(f"{name}: geometry {pen * 100:.1f} cm below the floor")
    # Discontinuities are measured against the source when the clip is made (quality.py): a
    # frame step where the result moves much faster than the source did is not the source's.
    jumps = clip.meta.get("record", {}).get("report", {}).get("discontinuities", {}) if isinstance(clip.meta, dict) else {}
    if jumps.get("frames", 0) > 0:
        problems.append(f"{name}: {jumps['frames']} discontinuities the source does not have (frames {jumps.get('first', [])}); "
                        "look at them with `anyskill motions render`, or drop the clip")
    return problems


def validate_library(directory: str | Path) -> LibraryReport:
    """Check every clip the index lists; an unreadable clip is reported and the others still checked.

    An unreadable index (no library.toml, bad TOML, wrong schema) raises InputFileError."""
    from anyskill_cli.motion.library import read_index

    d = Path(directory)
    entries = read_index(d)
    report = LibraryReport(d, clips=len(entries))
    for e in entries:
        try:
            clip = load_clip(d / e["file"])
        except InputFileError as exc:
            report.problems.append(str(exc))
            continue
        found = check_clip(e["name"], clip)
        report.problems += found
        if not found:
            report.valid.append(e["name"])
    return report
