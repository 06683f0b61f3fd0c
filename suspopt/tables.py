"""Tables as CSV text, the numbers formatted by Arrow's C++ writer rather than value by
value in Python.

``pandas.DataFrame.to_csv`` formats each value through Python (about 30-70 us per row
of a kinematics table). Arrow writes the numbers in a few microseconds per row, each
float as the shortest decimal that reads back to the same double, so a table read back
holds exactly the numbers that were computed; NaN is written ``nan``. Text cells (a
sweep's status and error) are written here, each quoted only when it holds a comma, a
quote or a line break (Arrow would quote every text cell or none), a missing one as an
empty field.
"""

from __future__ import annotations

import io

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.csv as pacsv

_NUMBERS = pacsv.WriteOptions(include_header=False, quoting_style="none")
_STRUCTURAL = frozenset(',"\r\n')


def _cell(x) -> bytes:
    s = str(x)
    if _STRUCTURAL & set(s):
        s = '"' + s.replace('"', '""') + '"'
    return s.encode()


def _text(values) -> list[bytes]:
    return [b"" if missing else _cell(x) for x, missing in zip(values, pd.isna(values))]


def _numbers(df, cols) -> bytes:
    """Numeric columns ``cols`` of ``df`` as CSV rows (no header), one Arrow call."""
    cols = list(cols)
    if all(df.dtypes.iloc[k].kind == "f" for k in cols):   # one conversion of the block
        block = df.iloc[:, cols].to_numpy(float).T
        arrays = [pa.array(np.ascontiguousarray(c)) for c in block]
    else:
        arrays = [pa.array(np.ascontiguousarray(df.iloc[:, k].to_numpy())) for k in cols]
    out = io.BytesIO()
    pacsv.write_csv(pa.Table.from_arrays(arrays, names=[str(k) for k in cols]), out,
                    _NUMBERS)
    return out.getvalue()


def csv_bytes(df) -> bytes:
    """The frame as CSV (no index, header first)."""
    head = b",".join(_cell(c) for c in df.columns) + b"\n"
    if not len(df):
        return head
    numeric = [dt.kind in "fiu" for dt in df.dtypes]       # bools are text: True/False
    if all(numeric):
        return head + _numbers(df, range(df.shape[1]))
    # runs of numeric columns through Arrow, text columns cell by cell, joined per row
    parts, k = [], 0
    while k < df.shape[1]:
        if numeric[k]:
            run = [k]
            while run[-1] + 1 < df.shape[1] and numeric[run[-1] + 1]:
                run.append(run[-1] + 1)
            parts.append(_numbers(df, run).split(b"\n")[:-1])
            k = run[-1] + 1
        else:
            parts.append(_text(df.iloc[:, k].to_numpy(object)))
            k += 1
    return head + b"".join(b",".join(row) + b"\n" for row in zip(*parts))


def csv_text(df) -> str:
    return csv_bytes(df).decode()
