"""The K&C tables of one corner: the kinematic and compliance curves a K&C rig reports,
as sheets that vehicle-dynamics tools map in (``suspopt kc``, and ``suspopt run`` beside
the optimised files).

Sheets, each one input and its outputs (names with their unit suffix, as the metrics):

* ``travel``: the rigid metrics over wheel travel (the ``suspopt kinematics`` table) and
  the linear compliances (:data:`~.compliance.KC`, per kN or kN m) at every station,
  one mapped call of :func:`~.compliance.compliance_function` over the stations' poses;
* ``roll``: the metrics over body roll; ``rack``: over rack travel (a steered front
  corner only: a rear corner's toe link has no rack);
* ``lateral``, ``braking``, ``traction``, ``aligning``: the nonlinear rig
  (:class:`~.rig.Rig`) at the design position, toe and camber change and the wheel
  centre's displacement from the unloaded rig against the test's load (DESIGN.md's
  signs: lateral toward the vehicle centre, braking rearward, traction forward at the
  wheel centre, the moment about +z). A corner without bushings gives none: all zeros.

A default range the linkage cannot reach is halved until it closes (each halving is a
note); a range the caller gave is used as given or refused.
"""

from __future__ import annotations

import importlib.util
import io
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from ..errors import InputError, KinematicsError
from ..geometry import HardpointSet
from ..tables import csv_bytes
from .axle import AXLE_METRICS, Axle
from .compliance import (KC, KC_UNITS, KN, KN_M, RESPONSES, TESTS, compliance_function,
                         joints_of, kc_values, rate_values, split_loads, test_loads)
from .metrics import METRICS
from .rig import Rig
from .solver import CornerSolver
from .types import suspension_type

#: (first, last, step) of the default sweeps: travel mm, roll deg, rack mm, load kN (kN m)
TRAVEL = (-80.0, 80.0, 2.0)
ROLL = (-3.0, 3.0, 0.25)
RACK = (-40.0, 40.0, 2.0)
LOADS = (-5.0, 5.0, 0.5)
HALVINGS = 3                        # a default range narrowed at most this often
#: the kinematic sheets: name -> (input column, unit)
KINEMATIC = {"travel": ("travel_mm", "mm"), "roll": ("roll_deg", "deg"),
             "rack": ("rack_mm", "mm")}
#: the force sheets: test -> (input name, unit)
FORCES = {"lateral": ("lateral_force_kN", "kN"), "braking": ("braking_force_kN", "kN"),
          "traction": ("traction_force_kN", "kN"), "aligning": ("aligning_moment_kN_m", "kN m")}
#: the rig's responses as the force sheets' outputs (changes from the unloaded rig)
FORCE_OUTPUTS = {"toe": ("toe_change_deg", "deg"), "camber": ("camber_change_deg", "deg"),
                 "wc_x": ("wheel_centre_x_mm", "mm"),
                 "wc_inboard": ("wheel_centre_inboard_mm", "mm"),
                 "wc_z": ("wheel_centre_z_mm", "mm")}
UNITS = {**{k: u for k, (u, _) in METRICS.items()},
         **{k: u for k, (u, _) in AXLE_METRICS.items()}, "wheel_travel_mm": "mm",
         **{f"kc.{k}": u for k, u in KC_UNITS.items()}}
LONG_COLUMNS = ("test", "input", "input_unit", "input_value", "output", "output_unit",
                "value")


def grid(first: float, last: float, step: float) -> np.ndarray:
    """first, first + step, ... last (inclusive), rounded as the command's ranges."""
    n = int(np.floor((last - first) / step + 1e-9)) + 1
    return np.round(first + step * np.arange(n), 9)


@dataclass
class Sheet:
    """One test: its input column first, then the outputs; ``units`` of every column."""

    input: str
    data: pd.DataFrame
    units: dict[str, str]

    @property
    def outputs(self) -> list[str]:
        return [c for c in self.data.columns if c != self.input]


@dataclass
class KCTables:
    """The sheets of one corner, in the order written; ``notes``: what a default range
    was narrowed to, and why."""

    hardpoints: HardpointSet
    sheets: dict[str, Sheet]
    notes: list[str] = field(default_factory=list)

    def long_form(self) -> pd.DataFrame:
        """One row per value: test, input, its unit and value, output, its unit, value."""
        parts = []
        for test, s in self.sheets.items():
            outs = s.outputs
            x = s.data[s.input].to_numpy(float)
            n, m = len(x), len(outs)
            parts.append(pd.DataFrame({
                "test": test, "input": s.input, "input_unit": s.units[s.input],
                "input_value": np.repeat(x, m), "output": np.tile(outs, n),
                "output_unit": np.tile([s.units[c] for c in outs], n),
                "value": s.data[outs].to_numpy(float).ravel()}))
        return pd.concat(parts, ignore_index=True)[list(LONG_COLUMNS)]

    def csv_bytes(self) -> bytes:
        """The long-form table as CSV (``-0`` written as 0)."""
        df = self.long_form()
        df[["input_value", "value"]] += 0.0
        return csv_bytes(df)

    def xlsx_bytes(self) -> bytes:
        """The workbook: one sheet per test, header row ``name [unit]``, a value a cell
        (an undefined value an empty one)."""
        require_xlsx()
        buf = io.BytesIO()
        with pd.ExcelWriter(buf, engine="openpyxl") as xw:
            for test, s in self.sheets.items():
                df = s.data.rename(columns={c: f"{c} [{s.units[c]}]" for c in s.data})
                df.to_excel(xw, sheet_name=test, index=False)
                xw.sheets[test].freeze_panes = "B2"
        return buf.getvalue()


def require_xlsx() -> None:
    """InputError unless the XLSX writer (openpyxl, pandas' engine) is installed: checked
    before the work by the commands that write the workbook (found, not imported: the
    import costs most of a second, paid when the workbook is written)."""
    try:
        missing = importlib.util.find_spec("openpyxl") is None
    except ValueError:                        # in sys.modules as None: blocked
        missing = True
    if missing:
        raise InputError("writing the XLSX workbook needs openpyxl, a dependency of "
                         "suspopt that is not installed (pip install 'openpyxl>=3.1')",
                         key="out")


def _defined(df: pd.DataFrame, keep: str) -> pd.DataFrame:
    """``df`` without the columns that are undefined at every station (the input kept)."""
    finite = np.isfinite(df.to_numpy(float)).any(axis=0)
    return df.loc[:, [c == keep or f for c, f in zip(df.columns, finite)]]


def _sweep(axle: Axle, what: str, values, given: bool, notes: list[str]):
    """The axle sweep over ``values`` of ``what`` (travel, roll, rack) and the stations
    solved; a default range the linkage cannot reach is halved (up to :data:`HALVINGS`
    times), one that was given is refused."""
    col, unit = KINEMATIC[what]
    values = np.asarray(values, float)
    for k in range(HALVINGS + 1):
        try:
            return axle.sweep(**{col: values}), values
        except KinematicsError as err:
            if given or k == HALVINGS:
                raise InputError(err.reason, file=err.file, key=err.key) from None
            half = values[np.abs(values) <= np.max(np.abs(values)) / 2 + 1e-9]
            notes.append(f"{what} {values[0]:g}..{values[-1]:g} {unit} out of reach "
                         f"({err.reason}); the {what} sheet is "
                         f"{half[0]:g}..{half[-1]:g} {unit}")
            values = half
    return None                             # not reached: the last try raises


def _kinematic_sheet(table: pd.DataFrame, what: str) -> Sheet:
    col, unit = KINEMATIC[what]
    drop = {"travel_mm", "rack_mm", "roll_deg"} - {col}
    if what != "roll":                      # wheel travel is the travel (no roll)
        drop.add("wheel_travel_mm")
    df = _defined(table.drop(columns=sorted(drop)), col)
    return Sheet(col, df.reset_index(drop=True),
                 {c: unit if c == col else UNITS[c] for c in df})


def _compliance_columns(solver: CornerSolver, joints, rates, travel) -> dict:
    """The K&C quantities at every travel station: one mapped call over the poses."""
    n = len(travel)
    if not joints:                          # every joint rigid: nothing gives
        return {f"kc.{k}": np.zeros(n) for k in KC}
    q = solver.solve(travel).q
    C = np.asarray(compliance_function(solver.model, joints).map(n)(q, solver.p, rates))
    C = C.reshape(len(RESPONSES), n, len(TESTS)).transpose(0, 2, 1)   # (resp, test, n)
    return {f"kc.{k}": np.asarray(v, float) for k, v in kc_values(C).items()}


def _force_sheets(solver: CornerSolver, joints, rates, loads) -> dict[str, Sheet]:
    """The nonlinear rig at the design position under each test's loads, from zero
    outward (each equilibrium starts from its neighbour's)."""
    loads = np.asarray(loads, float)
    out = {}
    if joints:
        rig = Rig(solver.model, joints, solver.p, rates,
                  what=f"{solver.hp.suspension.side} corner of {solver.hp.file}")
        q0 = np.zeros(6)
        rest = rig.equilibrium(q0)
        T = test_loads(solver.model.options.side_sign)
    for test, (name, unit) in FORCES.items():
        k = list(TESTS).index(test)
        resp = np.zeros((len(loads), len(RESPONSES)))
        if joints:
            scale = KN_M if TESTS[test] == "moment" else KN
            for side in (loads >= 0, loads < 0):
                idx = np.nonzero(side)[0]
                y = rest["y"]
                for i in idx[np.argsort(np.abs(loads[idx]), kind="stable")]:
                    eq = rig.equilibrium(q0, *split_loads(loads[i] * scale * T[:, k]),
                                         start=y)
                    y = eq["y"]
                    resp[i] = eq["responses"] - rest["responses"]
        cols = {name: loads}
        units = {name: unit}
        for j, r in enumerate(RESPONSES):
            col, u = FORCE_OUTPUTS[r]
            cols[col], units[col] = resp[:, j], u
        out[test] = Sheet(name, pd.DataFrame(cols), units)
    return out


def kc_tables(hp: HardpointSet, travel=None, roll=None, rack=None,
              loads=None) -> KCTables:
    """The K&C tables of the corner ``hp`` (its bushings as given); a range left None is
    the default (:data:`TRAVEL`, :data:`ROLL`, :data:`RACK`, :data:`LOADS`)."""
    solver = CornerSolver(hp)
    axle = Axle(solver)
    joints = joints_of(hp)
    rates = rate_values(hp, joints)
    notes: list[str] = []
    sheets = {}
    res, t = _sweep(axle, "travel", grid(*TRAVEL) if travel is None else travel,
                    travel is not None, notes)
    s = _kinematic_sheet(res.table, "travel")
    for k, v in _compliance_columns(solver, joints, rates, t).items():
        s.data[k] = v
        s.units[k] = UNITS[k]
    sheets["travel"] = s
    res, _ = _sweep(axle, "roll", grid(*ROLL) if roll is None else roll, roll is not None,
                    notes)
    sheets["roll"] = _kinematic_sheet(res.table, "roll")
    if suspension_type(hp.type).steered and hp.suspension.axle == "front":
        res, _ = _sweep(axle, "rack", grid(*RACK) if rack is None else rack,
                        rack is not None, notes)
        sheets["rack"] = _kinematic_sheet(res.table, "rack")
    elif rack is not None:
        why = "is not steered" if not suspension_type(hp.type).steered else \
            "is a rear corner (its toe link has no rack)"
        raise InputError(f"a {hp.type} {why}: it has no rack to sweep", file=hp.file,
                         key="rack_mm")
    sheets.update(_force_sheets(solver, joints, rates, grid(*LOADS) if loads is None
                                else loads))
    return KCTables(hp, sheets, notes)
