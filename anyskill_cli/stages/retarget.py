"""`anyskill retarget`: mocap files -> a motion library (clips, categories, weights, quality report).

    run(RetargetConfig(inputs=["clips/"], out="lib")) -> RetargetResult

Output: DIR/library.toml (index), DIR/clips/<name>.npz (versioned clips), DIR/report.json.
Clips are written atomically one by one, and a clip whose source file and retarget settings are
unchanged is reused, so an interrupted run resumes where it stopped. The index and report are
written last, atomically. A bad file does not stop a directory run: it is reported and skipped.
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from anyskill_cli import __version__
from anyskill_cli.config import field, read_toml
from anyskill_cli.errors import AnyskillError, InputFileError
from anyskill_cli.progress import Progress

MOTION_SUFFIXES = (".bvh", ".amc")
RETARGET_VERSION = 3  # bump when the method changes so cached clips are redone


@dataclass
class RetargetConfig:
    inputs: list[str] = field([], "mocap files (.bvh, .amc) or directories searched recursively")
    out: str = field("motion_library", "output directory")
    fps: float = field(30.0, "output frame rate")
    joint_map: str | None = field(None, "TOML file with a [joint_map] table for a skeleton no built-in convention matches")
    categories: str | None = field(None, "TOML file overriding categories or weights per clip: [clips.NAME] primary/secondary/weight")
    temper: float = field(0.5, "reweighting exponent alpha: w ~ (n_primary * n_secondary)^-alpha; 0 = uniform over clips")
    jobs: int = field(2, "worker processes")
    contact_height: float = field(0.04, "a foot within this height (m) of the floor may be planted")
    contact_speed: float = field(0.35, "and moving slower than this (m/s)")
    source_fps: float | None = field(None, "the sources' true frame rate when their headers are wrong (per file: [sources] fps in the --categories file)")
    asf: str | None = field(None, "ASF skeleton for every AMC input, for folders where names cannot tell (per file: [sources] asf)")
    raised_support: str = field("floor", "frames standing on something above the floor: floor (put it on the floor) | keep (at its height) | drop (keep the longest stretch without)")

    def validate(self) -> None:
        if not self.inputs:
            raise AnyskillError("retarget: give at least one input file or directory")
        if self.fps <= 0:
            raise AnyskillError(f"--fps {self.fps}: must be positive")
        if not 0 <= self.temper <= 2:
            raise AnyskillError(f"--temper {self.temper}: use a value between 0 and 2")
        if self.source_fps is not None and self.source_fps <= 0:
            raise AnyskillError(f"--source-fps {self.source_fps}: must be positive")
        from anyskill_cli.motion.support import MODES

        if self.raised_support not in MODES:
            raise AnyskillError(f"--raised-support {self.raised_support}: use one of {', '.join(MODES)}")
        if self.asf is not None and not Path(self.asf).is_file():
            raise AnyskillError(f"--asf {self.asf}: no such file; give the ASF skeleton of the AMC inputs")


@dataclass
class RetargetResult:
    out: Path
    clips: list[dict]
    failed: list[dict]
    overall: dict


def collect_inputs(inputs: list[str]) -> list[tuple[Path, str]]:
    """(file, clip name) pairs; names are unique paths relative to the given directory."""
    found: list[tuple[Path, str]] = []
    for item in inputs:
        p = Path(item)
        if p.is_dir():
            files = sorted(f for f in p.rglob("*") if f.suffix.lower() in MOTION_SUFFIXES)
            found += [(f, "_".join(f.relative_to(p).with_suffix("").parts)) for f in files]
        elif p.is_file():
            if p.suffix.lower() not in MOTION_SUFFIXES:
                raise AnyskillError(f"{p}: not a motion file; expected .bvh or .amc (ASF skeletons are found next to their AMC)")
            found.append((p, p.stem))
        else:
            raise AnyskillError(f"{p}: no such file or directory")
    if not found:
        raise AnyskillError(f"no .bvh or .amc files in {', '.join(inputs)}")
    names: dict[str, int] = {}
    out = []
    for f, name in found:
        safe = "".join(c if c.isalnum() or c in "-_." else "_" for c in name)
        k = names.get(safe, 0)
        names[safe] = k + 1
        out.append((f, safe if k == 0 else f"{safe}_{k + 1}"))
    return out


def _source_options(cfg: RetargetConfig, per_file: dict) -> dict:
    """fps / asf / raised_support for one file: its overrides-file entry, else the flags."""
    return {"fps": per_file.get("fps", cfg.source_fps), "asf": per_file.get("asf", cfg.asf),
            "raised_support": per_file.get("raised_support", cfg.raised_support)}


def _digest(path: Path, cfg: RetargetConfig, joint_map: dict | None, per_file: dict | None = None) -> str:
    h = hashlib.sha1(path.read_bytes())
    h.update(json.dumps([RETARGET_VERSION, cfg.fps, cfg.contact_height, cfg.contact_speed, joint_map, _source_options(cfg, per_file or {})],
                        sort_keys=True).encode())
    return h.hexdigest()


def read_source(path: Path, asf: str | None = None):
    from anyskill_cli.motion.asf_amc import find_asf, read_amc
    from anyskill_cli.motion.bvh import read_bvh

    if path.suffix.lower() == ".amc":
        return read_amc(path, find_asf(path, asf))
    return read_bvh(path)


def _one(args: tuple[Path, str, str, dict, dict | None, dict]) -> dict:
    """Retarget one file and write its clip (runs in a worker process)."""
    from anyskill_cli.motion import categories, clipfile
    from anyskill_cli.motion.conventions import detect
    from anyskill_cli.motion.quality import clip_report
    from anyskill_cli.motion.retarget import RetargetOptions, retarget

    path, name, out, cfgd, joint_map, per_file = args
    cfg = RetargetConfig(**cfgd)
    so = _source_options(cfg, per_file)
    clip_path = Path(out) / "clips" / f"{name}.npz"
    try:
        digest = _digest(path, cfg, joint_map, per_file)
        if clip_path.is_file():
            try:
                old = clipfile.load_clip(clip_path)
                if old.meta.get("digest") == digest:
                    return {"name": name, "status": "cached", **old.meta["record"]}
            except InputFileError:
                pass
        src = read_source(path, so["asf"])
        jm = detect(src.names, src.end_sites, str(path), joint_map)
        src_frames = src.num_frames
        header_fps = src.fps
        ret = retarget(src, jm, RetargetOptions(fps=cfg.fps, contact_height=cfg.contact_height, contact_speed=cfg.contact_speed,
                                                source_fps=so["fps"], raised_support=so["raised_support"]))
        report = clip_report(ret, str(path), jm.convention)
        report["source_format"] = src.format
        report["source_fps"] = round(so["fps"] or header_fps, 4)
        report["source_header_fps"] = round(header_fps, 4)
        report["source_frames"] = src_frames
        clip = clipfile.from_kinematics(ret.fps, ret.root_pos, ret.dof_pos, ret.body_pos, ret.body_rot, ret.contacts, {})
        feats = categories.features(ret.fps, ret.root_pos, ret.body_pos, ret.body_rot, clip.dof_vel,
                                    ret.info.get("raised_frames", 0) / max(clip.num_frames, 1))
        record = {
            "file": f"clips/{name}.npz", "source": str(path), "frames": clip.num_frames,
            "duration": round(clip.duration, 4), "features": feats.as_dict(), "report": report,
        }
        clip.meta = {"name": name, "digest": digest, "record": record, "anyskill_version": __version__}
        clipfile.save_clip(clip, clip_path)
        return {"name": name, "status": "done", **record}
    except InputFileError as exc:
        return {"name": name, "status": "failed", "source": str(path), "error": str(exc)}
    except Exception as exc:  # a reader/retarget bug on odd input must not lose the other clips
        return {"name": name, "status": "failed", "source": str(path), "error": f"{path}: {type(exc).__name__}: {exc}"}


def _atomic_write(path: Path, text: str) -> None:
    from anyskill_cli.motion.clipfile import plain_mode

    fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".tmp")
    with os.fdopen(fd, "w") as fh:
        fh.write(text)
    os.chmod(tmp, plain_mode())
    os.replace(tmp, path)


def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(float(v)) if isinstance(v, float) else str(v)
    return json.dumps(str(v))


def library_toml(fps: float, clips: list[dict]) -> str:
    from anyskill_cli.motion.library import LIBRARY_SCHEMA

    lines = [
        "# anyskill motion library (written by `anyskill retarget`; edit weights or categories freely)",
        f'schema = "{LIBRARY_SCHEMA}"', f"fps = {float(fps)}", f"num_clips = {len(clips)}", "",
    ]
    for c in clips:
        lines.append("[[clips]]")
        for key in ("name", "file", "source", "frames", "duration", "primary", "secondary", "weight"):
            lines.append(f"{key} = {_toml_value(c[key])}")
        lines.append("")
    return "\n".join(lines)


def _overrides(path: str | None) -> dict[str, dict]:
    if path is None:
        return {}
    p = Path(path)
    table = read_toml(p, "--categories").get("clips", {})
    from anyskill_cli.motion.overrides import read_sources

    read_sources(p)  # the per-source keys ([sources], fps/asf/raised_support) fail here, before any work
    from anyskill_cli.motion.categories import PRIMARY, SECONDARY

    for name, o in table.items():
        if "primary" in o and o["primary"] not in PRIMARY:
            raise InputFileError(p, f"clip {name!r}: primary must be one of {', '.join(PRIMARY)}")
        if "secondary" in o and o["secondary"] not in SECONDARY:
            raise InputFileError(p, f"clip {name!r}: secondary must be one of {', '.join(SECONDARY)}")
        if "weight" in o and not (isinstance(o["weight"], (int, float)) and o["weight"] >= 0):
            raise InputFileError(p, f"clip {name!r}: weight must be a non-negative number")
    return table


def run(cfg: RetargetConfig, progress: bool = True) -> RetargetResult:
    from anyskill_cli.motion.conventions import read_joint_map

    files = collect_inputs(cfg.inputs)
    joint_map = read_joint_map(cfg.joint_map) if cfg.joint_map else None
    overrides = _overrides(cfg.categories)
    out = Path(cfg.out)
    created = _make_output_dirs(out)
    try:
        return _run(cfg, files, joint_map, overrides, out, progress)
    except Exception:
        # A failed run leaves nothing it created; Ctrl-C keeps the clips written so far, to resume from.
        _remove_created(created)
        raise


def _make_output_dirs(out: Path) -> list[Path]:
    """Create OUT/clips; returns the folders this call created, outermost first."""
    for p in (out, *out.parents):
        if p.exists() and not p.is_dir():
            raise AnyskillError(f"--out {out}: {p} is a file, not a folder; pass a new or existing folder for the library")
    created = [p for p in (*reversed(out.parents), out, out / "clips") if not p.exists()]
    (out / "clips").mkdir(parents=True, exist_ok=True)
    return created


def _remove_created(created: list[Path]) -> None:
    import shutil

    if created:
        shutil.rmtree(created[0], ignore_errors=True)


def _run(cfg: RetargetConfig, files: list[tuple[Path, str]], joint_map: dict | None, overrides: dict[str, dict],
         out: Path, progress: bool) -> RetargetResult:
    from anyskill_cli.motion.categories import PRIMARY, SECONDARY, MotionFeatures, classify, group_shares, sampling_weights

    from anyskill_cli.motion.overrides import options_for, read_sources

    sources, clip_sources = read_sources(cfg.categories)
    jobs = [(f, n, str(out), asdict(cfg), joint_map, options_for(f, n, sources, clip_sources)) for f, n in files]
    results: list[dict] = []
    with Progress(len(jobs), "retarget", unit="clips", enabled=None if progress else False) as bar:
        if cfg.jobs > 1 and len(jobs) > 1:
            with ProcessPoolExecutor(max_workers=cfg.jobs) as pool:
                for r in pool.map(_one, jobs, chunksize=1):
                    results.append(r)
                    bar.update(1, note=r["name"])
        else:
            for job in jobs:
                results.append(_one(job))
                bar.update(1, note=results[-1]["name"])
    ok = [r for r in results if r["status"] != "failed"]
    failed = [r for r in results if r["status"] == "failed"]
    if not ok:
        # One line, as every error: the only input's own message, or the first of several.
        if len(failed) == 1:
            raise AnyskillError(failed[0]["error"])
        raise AnyskillError(f"none of the {len(failed)} inputs could be retargeted; the first: {failed[0]['error']}")
    for r in ok:
        o = overrides.get(r["name"], {})
        primary, secondary = classify(MotionFeatures(**r["features"]))
        r["primary"] = o.get("primary", primary)
        r["secondary"] = o.get("secondary", secondary)
        r["multiplier"] = float(o.get("weight", 1.0))
    weights = sampling_weights([r["primary"] for r in ok], [r["secondary"] for r in ok], cfg.temper, [r["multiplier"] for r in ok])
    for r, w in zip(ok, weights):
        r["weight"] = round(float(w), 6)
    unknown = set(overrides) - {r["name"] for r in ok}
    overall = _overall(ok)
    overall["groups"] = {
        "primary": group_shares([r["primary"] for r in ok], weights, PRIMARY),
        "secondary": group_shares([r["secondary"] for r in ok], weights, SECONDARY),
        "formula": f"w ~ n_primary^-{cfg.temper} * n_secondary^-{cfg.temper} * override",
    }
    report = {
        "anyskill_version": __version__, "config": asdict(cfg), "overall": overall,
        "clips": {r["name"]: {**r["report"], "primary": r["primary"], "secondary": r["secondary"], "weight": r["weight"], "features": r["features"]} for r in ok},
        "failed": [{"source": r["source"], "error": r["error"]} for r in failed],
        "unknown_overrides": sorted(unknown),
    }
    _atomic_write(out / "report.json", json.dumps(report, indent=1))
    _atomic_write(out / "library.toml", library_toml(cfg.fps, ok))
    return RetargetResult(out, ok, failed, overall)


def _overall(clips: list[dict]) -> dict:
    reps = [c["report"] for c in clips]
    frames = np.array([r["frames"] for r in reps], dtype=np.float64)
    wmean = lambda key, sub: float(np.average([r[key][sub] for r in reps], weights=frames))  # noqa: E731
    hist = np.sum([r["segment_angle_histogram_deg"] for r in reps], axis=0)
    cdf = np.cumsum(hist) / max(hist.sum(), 1)
    p95 = float(np.searchsorted(cdf, 0.95) + 1)  # upper edge of the 1-degree bin
    return {
        "clips": len(clips),
        "frames": int(frames.sum()),
        "duration_s": round(sum(c["duration"] for c in clips), 2),  # (frames - 1) / fps each, as `motions info`
        "max_penetration_m": max(r["max_penetration_m"] for r in reps),
        "foot_skate_mps": round(float(np.average([r["foot_skate_mps"] for r in reps], weights=frames)), 5),
        "source_foot_skate_mps": round(float(np.average([r["source_foot_skate_mps"] for r in reps], weights=frames)), 5),
        "segment_angle_error_deg": {"mean": round(wmean("segment_angle_error_deg", "mean"), 3), "p95_upper_bound": p95, "worst_clip_p95": max(r["segment_angle_error_deg"]["p95"] for r in reps)},
        "keypoint_error_m": {"mean": round(wmean("keypoint_error_m", "mean"), 4)},
        "limit_clamps": int(sum(r["limit_clamps"] for r in reps)),
        "conventions": sorted({r["convention"] for r in reps}),
        **_issues(clips),
    }


def _issues(clips: list[dict]) -> dict:
    """Which clips have discontinuities, dropped calibration frames, raised supports, timing flags,
    and which stand still off balance on more than quality.OFF_BALANCE_SHARE of their still frames."""
    from anyskill_cli.motion import quality

    def named(test) -> list[str]:
        return sorted(c["name"] for c in clips if test(c["report"]))

    return {
        "discontinuities": {"frames": int(sum(c["report"].get("discontinuities", {}).get("frames", 0) for c in clips)),
                            "clips": named(lambda r: r.get("discontinuities", {}).get("frames", 0) > 0)},
        "calibration_clips": named(lambda r: sum(r.get("calibration_frames", [0, 0])) > 0),
        "raised_support_clips": named(lambda r: r.get("raised_frames", 0) > 0),
        "timing_flag_clips": named(lambda r: bool(r.get("timing", {}).get("flags"))),
        "off_balance_clips": named(lambda r: r.get("still_balance", {}).get("com_outside_support_fraction", 0.0)
                                   > quality.OFF_BALANCE_SHARE),
    }
