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


#: every range flag's help says the same (kinematics --travel/--rack/--roll, sweep --param)
RANGE_HELP = "A:B:STEP from A to B in steps of STEP (B included when on the grid)"


def parse_param(text: str):
    """``--param PATH=A:B:STEP`` (the same range as every other flag, :func:`parse_range`),
    ``PATH=V`` or ``PATH=V1,V2,...``: a :class:`~suspopt.study.schema.sweep.
    SweepParameter` (a range as [A, its last station] with the stations' count)."""
    from ..study.schema.sweep import SweepParameter

    path, eq, spec = text.partition("=")
    if not eq or not path.strip() or not spec.strip():
        raise InputError(f"--param {text!r}: write PATH=A:B:STEP or PATH=V1,V2,...",
                         key="param")
    try:
        if ":" in spec:
            x = parse_range(spec, "param")
            if len(x) == 1:
                return SweepParameter(path=path.strip(), values=[float(x[0])])
            return SweepParameter(path=path.strip(), range=[float(x[0]), float(x[-1])],
                                  steps=len(x))
        return SweepParameter(path=path.strip(),
                              values=[float(v) for v in spec.split(",") if v.strip()])
    except InputError as err:
        raise InputError(f"--param {text!r}: {err.reason}", key="param") from None
    except (ValueError, TypeError) as err:
        # pydantic: its first error's message (the text's last line is a help URL)
        why = err.errors()[0]["msg"].removeprefix("Value error, ") \
            if hasattr(err, "errors") else str(err)
        raise InputError(f"--param {text!r}: {why}", key="param") from None
