"""Tables as CSV text without formatting each value in Python.

``pandas.DataFrame.to_csv(float_format="%.9g")`` calls the format once per value (about
45-70 us per row of a kinematics table). Here a float column becomes text with numpy
alone: each value is rounded to 9 significant digits (an integer mantissa and a decimal
exponent), its digits are laid into a fixed-width byte matrix -- positional notation for
exponents -4..8, scientific otherwise, trailing zeros dropped, as ``%.9g`` writes them
-- and the unused slots (zero bytes) are removed from the whole table at once.
"""

from __future__ import annotations

import csv
import io

import numpy as np

DIGITS = 9


def _float_bytes(v: np.ndarray) -> np.ndarray:
    """n x width uint8: the ``%.9g`` text of each value, zero bytes where unused."""
    with np.errstate(all="ignore"):
        return _floats(np.asarray(v, float).ravel())


#: the ASCII digits of every number below 10^5 (five each): a gather instead of
#: integer divisions per digit
_LUT = (((np.arange(100000)[:, None] // 10 ** np.arange(4, -1, -1)) % 10) + 48
        ).astype(np.uint8)
WIDTH = 17                # the longest: -0.000123456789, -1.23456789e-123
_P0 = 340
with np.errstate(over="ignore"):
    _P10 = 10.0 ** np.arange(-_P0, _P0)      # powers of ten by table, not by pow()
_U = np.uint8


def _floats(v: np.ndarray) -> np.ndarray:
    n, D = len(v), DIGITS
    finite = np.isfinite(v) & (v != 0)
    a = np.where(finite, np.abs(v), 1.0)
    e = np.floor(np.log10(a)).astype(np.int64)
    e += (a >= _P10[e + 1 + _P0]).astype(np.int64) - (a < _P10[e + _P0])
    scaled = a / _P10[e - D + 1 + _P0]                       # in [10^(D-1), 10^D)
    m = np.rint(scaled).astype(np.int64)                      # the D-digit mantissa
    up = m >= 10 ** D                                         # 9.9999999996 -> 10.0
    e, m = np.where(up, e + 1, e), np.where(up, m // 10, m)
    # a tie within rounding error, or an exponent whose power of ten is inexact: the
    # few such values are formatted one by one
    frac = np.abs(scaled - np.floor(scaled) - 0.5)
    odd = finite & ((frac < 1e-6) | (np.abs(e) > 280))
    m = np.clip(np.where(odd | ~finite, 10 ** (D - 1), m), 10 ** (D - 1), 10 ** D - 1)
    # the row's characters: 9 digits, ".", "0", "-", "e", the exponent's sign and digits
    src = np.empty((n, _SRC), np.uint8)
    hi, mid, lo = m // 1000000, (m // 1000) % 1000, m % 1000
    src[:, 0:3] = _digits3(hi)
    src[:, 3:6] = _digits3(mid)
    src[:, 6:9] = _digits3(lo)
    src[:, 9:13] = np.frombuffer(b".0-e", np.uint8)
    ae = np.abs(e)
    src[:, 13] = np.where(e < 0, 45, 43)
    src[:, 14:17] = _digits3(np.minimum(ae, 999))
    src[:, 17] = 0
    tz = np.where(lo != 0, _TZ3[lo], np.where(mid != 0, 3 + _TZ3[mid], 6 + _TZ3[hi]))
    ns = D - tz                                               # significant digits
    # one layout per (sign, exponent class): a column gather of its rows' characters;
    # a digit (or the point) past the significant ones becomes a zero byte, removed
    # with the others when the table is joined
    ecls = np.where((e >= -4) & (e < D), e + 4, 13 + (ae >= 100))
    group = (v < 0) * 16 + ecls
    out = np.zeros((n, WIDTH), np.uint8)
    for g in np.unique(group).tolist():
        rows = np.nonzero(group == g)[0]
        cols, digit = _group_layout(g)
        block = src[rows][:, cols]
        block[digit[None, :] >= ns[rows, None]] = 0
        out[rows, :len(cols)] = block
    zero = v == 0
    for text, mask in (("0", zero & ~np.signbit(v)), ("-0", zero & np.signbit(v)),
                       ("nan", np.isnan(v)), ("inf", v == np.inf), ("-inf", v == -np.inf)):
        if mask.any():
            out[mask] = 0
            out[np.ix_(mask, np.arange(len(text)))] = np.frombuffer(text.encode(), np.uint8)
    for k in np.nonzero(odd)[0]:
        text = np.frombuffer(f"{v[k]:.{D}g}".encode(), np.uint8)
        out[k] = 0
        out[k, :len(text)] = text
    return out


_SRC = 18                 # src columns: 0-8 digits, 9 ".", 10 "0", 11 "-", 12 "e",
_GROUPS: dict = {}        # 13 exponent sign, 14-16 exponent digits, 17 nothing
#: three ASCII digits of every number below 1000, one uint32 each (a 1-D gather), and
#: its count of trailing zeros
_LUT3 = np.hstack([_LUT[:1000, 2:], np.zeros((1000, 1), np.uint8)]).view(np.uint32).ravel()
_TZ3 = np.array([3] + [len(str(k)) - len(str(k).rstrip("0")) for k in range(1, 1000)],
                np.int64)


def _digits3(k: np.ndarray) -> np.ndarray:
    """n x 3 ASCII digits of integers 0-999."""
    return _LUT3[k].view(np.uint8).reshape(-1, 4)[:, :3]


def _group_layout(group: int):
    """(src columns, the digit index each shows: shown while below the value's count of
    significant digits; -1 always shown) of a layout group (see :func:`_floats`)."""
    if group not in _GROUPS:
        neg, ecls = divmod(group, 16)
        cols, digit = ([11], [-1]) if neg else ([], [])
        if ecls < 13:                                  # positional, e = ecls - 4
            e = ecls - 4
            if e < 0:
                cols += [10, 9] + [10] * (-e - 1) + list(range(DIGITS))
                digit += [-1] * (1 - e) + list(range(DIGITS))
            else:
                cols += list(range(e + 1)) + [9] + list(range(e + 1, DIGITS))
                digit += [-1] * (e + 1) + [e + 1] + list(range(e + 1, DIGITS))
        else:                                          # scientific
            cols += [0, 9] + list(range(1, DIGITS)) + [12, 13]
            digit += [-1, 1] + list(range(1, DIGITS)) + [-1, -1]
            cols += [14, 15, 16] if ecls == 14 else [15, 16]
            digit += [-1] * (3 if ecls == 14 else 2)
        _GROUPS[group] = (np.array(cols, np.intp), np.array(digit, np.int64))
    return _GROUPS[group]


def _squeeze(mat: np.ndarray) -> bytes:
    """The bytes of a matrix, its unused (zero) slots removed."""
    flat = mat.ravel()
    return flat[flat != 0].tobytes()


def _text_bytes(values) -> np.ndarray:
    """n x width uint8 of text cells, quoted as CSV needs."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="")
    cells = []
    for x in values:
        buf.seek(0)
        buf.truncate()
        w.writerow(["" if x is None else str(x)])
        cells.append(buf.getvalue().encode())
    arr = np.array(cells, dtype=f"S{max(1, max((len(c) for c in cells), default=1))}")
    return arr.view(np.uint8).reshape(len(cells), -1)


def csv_bytes(df) -> bytes:
    """The frame as CSV (no index, header first), floats as ``%.9g`` writes them."""
    n = len(df)
    header = _text_bytes([str(c) for c in df.columns])
    head = b",".join(bytes(r).rstrip(b"\0") for r in header) + b"\n"
    if n == 0:
        return head
    parts = []
    sep = np.full((n, 1), ord(","), np.uint8)
    kinds = [dt.kind for dt in df.dtypes]
    floats = [c for c, kind in enumerate(kinds) if kind == "f"]
    if floats:                     # every float column in one vectorised pass
        F = _float_bytes(df.iloc[:, floats].to_numpy(float)).reshape(n, len(floats), -1)
        if len(floats) == df.shape[1]:             # a numeric table: one matrix
            seps = np.full((n, len(floats), 1), ord(","), np.uint8)
            seps[:, -1, 0] = 10
            return head + _squeeze(np.concatenate([F, seps], axis=2))
        where = {c: F[:, k, :] for k, c in enumerate(floats)}
    for k, c in enumerate(df.columns):
        col = None if kinds[k] == "f" else df.iloc[:, k].to_numpy()
        if col is None:
            parts.append(where[k])
        elif col.dtype.kind in "iub":
            s = col.astype(np.int64).astype("S21") if col.dtype.kind != "b" else \
                np.where(col, b"True", b"False").astype("S5")
            parts.append(s.view(np.uint8).reshape(n, -1))
        else:
            parts.append(_text_bytes(col))
        parts.append(sep if k < len(df.columns) - 1 else np.full((n, 1), 10, np.uint8))
    return head + _squeeze(np.hstack(parts))


def csv_text(df) -> str:
    return csv_bytes(df).decode()
