"""Wall time per named section (steps/s and where an update's time goes)."""

from __future__ import annotations

import time
from collections import defaultdict


class Timer:
    """`with timer.section("simulation"): ...` accumulates seconds in `timer.totals[name]`."""

    def __init__(self) -> None:
        self.totals: dict[str, float] = defaultdict(float)

    def section(self, name: str) -> "_Section":
        return _Section(self, name)


class _Section:
    def __init__(self, timer: Timer, name: str):
        self.timer, self.name = timer, name

    def __enter__(self) -> None:
        self.t0 = time.perf_counter()

    def __exit__(self, *exc) -> None:
        self.timer.totals[self.name] += time.perf_counter() - self.t0
