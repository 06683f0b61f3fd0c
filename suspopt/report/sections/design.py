"""The K&C summary: every kinematic metric of each corner at the design position (and
its compliance where it has bushings), baseline, optimised and the change, from the
corner's ``design`` record of ``report_data.json`` (the optimised values are the
verification's, results.json's ``quantities``)."""

from __future__ import annotations

from ..document import Section, Table
from ..style import fmt, signed, unit_text

COLUMNS = ["quantity", "baseline", "optimised", "change", "unit"]
NUMERIC = [False, True, True, True, False]


def _change(b, o):
    return None if b is None or o is None else o - b


def kc_summary(results, data) -> Section | None:
    """One table per axle; a metric undefined in both designs is named below it."""
    axles = {a: x.design for a, x in data.axles.items() if x.design.get("optimised")}
    if not axles:
        return None
    s = Section("kc_summary", "K&C summary at the design position")
    s.blocks.append(
        "Every metric of each corner at the design position (left corner, ISO 8855; "
        "conventions in docs/conventions.md), as the verification evaluates it: the "
        "continuation solver on the written corner file for the optimised design, the "
        "same models on the design as given for the baseline; the K&C rig's compliances "
        "where the corner has bushings. Change = optimised − baseline.")
    for axle, d in axles.items():
        base, opt = d.get("baseline", {}), d["optimised"]
        rows, undefined = [], []
        for n, o in opt.items():
            b = base.get(n)
            if b is None and o is None:
                undefined.append(n.split(".", 1)[1])
                continue
            rows.append([n, fmt(b), fmt(o), signed(_change(b, o)),
                         unit_text(data.units.get(n, ""))])
        s.blocks.append(Table(f"{axle} axle: kinematics and compliance at the design "
                              "position (baseline, optimised, change)", COLUMNS, rows,
                              NUMERIC))
        if undefined:
            s.blocks.append(f"{axle} axle, undefined in both designs (suspopt kinematics "
                            f"--json names the reason): {', '.join(undefined)}.")
    return s
