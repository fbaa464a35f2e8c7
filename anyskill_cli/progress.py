"""A dependency-free progress bar with rate and ETA, written to stderr.

On a terminal the bar redraws in place. Into a file or pipe (a job under `nohup`), it writes one
plain line per `log_every` seconds instead, so a log shows how far a long job has got; a job that
ends sooner writes nothing there."""

from __future__ import annotations

import sys
import time


class Progress:
    """`with Progress(total, "retarget") as bar: bar.update(n, note="clip.bvh")`."""

    def __init__(self, total: float, desc: str = "", unit: str = "it", stream=None, enabled: bool | None = None,
                 log_every: float = 60.0, time_limit: float | None = None):
        self.total = max(float(total), 1e-9)
        self.desc = desc
        self.unit = unit
        self.stream = stream or sys.stderr
        tty = self.stream.isatty()
        self.enabled = tty if enabled is None else enabled
        # Lines rather than a redrawn bar: not a terminal and not told to be quiet.
        self.log_every = log_every if (enabled is None and not tty) else None
        self.time_limit = time_limit  # seconds after which the job stops whatever its count (an ETA cap)
        self.n = 0.0
        self.start = time.perf_counter()
        self._last = 0.0
        self._logged = self.start
        self._lines = 0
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
        if self.log_every is not None:
            if now - self._logged >= self.log_every:
                self._logged = now
                self._log(now)
            return
        if now - self._last > 0.1 or self.n >= self.total:
            self._last = now
            self._draw(now)

    def _numbers(self, now: float) -> tuple[float, float, str]:
        elapsed = now - self.start
        frac = min(self.n / self.total, 1.0)
        rate = self.n / elapsed if elapsed > 0 else 0.0
        eta = (self.total - self.n) / rate if rate > 0 else float("nan")
        if self.time_limit:
            left = max(self.time_limit - elapsed, 0.0)
            eta = left if eta != eta else min(eta, left)
        return frac, rate, "?" if eta != eta else f"{eta:5.0f}s"

    def _draw(self, now: float) -> None:
        if not self.enabled:
            return
        frac, rate, eta_s = self._numbers(now)
        width = 24
        filled = int(frac * width)
        bar = "#" * filled + "-" * (width - filled)
        line = f"\r{self.desc} [{bar}] {frac * 100:5.1f}% {rate:8.1f} {self.unit}/s eta {eta_s} {self.note[:30]:30s}"
        self.stream.write(line)
        self.stream.flush()

    def _log(self, now: float) -> None:
        frac, rate, eta_s = self._numbers(now)
        note = f" {self.note}" if self.note else ""
        self.stream.write(f"{self.desc}: {frac * 100:.1f}% ({self.n:g} of {self.total:g} {self.unit}) "
                          f"{rate:.1f} {self.unit}/s, {now - self.start:.0f}s in, eta {eta_s.strip()}{note}\n")
        self.stream.flush()
        self._lines += 1

    def close(self) -> None:
        if self.log_every is not None:
            if self._lines:
                self._log(time.perf_counter())
            return
        if self.enabled:
            self._draw(time.perf_counter())
            self.stream.write("\n")
            self.stream.flush()
