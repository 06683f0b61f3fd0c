"""Numbers and traces as ``report_data.json`` stores them (every section's producer)."""

from __future__ import annotations

import math

import numpy as np

MAX_POINTS = 400               # per trace: enough for a smooth curve, a small file


def trace(x, n: int = MAX_POINTS) -> list:
    """A trace as a JSON list (at most ``n`` points, 6 significant digits, NaN -> null)."""
    a = np.asarray(x, float).ravel()
    if a.size > n:
        a = a[np.unique(np.linspace(0, a.size - 1, n).round().astype(int))]
    return [float(f"{v:.6g}") if math.isfinite(v) else None for v in a]


def number(v):
    """A float, or None where it is not finite."""
    v = float(v)
    return v if math.isfinite(v) else None
