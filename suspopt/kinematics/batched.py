"""Calling mapped CasADi functions on numpy arrays without DM conversions.

A call through ``Function.__call__`` turns every numpy argument into a DM, repeats an
input given at its unmapped size and turns each result back into numpy element by
element; for a 39-metric table of 1 001 stations that costs more than evaluating it.
:func:`evaluate` binds the arrays' memory to the function's own buffers
(``Function.buffer``) and fills numpy results in place.
"""

from __future__ import annotations

import casadi as ca
import numpy as np


def evaluate(fn: ca.Function, *args) -> list[np.ndarray]:
    """``fn(*args)`` as numpy arrays shaped like its outputs.

    Each argument is an array of the input's shape, or one column of it (repeated over
    the columns: a mapped function's shared parameters), or a scalar. Dense outputs
    only: a function with a sparse output is called the ordinary way."""
    if fn.n_in() != len(args):
        raise TypeError(f"{fn.name()} takes {fn.n_in()} inputs, {len(args)} given")
    if not all(fn.sparsity_out(i).is_dense() for i in range(fn.n_out())):
        return [np.array(r) for r in _as_list(fn(*args))]
    buf, run = fn.buffer()
    keep = []                 # the bound memory must outlive run()
    for i, a in enumerate(args):
        keep.append(_column_major(a, fn.size1_in(i), fn.size2_in(i), fn.name(), i))
        buf.set_arg(i, memoryview(keep[-1]))
    out = []
    for i in range(fn.n_out()):
        r, c = fn.size1_out(i), fn.size2_out(i)
        res = np.empty((c, r))                 # C order (c, r) = column-major (r, c)
        buf.set_res(i, memoryview(res.reshape(-1)))
        out.append(res.T)
    run()
    return out


def _column_major(a, rows: int, cols: int, name: str, i: int) -> np.ndarray:
    a = np.asarray(a, float)
    if a.size == rows * cols:
        flat = a.reshape(rows, cols).ravel(order="F") if rows > 1 and cols > 1 else \
            a.ravel()
    elif a.size == rows:                       # one column, repeated
        flat = np.tile(a.ravel(), cols)
    elif a.size == 1:
        flat = np.full(rows * cols, float(a.ravel()[0]))
    else:
        raise ValueError(f"{name} input {i} is {rows}x{cols}; got shape {a.shape}")
    return np.ascontiguousarray(flat)


def _as_list(res):
    return res if isinstance(res, (list, tuple)) else [res]


class BySize:
    """Vectorised variants of a function, built once per number of stations."""

    def __init__(self, make):
        self.make = make
        self.cache = {}

    def __call__(self, n: int) -> ca.Function:
        if n not in self.cache:
            self.cache[n] = self.make(n)
        return self.cache[n]
