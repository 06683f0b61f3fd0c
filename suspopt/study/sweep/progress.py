"""A sweep's pace as its progress bar shows it: the rate and the time left, both from
the points this run has computed over the time since it started computing (points a
resumed sweep found stored are not counted as work done now)."""

from __future__ import annotations

import time


class Pace:
    """``update(done, total)`` -> (points per second, seconds left), None while unknown
    (before this run's first batch has finished). The first call marks the start: the
    time and the points already done."""

    def __init__(self, clock=time.monotonic):
        self.clock = clock
        self.t0: float | None = None
        self.n0 = 0

    def update(self, done: int, total: int) -> tuple[float | None, float | None]:
        now = self.clock()
        if self.t0 is None:
            self.t0, self.n0 = now, done
        dt, n = now - self.t0, done - self.n0
        if dt <= 0 or n <= 0:
            return None, (0.0 if done >= total else None)
        rate = n / dt
        return rate, max(total - done, 0) / rate


def rate_text(rate: float | None) -> str:
    """'1,234 points/s', '12.5 points/s', '0.42 points/s'; '' while unknown."""
    if rate is None:
        return ""
    digits = 0 if rate >= 100 else 1 if rate >= 10 else 2
    return f"{rate:,.{digits}f} points/s"


def eta_text(seconds: float | None) -> str:
    """'ETA 0:42', 'ETA 1:02:03'; 'ETA —' while unknown."""
    if seconds is None:
        return "ETA —"
    s = int(round(seconds))
    h, rest = divmod(s, 3600)
    m, s = divmod(rest, 60)
    return f"ETA {h}:{m:02d}:{s:02d}" if h else f"ETA {m}:{s:02d}"
