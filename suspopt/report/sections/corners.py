"""The corners' sections: hardpoints before and after, the drawings, the kinematic
curves with the targets' bands."""

from __future__ import annotations

import math
from functools import partial

from ...optimise.targets import target_kind
from .. import figures as F
from ..document import Figure, Section, Table
from ..figures_geometry import geometry as drawing
from ..style import fmt, fmt_mm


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
                               f"{axle} axle ({a.type}): front, side and top views, each "
                               f"hardpoint named once per view (points close together share "
                               f"a label), and a 3D view; baseline grey dashed with hollow "
                               f"markers, optimised blue with filled ones. The wheel centre "
                               f"is a cross, the contact patch a triangle (under the wheel "
                               f"centre by the loaded radius: the wheel drawn upright, "
                               f"without toe or camber, as is the tyre's thin outline), the "
                               f"front view's diamond the roll centre at the design "
                               f"position on the vehicle's centreline with its force line "
                               f"to the contact patch (through the front-view instant "
                               f"centre); the grey line is the ground.",
                               partial(drawing, a)))
    return s


def _targets(results, data, axle) -> tuple[dict, dict]:
    """An axle's kinematic targets by metric: bands [(x0, x1, lo, hi)] over the travel
    each applies to (x0 = x1: at the design position), curves [(travel, goal)]."""
    bands: dict = {}
    goals: dict = {}
    for t in results.targets:
        q = t.quantity
        if "@" in q or not q.startswith(axle + "."):
            continue
        col = q.split(".", 1)[1]
        if t.name in data.target_curves:
            goals.setdefault(col, []).append(tuple(data.target_curves[t.name]))
        band = target_kind(t.kind).record_band(t.goal, t.tolerance)
        if band is None:
            continue
        o = t.over_travel_mm or [0.0, 0.0]
        bands.setdefault(col, []).append((o[0], o[1], *band))
    return bands, goals


def kinematics(results, data) -> Section | None:
    if not data.axles:
        return None
    s = Section("kinematics", "Kinematic curves")
    s.blocks.append("Per corner over wheel travel (both wheels together), body roll and "
                    "rack travel; baseline grey dashed, optimised blue. A target's band is "
                    "shaded green between its bounds over the travel it applies to (a "
                    "narrow strip at zero travel: a target at the design position; an open "
                    "bound reaches the panel's edge), a curve target's goal is the green "
                    "dotted line.")
    what = {"travel": "wheel travel", "roll": "body roll", "rack": "rack travel"}
    for axle, a in data.axles.items():
        bands, goals = _targets(results, data, axle)
        sweeps = a.sweeps
        if not bands and not goals and _unmoved(a.points):
            # nothing of the corner's geometry moves: the unchanged curves in a table,
            # only what the study changes (anti-dive with the brake split) drawn
            s.blocks.append(_condensed(axle, sweeps, what))
            sweeps = {k: _changed(c, F.PANELS[k]) for k, c in sweeps.items()}
            sweeps = {k: c for k, c in sweeps.items() if len(c["baseline"]) > 1}
        for kind, curves in sweeps.items():
            b, g = (bands, goals) if kind == "travel" else ({}, {})
            s.blocks.append(Figure(
                f"kin_{axle}_{kind}", f"{axle} axle: metrics vs {what[kind]}",
                partial(F.kinematics, curves, kind, b, g)))
    return s


def _unmoved(points) -> bool:
    """Whether the study moves none of the corner's hardpoints (a brakes-only or
    adjuster-only study)."""
    return all(max(abs(p - q) for p, q in zip(b, points.optimised[name])) < 1e-9
               for name, b in points.baseline.items())


def _changed(curves, panels) -> dict:
    """The designs' curves reduced to the panels' columns that differ between them."""
    keep = [c for c in panels if c in curves["baseline"] and
            curves["baseline"][c] != curves["optimised"].get(c)]
    return {d: {"x": v["x"], **{c: v[c] for c in keep}} for d, v in curves.items()}


def _condensed(axle, sweeps, what) -> Table:
    """An unmoved corner's curves that are the same in both designs as one table: each
    metric at the design position and its range over each sweep (the whole curves are
    in report_curves.csv)."""
    rows = []
    for kind, curves in sweeps.items():
        c, o = curves["baseline"], curves["optimised"]
        x = c["x"]
        i0 = min(range(len(x)), key=lambda i: abs(x[i]))
        for col in F.PANELS[kind]:
            y = [v for v in c.get(col, []) if v is not None]
            if not y or c[col] != o.get(col) or max(abs(v) for v in y) < F.ZERO:
                continue
            rows.append([F.LABELS[col], f"{what[kind]} {x[0]:g} to {x[-1]:g}",
                         fmt(c[col][i0]), fmt(min(y)), fmt(max(y))])
    return Table(f"{axle} axle: kinematic curves the study does not change (none of the "
                 f"corner's hardpoints is among its variables: baseline = optimised), at "
                 f"the design position and their range over each sweep; the curves are in "
                 f"report_curves.csv", ["metric", "sweep", "design", "min", "max"], rows,
                 [False, False, True, True, True])
