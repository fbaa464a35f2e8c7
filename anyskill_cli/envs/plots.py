"""Cross-check plots drawn with OpenCV (matplotlib is not a dependency): one PNG per clip."""

from __future__ import annotations

from pathlib import Path

import numpy as np

W, H, PAD = 900, 230, 50
COLORS = {"mujoco": (200, 90, 30), "pybullet": (40, 140, 230), "reference": (60, 60, 60)}  # BGR


def _panel(img: np.ndarray, top: int, title: str, t: np.ndarray, lines: dict[str, np.ndarray], lo: float, hi: float) -> None:
    import cv2

    x0, x1, y0, y1 = PAD + 20, W - 20, top + 25, top + H - 30
    cv2.rectangle(img, (x0, y0), (x1, y1), (180, 180, 180), 1)
    cv2.putText(img, title, (x0, top + 18), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (0, 0, 0), 1, cv2.LINE_AA)
    hi = hi if hi > lo else lo + 1.0
    for k in range(3):
        v = lo + (hi - lo) * k / 2
        y = int(y1 - (y1 - y0) * k / 2)
        cv2.putText(img, f"{v:.2f}", (5, y + 4), cv2.FONT_HERSHEY_SIMPLEX, 0.4, (90, 90, 90), 1, cv2.LINE_AA)
    span = max(float(t[-1] - t[0]), 1e-6)
    legend_x = x1  # the legend runs right to left along the title line, above the curves
    for k, (name, y) in enumerate(lines.items()):
        px = x0 + (t - t[0]) / span * (x1 - x0)
        py = y1 - (np.clip(y, lo, hi) - lo) / (hi - lo) * (y1 - y0)
        pts = np.stack([px, py], -1).astype(np.int32).reshape(-1, 1, 2)
        color = COLORS.get(name.split(" ")[0], (0, 160, 0))
        cv2.polylines(img, [pts], False, color, 2 if k == 0 else 1, cv2.LINE_AA)
        label = name.split(" ")[0]
        (w, _), _ = cv2.getTextSize(label, cv2.FONT_HERSHEY_SIMPLEX, 0.45, 1)
        legend_x -= w + 34
        cv2.line(img, (legend_x, top + 14), (legend_x + 20, top + 14), color, 2 if k == 0 else 1, cv2.LINE_AA)
        cv2.putText(img, label, (legend_x + 24, top + 18), cv2.FONT_HERSHEY_SIMPLEX, 0.45, color, 1, cv2.LINE_AA)
    cv2.putText(img, f"{t[-1]:.1f} s", (x1 - 40, y1 + 18), cv2.FONT_HERSHEY_SIMPLEX, 0.4, (90, 90, 90), 1, cv2.LINE_AA)


def _contacts(img: np.ndarray, top: int, t: np.ndarray, rows: dict[str, np.ndarray]) -> None:
    import cv2

    x0, x1 = PAD + 20, W - 20
    cv2.putText(img, "foot contact (right / left)", (x0, top + 18), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (0, 0, 0), 1, cv2.LINE_AA)
    span = max(float(t[-1] - t[0]), 1e-6)
    y = top + 30
    for name, c in rows.items():
        color = COLORS.get(name, (0, 160, 0))
        for foot in range(2):
            cv2.putText(img, f"{name[:3]} {'RL'[foot]}", (5, y + 10), cv2.FONT_HERSHEY_SIMPLEX, 0.4, color, 1, cv2.LINE_AA)
            for k in np.flatnonzero(c[:, foot]):
                xa = int(x0 + (t[k] - t[0]) / span * (x1 - x0))
                cv2.rectangle(img, (xa, y), (xa + max(1, (x1 - x0) // len(t)), y + 12), color, -1)
            y += 16


def plot_clip(path: Path, name: str, t: np.ndarray, curves: dict[str, dict[str, np.ndarray]], ref_height: np.ndarray, ref_contact: np.ndarray) -> None:
    """Body-position error, root height and foot contacts over time, one line per engine."""
    import cv2

    rows = 1 + len(curves)
    img = np.full((2 * H + 80 + 32 * rows, W, 3), 255, np.uint8)
    cv2.putText(img, name, (PAD, 22), cv2.FONT_HERSHEY_SIMPLEX, 0.6, (0, 0, 0), 1, cv2.LINE_AA)
    err = {f"{b} body error (m)": c["error"] for b, c in curves.items()}
    _panel(img, 30, "mean body position error vs reference (m)", t, err, 0.0, max(float(max(v.max() for v in err.values())), 0.05))
    heights = {"reference root height": ref_height, **{f"{b} root height": c["root_height"] for b, c in curves.items()}}
    hmax = max(float(v.max()) for v in heights.values())
    _panel(img, 30 + H, "root height (m)", t, heights, 0.0, max(hmax, 1.0))
    _contacts(img, 30 + 2 * H, t, {"reference": ref_contact, **{b: c["contact"] for b, c in curves.items()}})
    path.parent.mkdir(parents=True, exist_ok=True)
    if not cv2.imwrite(str(path), img):
        raise OSError(f"could not write {path}")
