"""Reading and writing hardpoint files: TOML (the native format) and CSV tables.

A CSV table (``name,x,y,z``, mm, in the TOML's declared frame) is pulled in by an
``[import]`` table in the TOML::

    [import]
    csv = "front_left.csv"      # relative to the TOML file
    names = "adams"             # "suspopt" (default) or "adams" (hpl_/hpr_ names)
    [import.mapping]            # optional explicit renames: suspopt name = name in the table
    spindle = "hpl_spindle_align"

Points in ``[hardpoints]`` override imported ones of the same name.
"""

from __future__ import annotations

import csv
import io
import math
import os
import tomllib
from pathlib import Path

import numpy as np
import tomli_w

from ..atomic import write_text
from ..errors import InputError
from ..input_files import load_toml, read_text
from ..validation import parse_model
from . import names as N
from .bushings import Bushing, axis_in
from .frames import from_iso, to_iso
from .hardpoints import (MAX_COORDINATE_MM, HardpointSet, SpringInfo, SuspensionInfo,
                         VehicleInfo, WheelInfo)

#: the tables of a hardpoint file
TABLES = ("suspension", "wheel", "spring", "vehicle", "bushings", "hardpoints", "import")


def load_hardpoints(path: str | os.PathLike) -> HardpointSet:
    """Load and validate a hardpoint TOML file (any frame), returned in ISO 8855."""
    data = load_toml(path)
    file = str(path)
    imp = data.get("import")
    if isinstance(imp, dict) and isinstance(imp.get("csv"), str) and imp["csv"]:
        # relative to the TOML, not resolved (a symlink loop is the reader's to report)
        imp = dict(imp, csv=os.path.abspath(Path(path).parent / imp["csv"]))
        data = dict(data, **{"import": imp})
    hp = hardpoints_from_dict(data, file=file)
    hp.file = file
    if isinstance(imp, dict) and isinstance(imp.get("csv"), str):
        hp.imported = imp["csv"]
    return hp


def hardpoints_toml(hp: HardpointSet, frame: str | None = None) -> str:
    """The TOML text of ``hp`` (points in ``frame``, default the frame it was read in)."""
    return tomli_w.dumps(hardpoints_to_dict(hp, frame))


def hardpoints_from_toml(text: str, file: str) -> HardpointSet:
    """Parse and validate hardpoint TOML text (as :func:`load_hardpoints` a file)."""
    hp = hardpoints_from_dict(tomllib.loads(text), file=file)
    hp.file = file
    return hp


def hardpoints_from_dict(data: dict, *, file: str | None = None) -> HardpointSet:
    """A hardpoint set from the parsed TOML structure (points in the declared frame)."""
    if not isinstance(data, dict):
        raise InputError("expected a table", file=file)
    allowed = set(TABLES)
    for key in data:
        if key not in allowed:
            raise InputError(f"unknown table (expected one of {sorted(allowed)})",
                             file=file, key=key)
    for key in ("suspension", "wheel"):
        if key not in data:
            raise InputError("missing table", file=file, key=f"[{key}]")
    susp = parse_model(SuspensionInfo, data["suspension"], "suspension", file)
    wheel = parse_model(WheelInfo, data["wheel"], "wheel", file)
    spring = parse_model(SpringInfo, data.get("spring", {}), "spring", file)
    vehicle = parse_model(VehicleInfo, data.get("vehicle", {}), "vehicle", file)
    bushings = data.get("bushings", {})
    if not isinstance(bushings, dict):
        raise InputError("must be a table of [bushings.<joint>] tables", file=file,
                         key="bushings")
    bushings = {j: axis_in(parse_model(Bushing, b, f"bushings.{j}", file),
                           to_iso(np.ones(3), susp.frame)) for j, b in bushings.items()}
    raw = data.get("hardpoints", {})
    if not isinstance(raw, dict):
        raise InputError("must be a table of [x, y, z] points", file=file, key="hardpoints")
    raw = {name: _parse_xyz(xyz, f"hardpoints.{name}", file) for name, xyz in raw.items()}
    if "import" in data:
        raw = imported_points(data["import"], raw, susp.side, file)
    elif not raw:
        raise InputError("missing table", file=file, key="[hardpoints]")
    points = {name: to_iso(xyz, susp.frame) for name, xyz in raw.items()}
    try:
        return HardpointSet(susp, wheel, points, spring=spring, vehicle=vehicle,
                            bushings=bushings)
    except InputError as err:
        raise err.located(file=file) from None


def hardpoints_to_dict(hp: HardpointSet, frame: str | None = None) -> dict:
    """The TOML structure of ``hp``, points in ``frame`` (default: the frame it was read
    in)."""
    frame = frame or hp.suspension.frame
    out = {"suspension": hp.suspension.model_copy(update={"frame": frame}).model_dump(),
           "wheel": hp.wheel.model_dump(exclude_none=True)}
    for key, table in (("spring", hp.spring), ("vehicle", hp.vehicle)):
        d = table.model_dump(exclude_none=True, exclude_defaults=True)
        if d:
            out[key] = d
    if hp.bushings:
        out["bushings"] = {j: axis_in(b, from_iso(np.ones(3), frame)).model_dump(
            exclude_none=True) for j, b in hp.bushings.items()}
    out["hardpoints"] = {k: [round(float(c), 6) for c in from_iso(v, frame)]
                         for k, v in hp.points.items()}
    return out


def _parse_xyz(xyz, key, file) -> np.ndarray:
    if not isinstance(xyz, (list, tuple)) or len(xyz) != 3:
        raise InputError("a point must be a list [x, y, z] of three numbers (mm)",
                         file=file, key=key)
    for c in xyz:
        if isinstance(c, bool) or not isinstance(c, (int, float)):
            raise InputError(f"coordinate {c!r} is not a number", file=file, key=key)
        # compare before any float conversion: a huge integer overflows it
        if isinstance(c, float) and not math.isfinite(c):
            raise InputError(f"coordinate {c} is not finite", file=file, key=key)
        if abs(c) > MAX_COORDINATE_MM:
            text = f"{c:.3g}" if isinstance(c, float) or abs(c) < 1e300 else \
                f"with {len(str(abs(c)))} digits"
            raise InputError(f"coordinate {text} is not plausible: a hardpoint lies within "
                             f"{MAX_COORDINATE_MM / 1e3:g} m of the origin (mm expected)",
                             file=file, key=key)
    return np.array(xyz, dtype=float)


def save_hardpoints(hp: HardpointSet, path: str | os.PathLike, frame: str | None = None,
                    *, tx=None) -> None:
    """Write ``hp`` as TOML, atomically, or staged in the output transaction ``tx`` of a
    run (:mod:`suspopt.atomic`: it appears with the run's other outputs or not at all)."""
    write_text(path, hardpoints_toml(hp, frame), tx=tx)


def read_points_csv(path: str | os.PathLike, *, file: str | None = None,
                    key: str | None = None) -> dict[str, np.ndarray]:
    """Read a ``name,x,y,z`` table (header optional, ``#`` comments allowed); ``file``
    and ``key`` say where its name was given (see :func:`suspopt.input_files.read_text`)."""
    text = read_text(path, file=file, key=key)
    file = str(path)
    try:
        rows = [r for r in csv.reader(io.StringIO(text, newline=""))
                if r and not r[0].lstrip().startswith("#")]
    except csv.Error as err:              # e.g. a field longer than the csv module allows
        raise InputError(f"malformed CSV: {err}", file=file) from None
    if rows and rows[0][0].strip().lower() == "name":
        rows = rows[1:]
    points = {}
    for i, row in enumerate(rows, start=1):
        if len(row) != 4:
            raise InputError("expected 4 columns name,x,y,z", file=file, key=f"row {i}")
        name = row[0].strip()
        try:
            xyz = np.array([float(c) for c in row[1:]])
        except ValueError:
            raise InputError("x, y, z must be numbers", file=file, key=name) from None
        if not all(math.isfinite(c) for c in xyz):
            raise InputError("coordinates must be finite", file=file, key=name)
        if name in points:
            raise InputError("point given twice", file=file, key=name)
        points[name] = xyz
    return points


def write_points_csv(hp: HardpointSet, path: str | os.PathLike, names: str = "suspopt",
                     frame: str | None = None) -> None:
    """Write the points as a ``name,x,y,z`` table (mm, in ``frame``, default the file's),
    with suspopt names or Adams/Car names (``hpl_``/``hpr_`` by side)."""
    frame = frame or hp.suspension.frame
    if names == "adams":
        prefix = {"left": "hpl_", "right": "hpr_"}[hp.suspension.side]
        inverse = {}
        for adams, targets in N.ADAMS.items():
            for t in targets:
                # prefer a one-to-one alias (an explicit spring seat over the top mount)
                if t not in inverse or (len(targets) == 1 and len(N.ADAMS[inverse[t]]) > 1):
                    inverse[t] = adams
        label = lambda n: prefix + inverse.get(n, n)  # noqa: E731
    elif names == "suspopt":
        label = lambda n: n  # noqa: E731
    else:
        raise ValueError(f"unknown naming {names!r}")
    rows = ["name,x,y,z"] + [f"{label(n)},{x:.6f},{y:.6f},{z:.6f}"
                             for n, (x, y, z) in ((n, from_iso(v, frame))
                                                  for n, v in hp.points.items())]
    write_text(path, "\n".join(rows) + "\n")


def rename_points(points: dict[str, np.ndarray], names: str, side: str,
                  mapping: dict[str, str] | None = None, *, file: str | None = None
                  ) -> dict[str, np.ndarray]:
    """Map a table's point names to suspopt names.

    ``names="adams"`` strips the ``hpl_`` (left) or ``hpr_`` (right) prefix and applies
    :data:`suspopt.geometry.names.ADAMS`; ``mapping`` (suspopt name -> table name) is
    applied first and wins. Names nobody maps are kept as free-form extra points.
    """
    mapping = dict(mapping or {})
    out: dict[str, np.ndarray] = {}
    used = set()
    for target, source in mapping.items():
        if source not in points:
            raise InputError(f"mapped point {source!r} is not in the table",
                             file=file, key=f"import.mapping.{target}")
        out[target] = points[source]
        used.add(source)
    if names == "adams":
        prefix = {"left": "hpl_", "right": "hpr_"}[side]
        implied: dict[str, np.ndarray] = {}
        for src, xyz in points.items():
            if src in used or not src.startswith(prefix):
                continue
            used.add(src)
            targets = N.ADAMS.get(src[len(prefix):])
            if targets is None:                   # an extra point: keep it, unprefixed
                out.setdefault(src[len(prefix):], xyz)
                continue
            for t in targets:
                # a one-to-one alias beats an implied one (an explicit upper seat beats
                # the top mount as spring end)
                if len(targets) == 1:
                    out.setdefault(t, xyz)
                else:
                    implied.setdefault(t, xyz)
        for t, xyz in implied.items():
            out.setdefault(t, xyz)
    elif names != "suspopt":
        raise InputError(f"unknown naming {names!r} (expected 'suspopt' or 'adams')",
                         file=file, key="import.names")
    for src, xyz in points.items():
        if src not in used:
            out.setdefault(src, xyz)
    return out


def imported_points(table, explicit: dict[str, np.ndarray], side: str, file: str | None
                    ) -> dict[str, np.ndarray]:
    """Resolve an ``[import]`` table (see the module docstring)."""
    if not isinstance(table, dict):
        raise InputError("must be a table", file=file, key="import")
    unknown = set(table) - {"csv", "names", "mapping"}
    if unknown:
        raise InputError("unknown key (allowed: csv, names, mapping)", file=file,
                         key=f"import.{sorted(unknown)[0]}")
    names = table.get("names", "suspopt")
    mapping = table.get("mapping", {})
    if not isinstance(mapping, dict) or not all(isinstance(v, str) for v in mapping.values()):
        raise InputError("must be a table of suspopt_name = \"table name\"", file=file,
                         key="import.mapping")
    points = dict(explicit)
    if "csv" in table:
        points = {**read_points_csv(table["csv"], file=file, key="import.csv"), **explicit}
    return rename_points(points, names, side, mapping, file=file)
