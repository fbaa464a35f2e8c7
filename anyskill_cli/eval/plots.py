"""Bar charts of an evaluation's summary table (`anyskill eval --plot`), drawn with OpenCV.

One panel per measure: CLIP_S per scorer (with its 95% bootstrap interval as a whisker), text
retrieval per scorer (with chance as a dashed line), fall rate, foot skating and jerk. One bar per
row of the table, labelled with its method (and text, when methods repeat over texts).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

BAR_H, GAP, LABEL_W, PLOT_W, TITLE_H = 18, 6, 300, 360, 30
COLOURS = [(180, 110, 30), (40, 140, 230), (60, 170, 60), (50, 50, 200), (160, 80, 160)]


def _panel(title: str, labels: list[str], values: list[float | None], whiskers: list[tuple[float, float] | None],
           reference: float | None = None) -> np.ndarray:
    import cv2

    n = len(labels)
    img = np.full((TITLE_H + n * (BAR_H + GAP) + 30, LABEL_W + PLOT_W + 70, 3), 255, np.uint8)
    cv2.putText(img, title, (8, 20), cv2.FONT_HERSHEY_SIMPLEX, 0.55, (0, 0, 0), 1, cv2.LINE_AA)
    finite = [v for v in values if v is not None and np.isfinite(v)]
    finite += [w for pair in whiskers if pair for w in pair if np.isfinite(w)]
    finite += [reference] if reference is not None else []
    lo = min(0.0, min(finite, default=0.0))
    hi = max(0.0, max(finite, default=1.0))
    hi = hi if hi > lo else lo + 1.0
    x = lambda v: int(LABEL_W + (v - lo) / (hi - lo) * PLOT_W)  # noqa: E731
    for i, (label, v) in enumerate(zip(labels, values)):
        top = TITLE_H + i * (BAR_H + GAP)
        cv2.putText(img, label[:44], (8, top + BAR_H - 5), cv2.FONT_HERSHEY_SIMPLEX, 0.42, (40, 40, 40), 1, cv2.LINE_AA)
        if v is None or not np.isfinite(v):
            cv2.putText(img, "-", (x(0.0) + 4, top + BAR_H - 5), cv2.FONT_HERSHEY_SIMPLEX, 0.42, (90, 90, 90), 1)
            continue
        a, b = sorted((x(0.0), x(v)))
        cv2.rectangle(img, (a, top), (max(b, a + 1), top + BAR_H), COLOURS[i % len(COLOURS)], -1)
        if whiskers[i]:
            w0, w1 = x(whiskers[i][0]), x(whiskers[i][1])
            mid = top + BAR_H // 2
            cv2.line(img, (w0, mid), (w1, mid), (0, 0, 0), 1)
            cv2.line(img, (w0, mid - 4), (w0, mid + 4), (0, 0, 0), 1)
            cv2.line(img, (w1, mid - 4), (w1, mid + 4), (0, 0, 0), 1)
        cv2.putText(img, f"{v:.3g}", (max(a, b) + 6, top + BAR_H - 5), cv2.FONT_HERSHEY_SIMPLEX, 0.4, (0, 0, 0), 1,
                    cv2.LINE_AA)
    axis_y = TITLE_H + n * (BAR_H + GAP)
    cv2.line(img, (x(0.0), TITLE_H - 4), (x(0.0), axis_y), (0, 0, 0), 1)
    if reference is not None:
        for y in range(TITLE_H - 4, axis_y, 6):
            cv2.line(img, (x(reference), y), (x(reference), y + 3), (0, 0, 200), 1)
    for v in (lo, hi):
        cv2.putText(img, f"{v:.3g}", (x(v) - 10, axis_y + 18), cv2.FONT_HERSHEY_SIMPLEX, 0.38, (60, 60, 60), 1)
    return img


def summary_chart(rows: list[dict[str, Any]], scorers: list[str], path: Path) -> Path:
    """Write the bar charts of `rows` (eval_info.json's methods) to `path` (PNG); returns it."""
    import cv2

    names = [r["method"] for r in rows]
    repeated = len(set(names)) < len(names)
    labels = [f"{r['method']} / {r['text']}" if repeated else r["method"] for r in rows]
    panels = []
    for s in scorers:
        panels.append(_panel(f"CLIP_S {s} (95% interval)", labels, [r["scores"][s]["clip_s"] for r in rows],
                             [tuple(r["scores"][s]["ci95"]) for r in rows]))
        chance = rows[0]["scores"][s]["retrieval_chance"] if rows else None
        panels.append(_panel(f"text retrieval {s} (red: chance)", labels, [r["scores"][s]["retrieval"] for r in rows],
                             [None] * len(rows), chance))
    panels.append(_panel("fall rate (episodes that fell)", labels,
                         [r["motion"]["fell_episodes"] / max(1, r["episodes"]) for r in rows], [None] * len(rows)))
    panels.append(_panel("foot skating (m/s)", labels, [r["motion"].get("foot_skating_mps") for r in rows], [None] * len(rows)))
    panels.append(_panel("mean jerk (m/s^3)", labels, [r["motion"].get("mean_jerk_mps3") for r in rows], [None] * len(rows)))
    width = max(p.shape[1] for p in panels)
    sheet = np.concatenate([np.pad(p, ((0, 0), (0, width - p.shape[1]), (0, 0)), constant_values=255) for p in panels])
    path.parent.mkdir(parents=True, exist_ok=True)
    cv2.imwrite(str(path), sheet)
    return path
