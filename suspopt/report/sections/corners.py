"""The corners' sections: hardpoints before and after, the drawings, the kinematic
curves with the targets' bands."""

from __future__ import annotations

import math
from functools import partial

from ...optimise.targets import target_kind
from .. import figures as F
from ..document import Figure, Section, Table
from ..style import fmt_mm


def hardpoints(data) -> Section | None:
    if not data.axles:
        return None
    s = Section("hardpoints", "Hardpoints")
    s.blocks.append("ISO 8855 coordinates in mm (x forward, y left, z up) of the described "
                    "corner; the other side is its mirror image. Move = optimised − baseline.")
    for axle, a in data.axles.items():
        rows = []
        for name, b in a.points.baseline.items():
            o = a.points.optimised[name]
            d = [o[i] - b[i] for i in range(3)]
            rows.append([name] + [fmt_mm(c) for c in b] + [fmt_mm(c) for c in o]
                        + [fmt_mm(c) for c in d] + [fmt_mm(math.sqrt(sum(c * c for c in d)))])
        s.blocks.append(Table(
            f"{axle} axle — {a.name} ({a.type}, {a.side} corner): hardpoints, mm",
            ["point", "x", "y", "z", "x opt", "y opt", "z opt", "Δx", "Δy", "Δz", "|Δ|"],
            rows, [False] + [True] * 10))
    return s


def geometry(data) -> Section | None:
    if not data.axles:
        return None
    s = Section("geometry", "Geometry drawings")
    for axle, a in data.axles.items():
        s.blocks.append(Figure(f"geometry_{axle}",
                               f"{axle} axle ({a.type}): front, side and top views and a "
                               f"3D view, baseline (grey, dashed) and optimised (blue) "
                               f"overlaid; the grey line is the ground, the thin outline the "
                               f"tyre (a sketch: drawn upright, without toe).",
                               partial(F.geometry, a)))
    return s


def _bands(results, axle) -> dict:
    """Target bands of an axle's kinematic targets, by metric."""
    out: dict = {}
    for t in results.targets:
        q = t.quantity
        if "@" in q or not q.startswith(axle + "."):
            continue
        col = q.split(".", 1)[1]
        band = target_kind(t.kind).record_band(t.goal, t.tolerance)
        if band is None:
            continue
        lo, hi = band
        o = t.over_travel_mm or [0.0, 0.0]
        out.setdefault(col, []).append((o[0], o[1], lo, hi, "target"))
    return out


def kinematics(results, data) -> Section | None:
    if not data.axles:
        return None
    s = Section("kinematics", "Kinematic curves")
    s.blocks.append("Per corner over wheel travel (both wheels together), body roll and "
                    "rack travel; baseline grey dashed, optimised blue, target bands "
                    "shaded green (a square with bars: a target at the design position).")
    what = {"travel": "wheel travel", "roll": "body roll", "rack": "rack travel"}
    for axle, a in data.axles.items():
        bands = _bands(results, axle)
        for kind, curves in a.sweeps.items():
            b = bands if kind == "travel" else {}
            s.blocks.append(Figure(
                f"kin_{axle}_{kind}", f"{axle} axle: metrics vs {what[kind]}",
                partial(F.kinematics, curves, kind, b)))
    return s
