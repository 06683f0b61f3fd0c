"""Sweep ranges on the command line: ``A:B:STEP`` or one value."""

from __future__ import annotations

import math

import numpy as np

from ..errors import InputError

MAX_POSITIONS = 1_000_000
MIN_STEP = 1e-6          # mm or deg


def parse_range(text: str, key: str) -> np.ndarray:
    """``A:B:STEP`` (inclusive of B when on the grid) or a single value ``A``."""
    if not text.strip():
        raise InputError("expected A:B:STEP or a single number, got nothing", key=key)
    parts = text.split(":")
    try:
        vals = [float(p) for p in parts]
    except ValueError:
        raise InputError(f"expected A:B:STEP or a single number, got {text!r}",
                         key=key) from None
    if not all(math.isfinite(v) for v in vals):
        raise InputError(f"values must be finite, got {text!r}", key=key)
    if len(vals) == 1:
        return np.array(vals)
    if len(vals) != 3:
        raise InputError(f"expected A:B:STEP, got {text!r}", key=key)
    a, b, step = vals
    if step <= 0:
        raise InputError(f"STEP must be positive, got {step:g}", key=key)
    if step < MIN_STEP:            # stations are rounded to 1e-9: finer steps collapse
        raise InputError(f"STEP {step:g} is finer than {MIN_STEP:g}", key=key)
    if b < a:
        raise InputError(f"B must not be below A, got {a:g}:{b:g}", key=key)
    count = (b - a) / step           # inf when B - A overflows (-1e308:1e308:1)
    if not count < MAX_POSITIONS:
        raise InputError(f"{a:g}:{b:g}:{step:g} has more than {MAX_POSITIONS} stations",
                         key=key)
    n = int(math.floor(count + 1e-9)) + 1
    return np.round(a + step * np.arange(n), 9)     # 0.1 steps without 0.30000000000000004
