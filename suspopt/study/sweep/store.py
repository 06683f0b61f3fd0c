"""The sweep's durable result store: one SQLite database in WAL mode in the output folder.

Why SQLite rather than a Parquet dataset written in parts: a sweep commits a few points
at a time from one writer, must survive SIGKILL at any instant, and on ``--resume`` asks
"which point ids are done?". SQLite gives that directly -- each batch is one
transaction (all its points or none), the point id is the primary key (a point can
never be stored twice), and WAL mode keeps the file readable while it is written and
never leaves a torn page after a kill. A Parquet dataset would need one file per
commit (thousands of small files for a sweep committed as it goes), a manifest of its
own to tell complete parts from a half-written one, and a compaction step; it is the
better *export* format (columnar, typed), so the store exports to it (and to CSV).

Tables: ``meta`` (key -> JSON: the plan, its digest, the column names), ``points``
(point_id, status, error, elapsed_s, inputs and outputs as float64 BLOBs in the order of
the meta's paths and outputs: exact, NaN kept) and ``curves`` (point_id, float64 BLOB of
len(curves) x stations).
"""

from __future__ import annotations

import json
import os
import sqlite3
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ...errors import InputError

STORE = "sweep.sqlite"

_SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS points (
    point_id INTEGER PRIMARY KEY,
    status TEXT NOT NULL,
    error TEXT NOT NULL,
    elapsed_s REAL NOT NULL,
    finished REAL NOT NULL,
    inputs BLOB NOT NULL,
    outputs BLOB NOT NULL
);
CREATE TABLE IF NOT EXISTS curves (point_id INTEGER PRIMARY KEY, data BLOB NOT NULL);
"""


class StoreError(InputError):
    """The store cannot be written (disk full, read-only, gone): every point committed
    before is kept, and ``--resume`` continues once the cause is fixed."""


def check_path(path: Path) -> None:
    """A store's path must be a regular file inside its folder, or nothing yet: a
    symbolic link (dangling or not) would put the store elsewhere, and SQLite cannot
    keep a FIFO, a device or a folder."""
    for p in (path,) + tuple(path.with_name(path.name + s) for s in ("-wal", "-shm",
                                                                       "-journal")):
        if p.is_symlink():        # SQLite writes its journal through a link just as well
            raise InputError("is a symbolic link: the sweep store must be a file in the "
                             "output folder (remove the link, or choose another --out)",
                             file=str(p), key="out")
    if path.exists() and not path.is_file():
        raise InputError("is not a regular file: it cannot be a sweep store", file=str(path),
                         key="out")


@dataclass
class Case:
    """A finished batch of points, the store's case: the batch (ids, status, error,
    outputs, curves), its points' inputs (rows in the meta's paths' order) and the
    batch's time."""
    batch: object
    inputs: np.ndarray
    elapsed_s: float


class Store:
    """A sweep's store (see the module docstring); one writer, any number of readers.
    The sweep's recorder (:class:`suspopt.documents.recorder.Recorder`): a case per
    finished batch."""

    def __init__(self, path, *, create: bool = False):
        self.path = Path(path)
        check_path(self.path)
        if not create and not self.path.exists():
            raise InputError(f"no sweep store {str(self.path)!r}", key="store")
        try:
            self.db = sqlite3.connect(self.path, timeout=60, isolation_level=None)
        except sqlite3.Error as err:
            raise InputError(f"cannot open the sweep store: {err}", file=str(self.path),
                             key="out") from None
        try:
            if create:
                self.db.execute("PRAGMA journal_mode=WAL")
                self.db.execute("PRAGMA synchronous=FULL")   # a commit is on disk when
                self.db.executescript(_SCHEMA)                # it returns
            else:                        # an existing file: read it before writing to it
                tables = {r[0] for r in self.db.execute(
                    "SELECT name FROM sqlite_master WHERE type = 'table'")}
                if not {"meta", "points", "curves"} <= tables or not self.meta():
                    raise InputError("is an SQLite database but not a sweep store (no "
                                     "sweep's meta and points tables)", file=str(self.path),
                                     key="out")
                self.db.execute("PRAGMA synchronous=FULL")
        except sqlite3.Error as err:
            self.db.close()
            what = "is not a sweep store (not an SQLite database)" \
                if isinstance(err, sqlite3.DatabaseError) and "not a database" in str(err) \
                else f"cannot read the sweep store: {err}"
            raise InputError(what, file=str(self.path), key="out") from None
        except InputError:
            self.db.close()
            raise
        except ValueError:                  # a meta table whose values are not JSON
            self.db.close()
            raise InputError("is an SQLite database but not a sweep store (its meta table "
                             "is not a sweep's)", file=str(self.path), key="out") from None

    @classmethod
    def create(cls, path, meta: dict) -> "Store":
        """A new store holding ``meta``, made under a temporary name and linked into
        place complete: ``path`` is either absent or a whole store, whenever a kill
        comes (never a store without its meta)."""
        path = Path(path)
        check_path(path)
        tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
        for leftover in (tmp, tmp.with_name(tmp.name + "-wal"), tmp.with_name(tmp.name + "-shm")):
            leftover.unlink(missing_ok=True)
        try:
            store = cls(tmp, create=True)
            try:
                store.start(meta)
            finally:
                store.close()               # the last connection: the WAL is merged
            try:
                os.link(tmp, path)          # fails if a store appeared meanwhile
                tmp.unlink()
            except FileExistsError:
                raise InputError("holds a sweep already (it appeared while this one "
                                 "started)", file=str(path), key="out") from None
            except OSError:                 # no hard links on this file system
                os.rename(tmp, path)
        except OSError as err:
            raise StoreError(f"cannot create the sweep store ({err.strerror or err})",
                             file=str(path), key="out") from None
        finally:
            tmp.unlink(missing_ok=True)
        return cls(path)

    def close(self) -> None:
        self.db.close()

    # -- meta -----------------------------------------------------------------------------
    def meta(self) -> dict:
        return {k: json.loads(v) for k, v in self.db.execute("SELECT key, value FROM meta")}

    def start(self, meta: dict) -> None:
        """Record what this store holds (a new store), in one transaction."""
        try:
            with self._tx():
                self.db.executemany("INSERT INTO meta VALUES (?, ?)",
                                    [(k, json.dumps(v)) for k, v in meta.items()])
        except sqlite3.Error as err:
            raise StoreError(f"cannot write the sweep store ({err})", file=str(self.path),
                             key="out") from None

    # -- points ---------------------------------------------------------------------------
    def done(self) -> set[int]:
        return {r[0] for r in self.db.execute("SELECT point_id FROM points")}

    def count(self) -> int:
        return self.db.execute("SELECT count(*) FROM points").fetchone()[0]

    def record(self, case: Case) -> None:
        """A finished batch's points, all in one transaction (all of them or none)."""
        batch, inputs = case.batch, case.inputs
        now = time.time()
        per = case.elapsed_s / max(len(batch.ids), 1)
        rows = [(int(i), s, e, per, now, np.asarray(x, "<f8").tobytes(),
                 np.asarray(o, "<f8").tobytes())
                for i, s, e, x, o in zip(batch.ids, batch.status, batch.error, inputs,
                                         batch.outputs)]
        try:
            with self._tx():
                self.db.executemany("INSERT INTO points VALUES (?, ?, ?, ?, ?, ?, ?)", rows)
                if batch.curves is not None:
                    self.db.executemany("INSERT INTO curves VALUES (?, ?)", [
                        (int(i), np.asarray(c, "<f8").tobytes())
                        for i, c in zip(batch.ids, batch.curves)])
        except sqlite3.Error as err:
            raise StoreError(f"cannot write the sweep store ({err})", file=str(self.path),
                             key="out") from None

    def _tx(self):
        db = self.db

        class _T:
            def __enter__(self):
                db.execute("BEGIN IMMEDIATE")

            def __exit__(self, exc_type, *_):
                if exc_type is None:
                    db.execute("COMMIT")
                elif db.in_transaction:     # SQLite may have rolled back itself (full)
                    db.execute("ROLLBACK")
        return _T()

    # -- reading --------------------------------------------------------------------------
    def frame(self):
        """Every stored point as a DataFrame: point_id, status, error, elapsed_s, the swept
        paths, the outputs (sweep.csv's columns, docs/examples.md, and the timing)."""
        import pandas as pd
        m = self.meta()
        paths, outs = m["paths"], m["outputs"]
        rows = self.db.execute("SELECT point_id, status, error, elapsed_s, inputs, outputs "
                               "FROM points ORDER BY point_id").fetchall()
        n = len(rows)
        X = np.frombuffer(b"".join(r[4] for r in rows), "<f8").reshape(n, len(paths))
        Y = np.frombuffer(b"".join(r[5] for r in rows), "<f8").reshape(n, len(outs))
        df = pd.DataFrame({"point_id": np.array([r[0] for r in rows], np.int64),
                           "status": [r[1] for r in rows],
                           "error": [r[2] for r in rows]})
        df = pd.concat([df, pd.DataFrame(X, columns=paths), pd.DataFrame(Y, columns=outs),
                        pd.DataFrame({"elapsed_s": [r[3] for r in rows]})], axis=1)
        return df

    def curves(self):
        """The curves in long form: point_id, curve, travel_mm, value."""
        import pandas as pd
        m = self.meta()
        names, travel = m["curves"], np.asarray(m["travel"], float)
        rows = self.db.execute("SELECT point_id, data FROM curves ORDER BY point_id").fetchall()
        if not rows or not names:
            return pd.DataFrame(columns=["point_id", "curve", "travel_mm", "value"])
        C = np.frombuffer(b"".join(r[1] for r in rows), "<f8").reshape(
            len(rows), len(names), len(travel))
        ids = np.array([r[0] for r in rows], np.int64)
        return pd.DataFrame({
            "point_id": np.repeat(ids, len(names) * len(travel)),
            "curve": np.tile(np.repeat(np.array(names, object), len(travel)), len(rows)),
            "travel_mm": np.tile(travel, len(rows) * len(names)),
            "value": C.ravel()})


def load(path):
    """A sweep's results as a pandas DataFrame: ``path`` is the output folder or its
    ``sweep.sqlite`` (readable while the sweep runs)."""
    return _read(path, Store.frame)


def load_curves(path):
    """A sweep's curves (long form, see :meth:`Store.curves`)."""
    return _read(path, Store.curves)


def _read(path, what):
    p = Path(path)
    store = Store(p / STORE if p.is_dir() else p)
    try:
        return what(store)
    finally:
        store.close()
