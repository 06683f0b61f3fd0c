"""Two corners of an axle: the opposite corner as the mirror image, Ackermann and the
turning circle, the axle roll centre from both corners' force lines; sweep results.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import casadi as ca
import numpy as np
import pandas as pd

from .. import __version__
from ..geometry import HardpointSet
from .batched import BySize, evaluate
from .metrics import METRICS, ackermann_percentages, axle_roll_centre
from .reasons import undefined_reasons
from .solver import CornerSolver

_ack_sym = [ca.SX.sym(n) for n in ("dl", "dr", "t", "L")]
_ACKERMANN = ca.Function("ackermann", _ack_sym, list(ackermann_percentages(*_ack_sym)))
_ACKERMANN_N = BySize(lambda n: _ACKERMANN.map("ackermann", "serial", n, [2, 3], []))
_rc_sym = [ca.SX.sym(n) for n in ("y1", "z1", "h1", "y2", "z2", "h2")]
_AXLE_RC = ca.Function("axle_rc", _rc_sym, list(axle_roll_centre(*_rc_sym)))
_AXLE_RC_N = BySize(_AXLE_RC.map)

#: the axle columns of a sweep table, after the corner metrics: name -> (unit, meaning)
AXLE_METRICS = {
    "ackermann_pct": ("%", "Ackermann percentage, the ideal outer angle for the actual inner "
                      "one (rows with rack travel)"),
    "ackermann_ideal_outer_pct": ("%", "the same as ackermann_pct: actual toe-out over the "
                                  "ideal outer angle's for the actual inner angle"),
    "ackermann_ideal_inner_pct": ("%", "Ackermann percentage, the ideal inner angle for the "
                                  "actual outer one (seed 001's convention)"),
    "turning_circle_m": ("m", "turning-circle diameter, outer front wheel (rows with rack)"),
    "axle_rc_height_mm": ("mm", "axle roll-centre height from both corners' force lines"),
    "axle_rc_lateral_mm": ("mm", "axle roll-centre lateral position (y)"),
}


@dataclass
class SweepResult:
    """A kinematic sweep of one corner with its axle metrics.

    ``table``: one row per station (columns ``travel_mm``, ``rack_mm``, ``roll_deg``,
    ``wheel_travel_mm``, :data:`~.metrics.METRICS`, :data:`AXLE_METRICS`);
    ``design``: the metrics at the design position; ``undefined``: why each non-finite
    design value is undefined; ``max_residual_mm``: the worst closure residual solved.
    """

    hardpoints: HardpointSet
    table: pd.DataFrame
    design: dict[str, float]
    max_residual_mm: float
    undefined: dict[str, str] = field(default_factory=dict)

    def to_json(self) -> dict:
        """The design-position document of ``suspopt kinematics --json``."""
        hp = self.hardpoints
        return {"suspopt_version": __version__,
                "hardpoints": hp.file,
                "suspension": hp.suspension.name, "type": hp.type, "side": hp.suspension.side,
                "position": "design",
                "metrics": {k: (v + 0.0 if math.isfinite(v) else None)
                            for k, v in self.design.items()},
                "undefined": self.undefined,
                "units": {k: unit for k, (unit, _) in METRICS.items()},
                "max_residual_mm": self.max_residual_mm}


class Axle:
    """An axle built from one corner; the other corner is its mirror image in y = 0."""

    def __init__(self, corner: CornerSolver | HardpointSet):
        self.corner = corner if isinstance(corner, CornerSolver) else CornerSolver(corner)

    @property
    def hardpoints(self) -> HardpointSet:
        return self.corner.hp

    def sweep(self, travel_mm=0.0, rack_mm=0.0, roll_deg=0.0) -> SweepResult:
        """Full-factorial sweep over travel x rack x roll (row order: roll, rack, travel
        with travel fastest), with the axle metrics of both corners."""
        c = self.corner
        T, R, F = np.meshgrid(np.atleast_1d(travel_mm), np.atleast_1d(rack_mm),
                              np.atleast_1d(roll_deg), indexing="ij")
        t, r, f = (a.transpose(2, 1, 0).ravel() for a in (T, R, F))
        sol = c.solve(t, r, f)
        df = c.metrics(sol)
        worst = sol.max_residual_mm
        if np.any(r != 0) or np.any(f != 0):
            other_sol = c.solve(t, r, f, opposite=True)
            other = c.metrics(other_sol)
            worst = max(worst, other_sol.max_residual_mm)
        else:                                   # symmetric: the other corner is the mirror
            other = df
        pct, pct_inner, circle = self.ackermann_all(df["road_wheel_angle_deg"].to_numpy(),
                                                    -other["road_wheel_angle_deg"].to_numpy())
        df["ackermann_pct"] = np.where(r != 0, pct, np.nan)
        df["ackermann_ideal_outer_pct"] = df["ackermann_pct"]
        df["ackermann_ideal_inner_pct"] = np.where(r != 0, pct_inner, np.nan)
        df["turning_circle_m"] = np.where(r != 0, circle, np.nan)
        y, h = (a.ravel() for a in evaluate(_AXLE_RC_N(len(df)),
            df["contact_point_y_mm"].to_numpy(), df["contact_point_z_mm"].to_numpy(),
            df["rc_height_mm"].to_numpy(), -other["contact_point_y_mm"].to_numpy(),
            other["contact_point_z_mm"].to_numpy(), other["rc_height_mm"].to_numpy()))
        df["axle_rc_height_mm"] = h
        df["axle_rc_lateral_mm"] = y
        design = c.design()
        return SweepResult(c.hp, df, design, worst, undefined_reasons(c.hp, design))

    def ackermann_all(self, delta_this, delta_other):
        """(Ackermann % ideal outer, Ackermann % ideal inner, turning circle m) from this
        and the other wheel's angles (:func:`~.metrics.ackermann_percentages`)."""
        n = len(delta_this)
        track = 2 * float(self.corner.design()["half_track_mm"])
        L = self.corner.hp.vehicle.wheelbase_mm or float("nan")
        return tuple(a.ravel() for a in evaluate(_ACKERMANN_N(n), delta_this, delta_other,
                                                 track, L))

    def ackermann(self, delta_this, delta_other):
        """Ackermann % (ideal outer angle for the actual inner) and turning circle (m)."""
        pct, _, circle = self.ackermann_all(delta_this, delta_other)
        return pct, circle
