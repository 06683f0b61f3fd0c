"""The "Member loads" section: each axle's table of the force in every link, joint,
bushing and the spring per load case (the outer wheel of a turn; results.json's
``member_loads`` has both wheels and the force components)."""

from __future__ import annotations

from ...documents.report_data import MEMBER_LOADS
from ..document import Section, Table
from ..style import fmt

#: the baseline is shown beside the optimised value when they differ by more than this
SHOWN_CHANGE_N = 1.0


def _value(r) -> float | None:
    """What a cell shows: a link's or the spring's axial force (signed), else |F|."""
    return r.axial_N if r.kind in ("link", "spring") else r.F


def _cell(opt, base) -> str:
    if base is None or opt is None or abs(opt - base) <= SHOWN_CHANGE_N:
        return fmt(opt)
    return f"{fmt(opt)} ({fmt(base)})"


@MEMBER_LOADS.builder
def member_loads(results, data, m) -> Section:
    s = Section("member_loads", "Member loads")
    s.blocks.append("The force in every member at the design position under each load "
                    "case (the corner in the vehicle: the spring carries the vertical "
                    "load; the anti-roll bar and the damper carry nothing). A turn's "
                    "outer wheel is shown; results.json's member_loads has both wheels, "
                    "the force components (ISO 8855, the force the member exerts on the "
                    "body, or on the knuckle at a ball joint) and the bushings' "
                    "deflections. Two rigid pivots of one arm share the load along their "
                    "line equally.")
    for axle, designs in m.axles.items():
        opt, base = designs.get("optimised", []), designs.get("baseline", [])
        members = list(dict.fromkeys((r.member, r.kind, r.at) for r in opt))
        cells = {(r.member, r.case): r for r in opt}
        before = {(r.member, r.case): r for r in base}
        rows = []
        for member, kind, at in members:
            row = [member, kind, at]
            for c in m.cases:
                r, b = cells.get((member, c)), before.get((member, c))
                row.append(_cell(_value(r) if r else None, _value(b) if b else None))
            rows.append(row)
        s.blocks.append(Table(
            f"{axle} member loads [N]: links and the spring their axial force (links: "
            f"tension +; the spring: compression +), joints and bushings |F|; in "
            f"parentheses the baseline where it differs", ["member", "kind", "at", *m.cases],
            rows, [False, False, False] + [True] * len(m.cases)))
    return s
