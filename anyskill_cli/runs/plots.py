"""Learning-curve PNGs from a metrics JSONL (matplotlib when importable, else drawn with cv2).

Each trainer names its own panels (metric keys); every run directory refreshes its PNG during training.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np



def read_metrics(path: str | Path) -> list[dict]:
    p = Path(path)
    if not p.is_file():
        return []
    rows = []
    for line in p.read_text().splitlines():
        try:
            rows.append(json.loads(line))
        except json.JSONDecodeError:  # a line being written while we read
            continue
    return rows


def series(rows: list[dict], key: str) -> tuple[np.ndarray, np.ndarray]:
    xs, ys = [], []
    for r in rows:
        v = r.get(key)
        if isinstance(v, (int, float)) and math.isfinite(v):
            xs.append(r.get("update", len(xs)))
            ys.append(v)
    return np.asarray(xs, dtype=float), np.asarray(ys, dtype=float)


def smooth(y: np.ndarray, frac: float = 0.05) -> np.ndarray:
    k = max(1, int(len(y) * frac))
    if k == 1:
        return y
    c = np.cumsum(np.concatenate([[0.0], y]))
    out = np.empty_like(y)
    for i in range(len(y)):
        lo = max(0, i - k + 1)
        out[i] = (c[i + 1] - c[lo]) / (i + 1 - lo)
    return out


def plot_learning_curves(metrics_path: str | Path, out_path: str | Path, keys: tuple[str, ...]) -> Path:
    """Draw one panel per key (raw in light grey, smoothed in blue); returns the PNG path."""
    rows = read_metrics(metrics_path)
    out = Path(out_path)
    out.parent.mkdir(parents=True, exist_ok=True)
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        _plot_cv2(rows, out, keys)
        return out
    cols = 4
    nrows = math.ceil(len(keys) / cols)
    fig, axes = plt.subplots(nrows, cols, figsize=(4 * cols, 2.8 * nrows), squeeze=False)
    for ax, key in zip(axes.flat, keys):
        x, y = series(rows, key)
        clipped = False
        if len(y):
            ax.plot(x, y, color="0.8", lw=0.8)
            ax.plot(x, smooth(y), color="tab:blue", lw=1.5)
            lo, hi, clipped = y_range(y)
            ax.set_ylim(lo, hi)
        ax.set_title(key + (" (clipped)" if clipped else ""), fontsize=9)
        ax.tick_params(labelsize=7)
    for ax in list(axes.flat)[len(keys):]:
        ax.axis("off")
    fig.tight_layout()
    tmp = out.with_name(out.stem + ".tmp.png")
    fig.savefig(tmp, dpi=80)
    plt.close(fig)
    tmp.replace(out)
    return out


def y_range(y: np.ndarray) -> tuple[float, float, bool]:
    """(low, high, clipped) of a panel's y axis: the data's range, except that values further than
    3x the 5-95% spread outside that spread are left off the scale (a single loss spike of 5e6 in
    the first update would otherwise flatten the rest of the curve to a line)."""
    q_lo, q_hi = (float(v) for v in np.quantile(y, [0.05, 0.95]))
    spread = q_hi - q_lo
    lo, hi = max(float(y.min()), q_lo - 3.0 * spread), min(float(y.max()), q_hi + 3.0 * spread)
    clipped = lo > float(y.min()) or hi < float(y.max())
    if hi - lo < 1e-12:
        lo, hi = lo - 0.5, hi + 0.5
    return lo, hi, clipped


def _fmt(v: float) -> str:
    return f"{v:.3g}"


def _plot_cv2(rows: list[dict], out: Path, keys: tuple[str, ...]) -> None:
    import cv2

    cols, pw, ph = 4, 320, 200
    nrows = math.ceil(len(keys) / cols)
    img = np.full((ph * nrows, pw * cols, 3), 255, np.uint8)
    font = cv2.FONT_HERSHEY_SIMPLEX
    for i, key in enumerate(keys):
        ox, oy = (i % cols) * pw, (i // cols) * ph
        left, right, top, bottom = ox + 48, ox + pw - 10, oy + 24, oy + ph - 24
        cv2.rectangle(img, (left, top), (right, bottom), (180, 180, 180), 1)
        x, y = series(rows, key)
        clipped = False
        if len(y):
            y_lo, y_hi, clipped = y_range(y)
        cv2.putText(img, key + (" (clipped)" if clipped else ""), (ox + 8, oy + 16), font, 0.45,
                    (0, 0, 0), 1, cv2.LINE_AA)
        if len(y) == 0:
            continue
        x_lo, x_hi = float(x.min()), float(max(x.max(), x.min() + 1))

        def pts(yy: np.ndarray) -> np.ndarray:
            px = left + (x - x_lo) / (x_hi - x_lo) * (right - left)
            py = np.clip(bottom - (yy - y_lo) / (y_hi - y_lo) * (bottom - top), top, bottom)
            return np.stack([px, py], -1).round().astype(np.int32).reshape(-1, 1, 2)

        cv2.polylines(img, [pts(y)], False, (200, 200, 200), 1, cv2.LINE_AA)
        cv2.polylines(img, [pts(smooth(y))], False, (180, 90, 20), 2, cv2.LINE_AA)
        for val, yy in ((y_hi, top + 8), (y_lo, bottom)):
            cv2.putText(img, _fmt(val), (ox + 2, yy), font, 0.35, (60, 60, 60), 1, cv2.LINE_AA)
        cv2.putText(img, f"{x_lo:.0f}", (left, bottom + 14), font, 0.35, (60, 60, 60), 1, cv2.LINE_AA)
        cv2.putText(img, f"{x_hi:.0f} upd", (right - 60, bottom + 14), font, 0.35, (60, 60, 60), 1, cv2.LINE_AA)
    tmp = out.with_name(out.stem + ".tmp.png")
    cv2.imwrite(str(tmp), img)
    tmp.replace(out)
