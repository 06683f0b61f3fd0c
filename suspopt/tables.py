"""Tables as CSV text, formatted by Arrow's C++ writer rather than value by value in
Python.

``pandas.DataFrame.to_csv`` formats each value through Python (about 30-70 us per row
of a kinematics table). Arrow writes the same frame in a few microseconds per row, each
float as the shortest decimal that reads back to the same double, so a table read back
holds exactly the numbers that were computed. NaN is written ``nan``, a missing text
value as an empty field; the header is written here so that names are quoted only
when CSV needs it.
"""

from __future__ import annotations

import csv
import io

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.csv as pacsv

#: Arrow quotes either every text value ("needed") or none: text is quoted only in a
#: table where some value holds a comma, a quote or a line break
_QUOTED, _BARE = (pacsv.WriteOptions(include_header=False, quoting_style=q)
                  for q in ("needed", "none"))
_STRUCTURAL = frozenset(',"\r\n')


def _header(names) -> bytes:
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerow([str(c) for c in names])
    return buf.getvalue().encode()


def _column(a: np.ndarray) -> tuple[pa.Array, bool]:
    """The Arrow column and whether it needs quoting."""
    if a.dtype.kind in "fiub":
        return pa.array(a), False                # NaN stays a float NaN, not a null
    text = [None if missing else str(x) for x, missing in zip(a, pd.isna(a))]
    return pa.array(text, pa.string()), any(_STRUCTURAL & set(x) for x in text if x)


def csv_bytes(df) -> bytes:
    """The frame as CSV (no index, header first)."""
    names = [str(c) for c in df.columns]
    if not len(df):
        return _header(names)
    floats = [k for k, dt in enumerate(df.dtypes) if dt.kind == "f"]
    F = df.iloc[:, floats].to_numpy(float)      # the float block in one conversion
    columns = {k: (pa.array(np.ascontiguousarray(F[:, j])), False)
               for j, k in enumerate(floats)}
    columns.update({k: _column(df.iloc[:, k].to_numpy()) for k in range(df.shape[1])
                    if k not in columns})
    arrays, quote = zip(*(columns[k] for k in range(len(names))))
    out = io.BytesIO()
    out.write(_header(names))
    pacsv.write_csv(pa.Table.from_arrays(list(arrays), names=names), out,
                    _QUOTED if any(quote) else _BARE)
    return out.getvalue()


def csv_text(df) -> str:
    return csv_bytes(df).decode()
