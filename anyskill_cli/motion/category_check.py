"""The categoriser measured against a labelled clip index (`anyskill motions categories-check`).

The index is a Markdown table with one row per clip: | `file` | ... | motion | ... | category | ...
(the layout of ../shared/mocap/README.md: columns "file", "motion" and "category"). Its categories
(locomotion, dance, acrobatics, gesture, interaction, sit-stand) say what the clip is, not our
groups, so they are mapped to the expected (primary, secondary) by EXPECTED plus a few words of
the motion description (RULES); the mapping is data here so it can be read and argued with.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from anyskill_cli.errors import InputFileError
from anyskill_cli.motion.categories import PRIMARY, SECONDARY, MotionFeatures, classify

# index category -> expected (primary, secondary) when no rule below applies
EXPECTED = {
    "locomotion": ("walk", "none"),
    "dance": ("complex", "dance"),
    "acrobatics": ("complex", "none"),
    "gesture": ("idle", "none"),
    "interaction": ("idle", "none"),
    "sit-stand": ("complex", "none"),
}
# (index category, words in the description, expected primary or None, expected secondary or None)
RULES = [
    ("locomotion", ("jump", "hop"), "complex", "jump"),
    ("acrobatics", ("punch", "kick", "karate", "sword", "slash", "strik", "martial"), None, "attack"),
    ("acrobatics", ("backflip", "cartwheel"), None, "jump"),
    ("interaction", ("dribbles", "runs"), "walk", None),
]


@dataclass
class Labelled:
    file: str  # path relative to the index's folder
    motion: str
    category: str
    expected: tuple[str, str]


def expected_labels(category: str, motion: str) -> tuple[str, str]:
    if category not in EXPECTED:
        raise ValueError(f"unknown index category {category!r}")
    primary, secondary = EXPECTED[category]
    text = motion.lower()
    for cat, words, p, s in RULES:
        if cat == category and any(w in text for w in words):
            primary, secondary = p or primary, s or secondary
    return primary, secondary


def read_index(path: str | Path) -> list[Labelled]:
    """Rows of the clip index table whose category is one we map."""
    p = Path(path)
    if not p.is_file():
        raise InputFileError(p, "no such clip index; pass the README.md that lists the clips (--index)")
    rows: list[Labelled] = []
    header: list[str] | None = None
    for line in p.read_text().splitlines():
        if not line.startswith("|"):
            header = None if not line.strip() else header
            continue
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if header is None:
            header = [c.lower() for c in cells]
            continue
        if set("".join(cells)) <= set("-: "):
            continue
        if not {"file", "motion", "category"} <= set(header) or len(cells) != len(header):
            continue
        row = dict(zip(header, cells))
        if row["category"] in EXPECTED:
            rows.append(Labelled(row["file"].strip("`"), row["motion"], row["category"], expected_labels(row["category"], row["motion"])))
    if not rows:
        raise InputFileError(p, "no clip table with file, motion and category columns found")
    return rows


def _match(source: str, rows: list[Labelled]) -> Labelled | None:
    s = Path(source).as_posix()
    hits = [r for r in rows if s == r.file or s.endswith("/" + r.file)]
    return max(hits, key=lambda r: len(r.file)) if hits else None


@dataclass
class CheckResult:
    clips: list[dict]  # name, file, category, expected, predicted
    primary: np.ndarray  # confusion counts, expected (rows) x predicted (columns), PRIMARY order
    secondary: np.ndarray  # SECONDARY order
    by_category: dict[str, dict[str, int]]  # index category -> predicted secondary counts

    def agreement(self) -> dict[str, float]:
        n = max(len(self.clips), 1)
        both = sum(c["expected"] == c["predicted"] for c in self.clips)
        return {"primary": round(float(np.trace(self.primary)) / n, 3), "secondary": round(float(np.trace(self.secondary)) / n, 3),
                "both": round(both / n, 3), "clips": len(self.clips)}


def check(report: dict, rows: list[Labelled]) -> CheckResult:
    """Confusion of `classify` on a library's report.json features against the index labels."""
    clips = []
    P = np.zeros((len(PRIMARY), len(PRIMARY)), int)
    S = np.zeros((len(SECONDARY), len(SECONDARY)), int)
    by_cat: dict[str, dict[str, int]] = {}
    for name, rec in report.get("clips", {}).items():
        row = _match(rec.get("source", ""), rows)
        if row is None or "features" not in rec:
            continue
        pred = classify(MotionFeatures(**rec["features"]))
        P[PRIMARY.index(row.expected[0]), PRIMARY.index(pred[0])] += 1
        S[SECONDARY.index(row.expected[1]), SECONDARY.index(pred[1])] += 1
        by_cat.setdefault(row.category, {g: 0 for g in SECONDARY})[pred[1]] += 1
        clips.append({"name": name, "file": row.file, "category": row.category, "expected": row.expected, "predicted": pred})
    if not clips:
        raise InputFileError("report.json", "no clip of this library is listed in the index; retarget the indexed folder first")
    return CheckResult(clips, P, S, by_cat)


def format_matrix(m: np.ndarray, names: tuple[str, ...], title: str) -> str:
    w = max(len(n) for n in names) + 1
    lines = [f"{title} (rows: expected from the index, columns: predicted)", " " * w + "".join(f"{n:>{w}s}" for n in names)]
    for n, row in zip(names, m):
        lines.append(f"{n:<{w}s}" + "".join(f"{v:>{w}d}" for v in row))
    return "\n".join(lines)
