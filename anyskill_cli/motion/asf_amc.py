"""Acclaim ASF (skeleton) + AMC (motion) reader, as used by the CMU database.

ASF gives each bone a world-space rest direction and length, a local frame (`axis a b c ORDER`)
and a DOF list; AMC gives per-frame DOF values. Rotations in both follow the listed axis order as
fixed axes, so "axis ... XYZ" and "dof rx ry rz" both mean R = Rz @ Ry @ Rx. A bone's rest-relative
world rotation is G_b = G_parent @ C_b @ M_b @ C_b^-1 (C the axis frame, M the DOF rotation).
The result is expressed as joints at bone starts (BVH semantics) so one retargeter serves both.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from anyskill_cli.errors import InputFileError
from anyskill_cli.geometry.rotations import axis_rotation
from anyskill_cli.motion.source import SourceMotion

CMU_FPS = 120.0


@dataclass
class _Bone:
    name: str
    direction: np.ndarray = field(default_factory=lambda: np.zeros(3))
    length: float = 0.0
    axis: np.ndarray = field(default_factory=lambda: np.zeros(3))
    axis_order: str = "XYZ"
    dof: list[str] = field(default_factory=list)


def _fixed_axes_matrix(angles: np.ndarray, order: str) -> np.ndarray:
    """Rotation about fixed axes in the listed order: order 'xyz' -> Rz @ Ry @ Rx. angles (..., n)."""
    m = np.broadcast_to(np.eye(3), angles.shape[:-1] + (3, 3)).copy()
    for k, ax in enumerate(order):
        m = axis_rotation(ax, angles[..., k]) @ m
    return m


@dataclass
class AsfSkeleton:
    path: str
    bones: dict[str, _Bone]
    parent: dict[str, str]  # bone -> parent bone ("root" for the root's children)
    order: list[str]  # names in parent-before-child order, root first
    root_order: list[str]
    root_axis: str
    root_position: np.ndarray
    root_orientation: np.ndarray
    length_unit: float  # the `length` setting (CMU: 0.45)
    degrees: bool


def read_asf(path: str | Path) -> AsfSkeleton:
    path = Path(path)
    try:
        lines = path.read_text().replace("\r\n", "\n").split("\n")
    except (UnicodeDecodeError, OSError) as exc:
        raise InputFileError(path, f"cannot read ASF skeleton ({exc})") from None
    bones: dict[str, _Bone] = {}
    parent: dict[str, str] = {}
    section = None
    bone: _Bone | None = None
    root_order, root_axis = ["TX", "TY", "TZ", "RX", "RY", "RZ"], "XYZ"
    root_pos, root_ori = np.zeros(3), np.zeros(3)
    length_unit, degrees = 1.0, True
    seen_root = False
    for n, raw in enumerate(lines, 1):
        s = raw.split("#", 1)[0].strip()
        if not s:
            continue
        tok = s.split()
        try:
            if tok[0].startswith(":"):
                section = tok[0][1:].lower()
                seen_root |= section == "root"
                if section == "angle":
                    degrees = tok[1].lower().startswith("deg")
                continue
            if section == "units":
                if tok[0] == "length":
                    length_unit = float(tok[1])
                elif tok[0] == "angle":
                    degrees = tok[1].lower().startswith("deg")
            elif section == "root":
                if tok[0] == "order":
                    root_order = [t.upper() for t in tok[1:]]
                elif tok[0] == "axis":
                    root_axis = tok[1].upper()
                elif tok[0] == "position":
                    root_pos = np.array([float(v) for v in tok[1:4]])
                elif tok[0] == "orientation":
                    root_ori = np.array([float(v) for v in tok[1:4]])
            elif section == "bonedata":
                if tok[0] == "begin":
                    bone = _Bone("")
                elif tok[0] == "end":
                    if bone is None or not bone.name:
                        raise InputFileError(path, "bone block without a name", line=n)
                    bones[bone.name] = bone
                    bone = None
                elif bone is not None:
                    if tok[0] == "name":
                        bone.name = tok[1]
                    elif tok[0] == "direction":
                        bone.direction = np.array([float(v) for v in tok[1:4]])
                    elif tok[0] == "length":
                        bone.length = float(tok[1])
                    elif tok[0] == "axis":
                        bone.axis = np.array([float(v) for v in tok[1:4]])
                        bone.axis_order = tok[4].upper() if len(tok) > 4 else "XYZ"
                    elif tok[0] == "dof":
                        bone.dof = [t.lower() for t in tok[1:]]
            elif section == "hierarchy":
                if tok[0] in ("begin", "end"):
                    continue
                for child in tok[1:]:
                    parent[child] = tok[0]
        except (ValueError, IndexError):
            raise InputFileError(path, f"malformed line {s[:40]!r}", line=n) from None
    if not seen_root or not bones:
        raise InputFileError(path, "not an ASF skeleton (needs :root and :bonedata sections)")
    for child, par in parent.items():
        if child not in bones or (par != "root" and par not in bones):
            raise InputFileError(path, f"hierarchy names unknown bone {child if child not in bones else par!r}")
    order = ["root"]
    frontier = ["root"]
    while frontier:
        p = frontier.pop(0)
        kids = [c for c, q in parent.items() if q == p]
        order += kids
        frontier += kids
    return AsfSkeleton(str(path), bones, parent, order, root_order, root_axis, root_pos, root_ori, length_unit, degrees)


def read_amc(path: str | Path, skeleton: AsfSkeleton | str | Path, fps: float = CMU_FPS) -> SourceMotion:
    """Read an AMC file against its ASF skeleton (AMC stores no frame rate: CMU captured at 120 Hz)."""
    path = Path(path)
    skel = skeleton if isinstance(skeleton, AsfSkeleton) else read_asf(skeleton)
    try:
        lines = path.read_text().replace("\r\n", "\n").split("\n")
    except (UnicodeDecodeError, OSError) as exc:
        raise InputFileError(path, f"cannot read AMC motion ({exc})") from None
    names = skel.order
    index = {name: j for j, name in enumerate(names)}
    widths = {"root": len(skel.root_order)}
    widths.update({b.name: len(b.dof) for b in skel.bones.values()})
    frames = _amc_frames(path, lines, index, widths, skel.path)
    T, J = next(iter(frames.values())).shape[0], len(names)
    unit = np.pi / 180 if skel.degrees else 1.0

    def column(bone: str, width: int) -> np.ndarray:
        return frames.get(bone, np.zeros((T, width)))

    rotations = np.empty((T, J, 3, 3))
    translations = np.zeros((T, J, 3))
    offsets = np.zeros((J, 3))
    parents = np.full(J, -1)
    end_sites: dict[int, np.ndarray] = {}
    # Root.
    root = column("root", len(skel.root_order))
    rot_idx = [k for k, c in enumerate(skel.root_order) if c.startswith("R")]
    pos_idx = {c[1].lower(): k for k, c in enumerate(skel.root_order) if c.startswith("T")}
    c_root = _fixed_axes_matrix(skel.root_orientation * unit, skel.root_axis.lower())
    m_root = _fixed_axes_matrix(root[:, rot_idx] * unit, "".join(skel.root_order[k][1].lower() for k in rot_idx))
    rotations[:, 0] = c_root @ m_root @ c_root.T
    for ax, k in pos_idx.items():
        translations[:, 0, "xyz".index(ax)] = root[:, k]
    translations[:, 0] += skel.root_position
    offsets[0] = skel.root_position
    for j, name in enumerate(names[1:], 1):
        b = skel.bones[name]
        par = skel.parent[name]
        parents[j] = index[par]
        offsets[j] = skel.root_position * 0 if par == "root" else skel.bones[par].direction * skel.bones[par].length
        translations[:, j] = offsets[j]
        c = _fixed_axes_matrix(b.axis * unit, b.axis_order.lower())
        if b.dof:
            vals = column(name, len(b.dof))
            rot_dofs = [k for k, d in enumerate(b.dof) if d in ("rx", "ry", "rz")]
            m = _fixed_axes_matrix(vals[:, rot_dofs] * unit, "".join(b.dof[k][1] for k in rot_dofs))
            rotations[:, j] = c @ m @ c.T
        else:
            rotations[:, j] = np.eye(3)
        if not any(skel.parent.get(k) == name for k in skel.bones):
            end_sites[j] = b.direction * b.length
    return SourceMotion(
        str(path), "amc", names, parents, offsets, rotations, translations, fps, end_sites,
        unit_hint=(1.0 / skel.length_unit) * 0.0254,
    )


def _amc_frames(path: Path, lines: list[str], index: dict[str, int], widths: dict[str, int], skel_path: str) -> dict[str, np.ndarray]:
    """Per-bone value arrays (T, dof) of an AMC file.

    Frames are blocks of "bone v1 v2 ..." lines after a frame number. The names are checked line
    by line (cheap string work); the numbers of each bone are parsed in one C-level call.
    """
    values: dict[str, list[str]] = {}
    counts: dict[str, int] = {}
    frame_count = 0
    block: set[str] = set()
    first_block: set[str] | None = None
    for n, raw in enumerate(lines, 1):
        s = raw.strip()
        if not s or s[0] in "#:":
            continue
        head, _, rest = s.partition(" ")
        if head.isdigit() and not rest:
            if frame_count == 1:
                first_block = set(block)
            elif frame_count > 1 and block != first_block:
                raise InputFileError(path, f"frame {frame_count} lists bones {sorted(block ^ first_block)[:3]} differently from frame 1", line=n)
            frame_count += 1
            block = set()
            continue
        if frame_count == 0:
            raise InputFileError(path, f"expected a frame number, got {s[:40]!r} (is this an AMC file?)", line=n)
        if head not in index:
            raise InputFileError(path, f"bone {head!r} is not in the skeleton {skel_path}", line=n)
        parts = rest.split()
        if len(parts) != widths[head]:
            raise InputFileError(path, f"bone {head!r} has {len(parts)} values, its DOF list has {widths[head]}", line=n)
        values.setdefault(head, []).append(rest)
        counts[head] = counts.get(head, 0) + 1
        block.add(head)
    if frame_count > 1 and first_block is not None and block != first_block:
        frame_count -= 1  # a truncated last frame
    if frame_count < 2:
        raise InputFileError(path, "fewer than 2 complete frames (truncated or not an AMC file)")
    out = {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        for bone, rows in values.items():
            try:
                flat = np.fromstring(" ".join(rows[:frame_count]), dtype=np.float64, sep=" ")
            except ValueError:  # numpy >= 2.x raises on unparsable text; the slow path says where
                flat = np.zeros(0)
            if flat.size != frame_count * widths[bone] or not np.isfinite(flat).all():
                for k, r in enumerate(rows[:frame_count]):
                    try:
                        [float(v) for v in r.split()]
                    except ValueError:
                        raise InputFileError(path, f"non-numeric value for bone {bone!r} in frame {k + 1}") from None
                raise InputFileError(path, f"could not parse the values of bone {bone!r}")
            out[bone] = flat.reshape(frame_count, widths[bone])
    return out


def _common_prefix(a: str, b: str) -> int:
    n = 0
    while n < min(len(a), len(b)) and a[n] == b[n]:
        n += 1
    return n


def find_asf(amc: Path, asf: str | Path | None = None) -> Path:
    """The ASF skeleton for an AMC file.

    `asf` (from `--asf FILE` or a [sources] entry of the overrides file) wins; a relative path is
    looked up beside the AMC first. Otherwise, among the ASFs in the AMC's folder: the same stem,
    then the CMU renamings ("07_05-walk.amc" -> "07-walk.asf", "01_01.amc" -> "01.asf"), then the
    one sharing the longest name prefix ("charleston1.amc" -> "charleston.asf" beside
    "zombie.asf"), then the only ASF there.
    """
    if asf is not None:
        given = Path(asf)
        for c in ([amc.parent / given] if not given.is_absolute() else []) + [given]:
            if c.is_file():
                return c
        raise InputFileError(amc, f"the skeleton {asf} given for it does not exist; check --asf or the [sources] entry")
    folder = amc.parent
    candidates = sorted(folder.glob("*.asf"))
    if not candidates:
        raise InputFileError(amc, "no .asf skeleton next to this AMC file; put the subject's ASF in the same folder or pass --asf FILE")
    stem = amc.stem.lower()
    for c in candidates:
        if c.stem.lower() == stem:
            return c
    subject = stem.split("_", 1)[0]
    suffix = stem.split("-", 1)[1] if "-" in stem else None
    for c in candidates:
        cs = c.stem.lower()
        if suffix and cs == f"{subject}-{suffix}":
            return c
    for c in candidates:
        if c.stem.lower() == subject:
            return c
    if len(candidates) == 1:
        return candidates[0]
    shared = [_common_prefix(stem, c.stem.lower()) for c in candidates]
    best = max(shared)
    if best >= 2 and shared.count(best) == 1:
        return candidates[shared.index(best)]
    raise InputFileError(
        amc,
        f"cannot tell which of {', '.join(c.name for c in candidates)} is its skeleton; pass --asf FILE, or add "
        f'[sources."{amc.name}"] asf = "{candidates[0].name}" to the --categories file',
    )
