"""Per-source retarget options from the overrides file (`anyskill retarget --categories FILE`).

Besides [clips.NAME] categories and weights, the file may set how a source is read:

    [sources."cmu_bvh_daz/salsa/*"]   # a glob, matched against the end of the source path
    fps = 60                           # the true frame rate when the header is wrong
    [sources."mocap/charleston1.amc"]
    asf = "charleston.asf"             # the AMC's skeleton (relative to the AMC's folder)
    [sources."cmu_bvh/01_*"]
    raised_support = "keep"           # floor | keep | drop (see support.py)

and [clips.NAME] may carry the same three keys for one clip. Later [sources] entries win over
earlier ones, and a [clips.NAME] entry over both; the command-line flags (--source-fps, --asf,
--raised-support) apply where the file says nothing.
"""

from __future__ import annotations

from fnmatch import fnmatch
from pathlib import Path

from anyskill_cli.errors import InputFileError
from anyskill_cli.motion.support import MODES

SOURCE_KEYS = ("fps", "asf", "raised_support")


def _check(p: Path, where: str, o: dict, allowed: tuple[str, ...]) -> None:
    unknown = set(o) - set(allowed)
    if unknown:
        raise InputFileError(p, f"{where}: unknown key(s) {', '.join(sorted(unknown))}; allowed: {', '.join(allowed)}")
    if "fps" in o and not (isinstance(o["fps"], (int, float)) and not isinstance(o["fps"], bool) and o["fps"] > 0):
        raise InputFileError(p, f"{where}: fps must be a positive number")
    if "asf" in o and not isinstance(o["asf"], str):
        raise InputFileError(p, f"{where}: asf must be a file name (a string)")
    if "raised_support" in o and o["raised_support"] not in MODES:
        raise InputFileError(p, f"{where}: raised_support must be one of {', '.join(MODES)}")


def read_sources(path: str | Path | None, data: dict | None = None) -> tuple[list[tuple[str, dict]], dict[str, dict]]:
    """([(glob, options)], {clip name: options}) of the file's per-source keys, validated."""
    if path is None:
        return [], {}
    p = Path(path)
    if data is None:
        from anyskill_cli.config import read_toml

        data = read_toml(p, "--categories")
    sources = data.get("sources", {})
    if not isinstance(sources, dict):
        raise InputFileError(p, "[sources] must be a table of tables: [sources.\"GLOB\"]")
    for pattern, o in sources.items():
        if not isinstance(o, dict):
            raise InputFileError(p, f"sources {pattern!r}: expected a table, e.g. [sources.\"{pattern}\"] fps = 60")
        _check(p, f"sources {pattern!r}", o, SOURCE_KEYS)
    clips = {}
    for name, o in data.get("clips", {}).items():
        if isinstance(o, dict):
            _check(p, f"clip {name!r}", o, ("primary", "secondary", "weight") + SOURCE_KEYS)
            picked = {k: o[k] for k in SOURCE_KEYS if k in o}
            if picked:
                clips[name] = picked
    return list(sources.items()), clips


def matches(pattern: str, path: Path) -> bool:
    """A glob matches the whole path or any tail of it ("salsa/*" matches ".../cmu_bvh_daz/salsa/01.bvh")."""
    text = path.as_posix()
    return fnmatch(text, pattern) or fnmatch(text, "*/" + pattern.lstrip("/"))


def options_for(path: Path, name: str, sources: list[tuple[str, dict]], clips: dict[str, dict]) -> dict:
    """The per-source options that apply to one input file (possibly empty)."""
    out: dict = {}
    for pattern, o in sources:
        if matches(pattern, path):
            out.update(o)
    out.update(clips.get(name, {}))
    return out
