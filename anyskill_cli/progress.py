"""A dependency-free progress bar with rate and ETA (writes to stderr, quiet when not a TTY)."""

from __future__ import annotations

import sys
import time


class Progress:
    """`with Progress(total, "retarget") as bar: bar.update(n, note="clip.bvh")`."""

    def __init__(self, total: float, desc: str = "", unit: str = "it", stream=None, enabled: bool | None = None):
        self.total = max(float(total), 1e-9)
        self.desc = desc
        self.unit = unit
        self.stream = stream or sys.stderr
        self.enabled = self.stream.isatty() if enabled is None else enabled
        self.n = 0.0
        self.start = time.perf_counter()
        self._last = 0.0
        self.note = ""

    def __enter__(self) -> "Progress":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def update(self, n: float = 1, note: str | None = None) -> None:
        self.n += n
        if note is not None:
            self.note = note
        now = time.perf_counter()
        if now - self._last > 0.1 or self.n >= self.total:
            self._last = now
            self._draw(now)

    def _draw(self, now: float) -> None:
        if not self.enabled:
            return
        elapsed = now - self.start
        frac = min(self.n / self.total, 1.0)
        rate = self.n / elapsed if elapsed > 0 else 0.0
        eta = (self.total - self.n) / rate if rate > 0 else float("nan")
        width = 24
        filled = int(frac * width)
        bar = "#" * filled + "-" * (width - filled)
        eta_s = "?" if eta != eta else f"{eta:5.0f}s"
        line = f"\r{self.desc} [{bar}] {frac * 100:5.1f}% {rate:8.1f} {self.unit}/s eta {eta_s} {self.note[:30]:30s}"
        self.stream.write(line)
        self.stream.flush()

    def close(self) -> None:
        if self.enabled:
            self._draw(time.perf_counter())
            self.stream.write("\n")
            self.stream.flush()
