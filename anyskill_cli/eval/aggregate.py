"""`anyskill eval study aggregate`: rating CSVs + the study key -> the paper's Table 1 layout.

    run(AggregateConfig(ratings=["r1.csv", "r2.csv"], key="study/key.json", out="results"))

Per method and criterion: mean rating, a 95% bootstrap interval that resamples raters (ratings of
one rater are not independent), and the numbers of raters and ratings. Inter-rater agreement per
criterion: Krippendorff's alpha (interval metric, with a bootstrap interval over clips) and
ICC(2,k). Raters are flagged when their two ratings of a repeated clip differ by more than
`repeat_tolerance` points on average over the criteria, or when they gave one value to everything;
flagged raters are left out of the table unless `keep_flagged`. Writes table.md, table.csv and
aggregate.json into `out` (each atomically).
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from anyskill_cli.config import field
from anyskill_cli.errors import AnyskillError, InputFileError
from anyskill_cli.eval import agreement
from anyskill_cli.eval.metrics import bootstrap_ci
from anyskill_cli.eval.study import CRITERIA, KEY_FORMAT, KEY_VERSION


@dataclass
class AggregateConfig:
    ratings: list[str] = field([], "rating CSV files downloaded from the study page")
    key: str = field("", "the study's key.json (or the study folder holding it)")
    out: str | None = field(None, "folder for table.md, table.csv and aggregate.json (default: print only)")
    confidence: float = field(0.95, "confidence level of the bootstrap intervals")
    n_resamples: int = field(2000, "bootstrap resamples")
    seed: int = field(0, "bootstrap seed")
    repeat_tolerance: float = field(2.0, "largest mean difference (points) between a rater's two ratings of a repeated clip")
    keep_flagged: bool = field(False, "keep flagged raters in the table")

    def validate(self) -> None:
        if not self.ratings:
            raise AnyskillError("eval study aggregate: give at least one ratings CSV")
        if not self.key:
            raise AnyskillError("eval study aggregate: --key is required (the study's key.json)")
        if not 0 < self.confidence < 1:
            raise AnyskillError(f"--confidence {self.confidence}: use a value between 0 and 1, e.g. 0.95")
        if self.n_resamples < 1:
            raise AnyskillError(f"--n-resamples {self.n_resamples}: must be at least 1")


@dataclass
class Rating:
    rater: str
    clip: str
    values: dict[str, float]
    where: str  # file:line, for messages


def load_key(path: str | Path) -> dict[str, Any]:
    """The study key written by `study make`; a folder means its key.json."""
    p = Path(path)
    if p.is_dir():
        p = p / "key.json"
    if not p.is_file():
        raise AnyskillError(f"--key {path}: no key file; give the key.json that `anyskill eval study make` wrote")
    try:
        key = json.loads(p.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise InputFileError(p, f"not readable JSON ({exc})") from None
    if not isinstance(key, dict) or key.get("format") != KEY_FORMAT:
        raise InputFileError(p, f"not a study key (format {KEY_FORMAT!r}); give the key.json of the study")
    if key.get("version", 0) > KEY_VERSION:
        raise InputFileError(p, f"study key version {key['version']} is newer than this anyskill reads ({KEY_VERSION}); upgrade anyskill")
    return key


def read_ratings(paths: list[str], key: dict[str, Any]) -> list[Rating]:
    """Every row of the CSVs, checked against the key: ids, rater codes, criteria and the 0-10 range."""
    criteria = key["criteria"]
    lo, hi = key["scale"]
    out: list[Rating] = []
    seen: dict[tuple[str, str], str] = {}
    for path in paths:
        p = Path(path)
        if not p.is_file():
            raise AnyskillError(f"{p}: ratings file not found")
        with p.open(newline="", encoding="utf-8-sig") as fh:
            reader = csv.DictReader(fh)
            columns = reader.fieldnames or []
            missing = [c for c in ("rater", "clip", *criteria) if c not in columns]
            if missing:
                raise InputFileError(p, f"missing column(s) {', '.join(missing)}; use the CSV the study page downloads")
            rows = list(reader)
        if not rows:
            raise InputFileError(p, "no ratings in the file")
        for line, row in enumerate(rows, start=2):
            where = f"{p}:{line}"
            if row.get("study") and row["study"] != key["study"]:
                raise AnyskillError(f"{where}: study {row['study']!r} is not the key's {key['study']!r}; "
                                    "give the key of the study these ratings come from")
            clip, rater = (row.get("clip") or "").strip(), (row.get("rater") or "").strip()
            if clip not in key["clips"]:
                raise AnyskillError(f"{where}: clip id {clip!r} is not in the key; were these ratings made for another study?")
            if rater not in key["raters"]:
                raise AnyskillError(f"{where}: rater code {rater!r} is not one of the study's ({', '.join(list(key['raters'])[:3])}, ...)")
            values = {}
            for c in criteria:
                text = (row.get(c) or "").strip()
                if not text:
                    raise AnyskillError(f"{where}: no {c} rating; every clip needs all {len(criteria)} criteria rated")
                try:
                    v = float(text)
                except ValueError:
                    raise AnyskillError(f"{where}: {c} = {text!r} is not a number from {lo} to {hi}") from None
                if not (lo <= v <= hi):
                    raise AnyskillError(f"{where}: {c} = {text} is outside {lo}-{hi}")
                values[c] = v
            if (rater, clip) in seen:
                raise AnyskillError(f"{where}: rater {rater} already rated clip {clip} at {seen[rater, clip]}; give each rater's CSV once")
            seen[rater, clip] = where
            out.append(Rating(rater, clip, values, where))
    return out


def rater_flags(ratings: list[Rating], key: dict[str, Any], tolerance: float) -> dict[str, dict[str, Any]]:
    """Per rater: number of ratings, the repeat differences and the reasons to flag them (if any)."""
    by_rater: dict[str, dict[str, Rating]] = {}
    for r in ratings:
        by_rater.setdefault(r.rater, {})[r.clip] = r
    out = {}
    for rater, mine in sorted(by_rater.items()):
        flags, diffs = [], []
        for cid, info in key["clips"].items():
            original = info.get("repeat_of")
            if original and cid in mine and original in mine:
                a, b = mine[cid].values, mine[original].values
                diffs.append(float(np.mean([abs(a[c] - b[c]) for c in key["criteria"]])))
        if any(d > tolerance for d in diffs):
            flags.append(f"attention check failed (repeated clip rated {max(diffs):.1f} points apart on average)")
        values = {v for r in mine.values() for v in r.values.values()}
        if len(mine) > 1 and len(values) == 1:
            flags.append(f"gave {values.pop():g} to everything")
        out[rater] = {"ratings": len(mine), "repeat_differences": diffs, "flags": flags, "flagged": bool(flags)}
    return out


def _finite(x: float) -> float | None:
    return float(x) if x is not None and math.isfinite(x) else None


def summarize(ratings: list[Rating], key: dict[str, Any], cfg: AggregateConfig) -> dict[str, Any]:
    """The aggregate as a JSON-ready dict (methods, agreement, raters)."""
    raters = rater_flags(ratings, key, cfg.repeat_tolerance)
    used = [r for r in ratings if not key["clips"][r.clip].get("repeat_of")  # repeats only check attention
            and (cfg.keep_flagged or not raters[r.rater]["flagged"])]
    methods: dict[str, Any] = {}
    for m in key["methods"]:
        mine = [r for r in used if key["clips"][r.clip]["method"] == m]
        groups = np.array([r.rater for r in mine])
        methods[m] = {}
        for c in key["criteria"]:
            v = np.array([r.values[c] for r in mine])
            lo, hi = bootstrap_ci(v, cfg.confidence, cfg.n_resamples, cfg.seed, groups=groups) if len(v) else (math.nan, math.nan)
            methods[m][c] = {"mean": _finite(float(v.mean())) if len(v) else None, "ci_low": _finite(lo),
                             "ci_high": _finite(hi), "raters": len(set(groups.tolist())), "ratings": int(len(v))}
    clips = {c: i for i, c in enumerate(sorted({r.clip for r in used}))}
    codes = {c: i for i, c in enumerate(sorted({r.rater for r in used}))}
    agree: dict[str, Any] = {}
    for c in key["criteria"]:
        mat = np.full((len(clips), len(codes)), np.nan)
        for r in used:
            mat[clips[r.clip], codes[r.rater]] = r.values[c]
        complete = mat[~np.isnan(mat).any(1)]
        lo, hi = agreement.alpha_interval(mat, cfg.confidence, min(cfg.n_resamples, 1000), cfg.seed)
        agree[c] = {"krippendorff_alpha": _finite(agreement.krippendorff_alpha(mat)), "alpha_ci_low": _finite(lo),
                    "alpha_ci_high": _finite(hi), "icc2k": _finite(agreement.icc2k(complete)),
                    "icc_clips": int(len(complete)), "raters": len(codes)}
    return {"study": key["study"], "confidence": cfg.confidence, "ratings_files": list(cfg.ratings),
            "keep_flagged": cfg.keep_flagged, "methods": methods, "agreement": agree, "raters": raters}


def _num(x: float | None, digits: int = 2) -> str:
    return "-" if x is None else f"{x:.{digits}f}"


def markdown_table(result: dict[str, Any]) -> str:
    """Table 1 layout: one row per method, a column per criterion with its interval."""
    names = {k: header for k, header, _, _ in CRITERIA}
    criteria = list(next(iter(result["methods"].values()), {}).keys())
    pct = round(100 * result["confidence"])
    lines = [f"| Method | {' | '.join(names.get(c, c) for c in criteria)} | raters | ratings |",
             "|---" * (len(criteria) + 3) + "|"]
    for m, stats in result["methods"].items():
        cells = [f"{_num(s['mean'])} [{_num(s['ci_low'])}, {_num(s['ci_high'])}]" for s in stats.values()]
        first = next(iter(stats.values()))
        lines.append(f"| {m} | {' | '.join(cells)} | {first['raters']} | {first['ratings']} |")
    lines.append("")
    lines.append(f"Mean rating (0-10) [{pct}% bootstrap interval over raters].")
    agree = result["agreement"]
    lines.append("Agreement, Krippendorff's alpha (interval) [interval over clips] / ICC(2,k): " + "; ".join(
        f"{names.get(c, c)} {_num(a['krippendorff_alpha'])} [{_num(a['alpha_ci_low'])}, {_num(a['alpha_ci_high'])}]"
        f" / {_num(a['icc2k'])}" for c, a in agree.items()) + ".")
    flagged = {r: v["flags"] for r, v in result["raters"].items() if v["flagged"]}
    if flagged:
        state = "kept in the table" if result["keep_flagged"] else "left out"
        lines.append(f"Flagged raters ({state}): " + "; ".join(f"{r}: {', '.join(f)}" for r, f in flagged.items()) + ".")
    return "\n".join(lines) + "\n"


def csv_rows(result: dict[str, Any]) -> list[list[Any]]:
    rows: list[list[Any]] = [["method", "criterion", "mean", "ci_low", "ci_high", "raters", "ratings"]]
    for m, stats in result["methods"].items():
        for c, s in stats.items():
            rows.append([m, c, s["mean"], s["ci_low"], s["ci_high"], s["raters"], s["ratings"]])
    return rows


def _write_atomic(path: Path, text: str) -> None:
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
    try:
        with os.fdopen(fd, "w", newline="") as fh:
            fh.write(text)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def run(cfg: AggregateConfig) -> tuple[dict[str, Any], str]:
    """Aggregate and (with `out`) write the files; returns the result and its Markdown table."""
    cfg.validate()
    key = load_key(cfg.key)
    result = summarize(read_ratings(cfg.ratings, key), key, cfg)
    table = markdown_table(result)
    if cfg.out:
        out = Path(cfg.out)
        out.mkdir(parents=True, exist_ok=True)
        buf = io.StringIO()
        csv.writer(buf, lineterminator="\n").writerows(csv_rows(result))
        _write_atomic(out / "table.csv", buf.getvalue())
        _write_atomic(out / "aggregate.json", json.dumps(result, indent=1) + "\n")
        _write_atomic(out / "table.md", table)
    return result, table
