"""The handling section's builder (attached to its registration, :mod:`suspopt.documents.
sections`): per load state, baseline and optimised, the ramp steer's steer against
lateral acceleration, the step steer's time responses and ISO 7401 measures, the lane
change's path with the cones, and every handling quantity."""

from __future__ import annotations

from functools import partial

from ...documents.report_data import HANDLING, Handling
from .. import figures_handling as F
from ..document import Figure, Section, Table
from ..style import fmt, signed, unit_text

#: the step steer's measures: key -> (label, unit)
STEP_ROWS = {}
for _sig, _name, _steady in (("yaw_rate", "yaw rate", ("steady_deg_s", "deg/s")),
                             ("lateral_acceleration", "lateral acceleration",
                              ("steady_g", "g")),
                             ("roll", "roll", ("steady_deg", "deg"))):
    STEP_ROWS |= {f"{_sig}.response_time_s": (f"{_name}: response time (90 %)", "s"),
                  f"{_sig}.peak_response_time_s": (f"{_name}: peak response time", "s"),
                  f"{_sig}.overshoot": (f"{_name}: overshoot", "%"),
                  f"{_sig}.{_steady[0]}": (f"{_name}: steady state", _steady[1])}
STEP_ROWS |= {"yaw_rate_gain_per_s": ("yaw-rate gain per steering-wheel angle", "1/s"),
              "lateral_acceleration_gain_g_per_100deg": (
                  "lateral-acceleration gain per steering-wheel angle", "g/(100 deg)"),
              "tb_factor_deg_s": ("TB factor (yaw peak time × steady sideslip)", "deg s")}
COLUMNS = ["measure", "baseline", "optimised", "unit"]
NUMERIC = [False, True, True, False]


@HANDLING.builder
def handling(results, data, h: Handling) -> Section:
    s = Section("handling", "Handling")
    lane = h.lane_change_speed_kmh is not None
    s.blocks.append(
        f"The time-domain handling model (body yaw, sideslip and roll; Magic Formula "
        f"lateral tyres with relaxation; the corners' steer and camber over travel and "
        f"steering, their K&C compliance) driven at {h.speed_kmh:g} km/h through a "
        "constant-speed ramp steer and an ISO 7401 step steer"
        + (f", and through the ISO 3888-2 double lane change at "
           f"{h.lane_change_speed_kmh:g} km/h with the preview driver" if lane else
           " (no lane change: the study gives no [handling] lane_change_speed_kmh or no "
           "vehicle size)")
        + ", at each load state. The ramp's steer is the front road-wheel angle from the "
        "steering beyond the Ackermann angle L·r/U; its line is fitted in the linear "
        "range and checks the condensed understeer gradient (the NLP's), which the "
        "quasi-static ramp steer (the steady states of the four-wheel model, the "
        "gradient's verification) also shows. Baseline grey dashed, optimised blue "
        "solid; a design the same as the other is drawn once ('design').")
    for state, runs in h.states.items():
        for d, r in runs.items():
            s.blocks += [f"{state}, {d}: {n}." for n in r.notes]
    fig = F.ramp(h)
    if fig is not None:
        s.blocks.append(Figure(
            "handling_ramp", "Ramp steer: front road-wheel steer beyond L·r/U against "
            "lateral acceleration per load state (time domain, the fitted line thick over "
            "its fit range; the condensed gradient dotted through the origin; circles: the "
            "quasi-static ramp steer).", partial(F.ramp, h)))
    if any(r.step for runs in h.states.values() for r in runs.values()):
        s.blocks.append(Figure(
            "handling_step", "ISO 7401 step steer per load state: steering-wheel angle, yaw "
            "rate, lateral acceleration and roll against time.", partial(F.step, h)))
        for state, runs in h.states.items():
            rows = _step_rows(runs)
            if rows:
                s.blocks.append(Table(f"Step steer at {state}: ISO 7401 measures (times "
                                      "from the steering's 50 %; baseline, optimised)",
                                      COLUMNS, rows, NUMERIC))
    for state, runs in h.states.items():
        if any(r.lane for r in runs.values()):
            s.blocks.append(Figure(
                f"handling_lane_{state}", f"ISO 3888-2 double lane change at {state}: the "
                f"CG path in plan (y drawn {F.Y_STRETCH:g}× the scale of x), lanes grey, "
                "cones the body's rectangle touched red; below, steering-wheel angle and "
                "yaw rate over the distance (lanes shaded). " + _drivers(runs),
                partial(F.lane, h, state)))
    s.blocks.append(Table("Handling quantities (verified; baseline, optimised, change)",
                          ["quantity", "baseline", "optimised", "change", "unit"],
                          _quantity_rows(h, data), [False, True, True, True, False]))
    return s


def _drivers(runs) -> str:
    """Which preview driver each design's run is (the first of the drivers tried that
    clears the cones, else the best)."""
    parts = []
    for design, r in runs.items():
        if r.lane is not None:
            ln = r.lane
            parts.append(f"{design}: {ln.cones_hit} cone(s) hit, preview "
                         f"{ln.driver_preview_s:g} s, "
                         f"gain {ln.driver_gain:g} ({ln.attempts} of the drivers tried)")
    return "Driver: " + "; ".join(parts) + "." if parts else ""


def _step_rows(runs) -> list[list[str]]:
    base, opt = (runs[d].step for d in ("baseline", "optimised"))
    if base is None and opt is None:
        return []
    return [[lab, fmt(base.measures.get(k) if base else None),
             fmt(opt.measures.get(k) if opt else None), unit]
            for k, (lab, unit) in STEP_ROWS.items()]


def _quantity_rows(h: Handling, data) -> list[list[str]]:
    rows = []
    for runs in h.states.values():
        base, opt = runs["baseline"].quantities, runs["optimised"].quantities
        for n, v in opt.items():
            b = base.get(n)
            change = v - b if v is not None and b is not None else None
            rows.append([n, fmt(b), fmt(v), signed(change),
                         unit_text(data.units.get(n.partition("@")[0], ""))])
    return rows
