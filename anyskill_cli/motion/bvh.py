"""BVH reader: any channel order per joint, 3- and 6-channel joints, any joint naming, CRLF files."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np

from anyskill_cli.errors import InputFileError
from anyskill_cli.geometry.rotations import euler_to_matrix
from anyskill_cli.motion.source import SourceMotion

_ROT = {"xrotation": "x", "yrotation": "y", "zrotation": "z"}
_POS = {"xposition": 0, "yposition": 1, "zposition": 2}


def read_bvh(path: str | Path) -> SourceMotion:
    """Parse a BVH file; raises InputFileError naming the file and line on malformed input."""
    path = Path(path)
    try:
        text = path.read_text(errors="strict")
    except UnicodeDecodeError:
        raise InputFileError(path, "not a text file (expected a BVH motion file starting with HIERARCHY)") from None
    lines = text.replace("\r\n", "\n").replace("\r", "\n").split("\n")
    names: list[str] = []
    parents: list[int] = []
    offsets: list[list[float]] = []
    channels: list[list[str]] = []
    end_sites: dict[int, np.ndarray] = {}
    stack: list[int] = []
    pending: int | None = None  # joint index whose '{' we expect, or -2 for an End Site
    in_end = False
    i = 0

    def err(msg: str, line_no: int) -> InputFileError:
        return InputFileError(path, msg, line=line_no)

    while i < len(lines) and not lines[i].strip():
        i += 1
    if i >= len(lines) or lines[i].strip().upper() != "HIERARCHY":
        raise err("not a BVH file: the first line must be HIERARCHY", i + 1)
    i += 1
    motion_line = None
    while i < len(lines):
        tok = lines[i].split()
        n = i + 1
        i += 1
        if not tok:
            continue
        key = tok[0].upper()
        if key in ("ROOT", "JOINT"):
            if len(tok) < 2:
                raise err(f"{key} without a joint name", n)
            if key == "ROOT" and names:
                raise err("a second ROOT (multiple skeletons are not supported)", n)
            if key == "JOINT" and not stack:
                raise err("JOINT outside of the ROOT's braces", n)
            names.append(" ".join(tok[1:]))
            parents.append(stack[-1] if stack else -1)
            offsets.append([0.0, 0.0, 0.0])
            channels.append([])
            pending = len(names) - 1
        elif key == "END":
            if not stack:
                raise err("End Site outside of a joint", n)
            pending = -2
        elif key == "{":
            if pending is None:
                raise err("unexpected '{'", n)
            if pending == -2:
                in_end = True
            else:
                stack.append(pending)
            pending = None
        elif key == "}":
            if in_end:
                in_end = False
            elif stack:
                stack.pop()
            else:
                raise err("unbalanced '}'", n)
        elif key == "OFFSET":
            try:
                vals = [float(v) for v in tok[1:4]]
            except ValueError:
                raise err("OFFSET needs three numbers", n) from None
            if len(vals) != 3:
                raise err("OFFSET needs three numbers", n)
            if in_end:
                end_sites[stack[-1]] = np.array(vals)
            elif stack:
                offsets[stack[-1]] = vals
            else:
                raise err("OFFSET outside of a joint", n)
        elif key == "CHANNELS":
            if not stack or in_end:
                raise err("CHANNELS outside of a joint", n)
            try:
                count = int(tok[1])
            except (ValueError, IndexError):
                raise err("CHANNELS needs a count", n) from None
            chans = [c.lower() for c in tok[2:]]
            if len(chans) != count or any(c not in _ROT and c not in _POS for c in chans):
                raise err(f"CHANNELS declares {count} channels but lists {' '.join(tok[2:])!r}", n)
            channels[stack[-1]] = chans
        elif key == "MOTION":
            motion_line = n
            break
        else:
            raise err(f"unexpected token {tok[0]!r} in the HIERARCHY section", n)
    if not names:
        raise err("no ROOT joint in the HIERARCHY section", len(lines))
    if stack or in_end:
        raise err("file ends inside a joint's braces (truncated hierarchy?)", len(lines))
    if motion_line is None:
        raise err("no MOTION section (truncated file?)", len(lines))

    # MOTION header
    frames = frame_time = None
    while i < len(lines) and (frames is None or frame_time is None):
        s = lines[i].strip()
        n = i + 1
        i += 1
        if not s:
            continue
        low = s.lower()
        try:
            if low.startswith("frames:"):
                frames = int(s.split(":", 1)[1])
            elif low.startswith("frame time:"):
                frame_time = float(s.split(":", 1)[1])
            else:
                raise err(f"expected 'Frames:' and 'Frame Time:' after MOTION, got {s[:40]!r}", n)
        except ValueError:
            raise err(f"bad number in {s[:40]!r}", n) from None
    if frames is None or frame_time is None:
        raise err("MOTION section lacks 'Frames:' or 'Frame Time:' (truncated file?)", len(lines))
    if frame_time <= 0:
        raise err(f"Frame Time must be positive, got {frame_time}", i)
    width = sum(len(c) for c in channels)
    data_lines = [(k + 1, lines[k]) for k in range(i, len(lines)) if lines[k].strip()]
    if len(data_lines) < frames:
        raise err(f"header says {frames} frames but only {len(data_lines)} data lines follow (truncated file?)", len(lines))
    data_lines = data_lines[:frames]
    # Fast path: C-level parsing of the whole block; any mismatch falls back to a per-line
    # check that names the offending line.
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        try:
            flat = np.fromstring(" ".join(l for _, l in data_lines), dtype=np.float64, sep=" ")
        except ValueError:  # numpy >= 2.x raises on unparsable text; the slow path says where
            flat = np.zeros(0)
    if flat.size != frames * width:
        for n, l in data_lines:
            vals = l.split()
            if len(vals) != width:
                raise err(f"frame has {len(vals)} values, expected {width}", n)
            try:
                [float(v) for v in vals]
            except ValueError:
                raise err("non-numeric value in frame data", n) from None
        raise err("could not parse the frame data", data_lines[0][0])
    data = flat.reshape(frames, width)
    if not np.all(np.isfinite(data)):
        bad = int(np.argwhere(~np.isfinite(data))[0, 0])
        raise err("non-finite value in frame data", data_lines[bad][0])
    if frames < 2:
        raise err("needs at least 2 frames", motion_line)

    J = len(names)
    offsets_a = np.array(offsets, dtype=np.float64)
    rotations = np.empty((frames, J, 3, 3))
    translations = np.repeat(offsets_a[None], frames, axis=0)
    col = 0
    for j, chans in enumerate(channels):
        order = "".join(_ROT[c] for c in chans if c in _ROT)
        rot_cols = [col + k for k, c in enumerate(chans) if c in _ROT]
        for k, c in enumerate(chans):
            if c in _POS:
                translations[:, j, _POS[c]] = data[:, col + k]
        if order:
            rotations[:, j] = euler_to_matrix(np.deg2rad(data[:, rot_cols]), order)
        else:
            rotations[:, j] = np.eye(3)
        col += len(chans)
    return SourceMotion(
        str(path), "bvh", names, np.array(parents), offsets_a, rotations, translations, 1.0 / frame_time, end_sites,
    )
