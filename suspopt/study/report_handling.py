"""The report's handling section (``report_data.json``'s ``handling``): for each load
state and both designs, the time-domain model's constant-speed ramp steer (the excess
steer against a_y, its fitted line) beside the condensed gradient and the quasi-static
ramp steer that verifies it, the ISO 7401 step steer's traces and measures, the ISO
3888-2 lane change (when the study gives its speed and the vehicle's size) and every
handling quantity as verified. A study without both axles' tyres has no section (its
registration needs the condensed gradient); an event that cannot run on a design
leaves a note in its place.
"""

from __future__ import annotations

import math
from functools import partial

import numpy as np

from ..axles import AXLES
from ..documents.report_data import HANDLING as SECTION
from ..dynamics.springs import G
from ..errors import SuspoptError
from ..optimise.paths import paths
from ..optimise.quantities import registry, resolve
from ..optimise.quantity_sets import handling as q_handling
from ..optimise.quantity_sets import handling_events as events
from .traces import number, trace

#: the step steer's measures: key -> (StepSteer signal, StepResponse field, scale)
STEP_MEASURES = {
    f"{sig}.{field}": (sig, field, 100.0 if field == "overshoot" else 1.0)
    for sig in ("yaw_rate", "lateral_acceleration", "roll")
    for field in ("response_time_s", "peak_response_time_s", "overshoot")}
FAILURES = (SuspoptError, ValueError, RuntimeError, ArithmeticError)


def quantity_names(axles, states) -> list[str]:
    """Every handling quantity and each axle's roll steer, at each load state (the
    design state's without a suffix, as results.json names them)."""
    bases = [p for p in registry() if p.startswith("handling.")]
    bases += [p.format(axle=a) for p in registry() if p == "{axle}.roll_steer_deg_per_deg"
              for a in AXLES if a in axles]
    return [b + ("" if s == states[0] else f"@{s}") for s in states for b in bases]


@SECTION.producer
def _handling(ctxs, vals, problem, study) -> dict:
    axles, states = tuple(problem.axles), problem.states
    v = vals["optimised"]
    # the time-domain events need more than the condensed quantities (the steering's
    # c-factor; the lane change the vehicle's size and its speed)
    timed = resolve("handling.step.tb_factor_deg_s", axles, states).missing(v, states)
    lane = not timed and not resolve("handling.lane_change.cones_hit", axles,
                                     states).missing(v, states)
    out = {"speed_kmh": number(v[paths.handling.speed_kmh]),
           "lane_change_speed_kmh": number(v[paths.handling.lane_change_speed_kmh])
           if lane else None, "states": {}}
    names = quantity_names(axles, states)
    for s in states:
        out["states"][s] = {d: _runs(ctx, s, timed, lane, [n for n in names if
                                                            _at(n, s, states)], vals[d])
                            for d, ctx in ctxs.items()}
    return out


def _at(name: str, state: str, states) -> bool:
    return (name.partition("@")[2] or states[0]) == state


def _runs(ctx, state, timed: list[str], lane: bool, names, values) -> dict:
    """One design at one load state; ``timed`` the inputs the time-domain events lack."""
    out = {"notes": [], "quantities": {}}
    if timed:
        out["notes"].append("the time-domain events not run: they need "
                            + ", ".join(timed))
    todo = (("ramp", partial(_ramp, timed=not timed)),) + (
        () if timed else (("step", _step),)) + ((("lane", _lane),) if lane else ())
    for key, fn in todo:
        try:
            out[key] = fn(ctx, state)
        except FAILURES as err:
            out["notes"].append(f"{key}: not simulated ({_reason(err)})")
    axles, states = tuple(ctx.problem.axles), ctx.problem.states
    for n in names:
        ref = resolve(n, axles, states)
        if ref.missing(values, states):
            continue
        try:
            out["quantities"][n] = number(np.ravel(ref.verify(ctx, 0.0))[0])
        except FAILURES:
            out["quantities"][n] = None
    return out


def _reason(err) -> str:
    return getattr(err, "reason", None) or str(err)


def _ramp(ctx, state, timed: bool = True) -> dict:
    """The condensed gradient, the quasi-static ramp steer's steady states and (when
    ``timed``) the time-domain ramp with its fitted line."""
    cond = resolve(f"handling.understeer_gradient_deg_per_g@{state}",
                   tuple(ctx.problem.axles), ctx.problem.states)
    out = {"condensed_deg_per_g": number(np.ravel(cond.condensed(ctx))[0])}
    r = q_handling.ramp_steer_result(ctx, state)
    a = np.asarray(r.ay_g, float)
    static = np.degrees(np.asarray(r.steer_rad, float)
                        - r.wheelbase_m * a * G / r.speed_m_per_s ** 2)
    out |= {"static_ay_g": trace(a), "static_excess_steer_deg": trace(static)}
    if not timed:
        return out
    ev = events.ramp_event(ctx, state)
    run = ev.run
    L = events.handling_vehicle(ctx, state).wheelbase_m
    ay = np.asarray(run["ay"], float)
    excess = np.degrees(run["steer_f"] - L * run["r"] / run.speed)
    lo, hi = ev.fit_range_m_s2
    sel = (ay >= lo) & (ay <= hi)
    slope = math.degrees(ev.understeer_rad_per_m_s2)          # deg per m/s²
    # the least-squares intercept of a line of the event's slope over the fit range
    intercept = float(np.mean(excess[sel]) - slope * np.mean(ay[sel]))
    return out | {"ay_g": trace(ay / G), "excess_steer_deg": trace(excess),
                  "fit_ay_g": [lo / G, hi / G],
                  "gradient_deg_per_g": number(ev.understeer_deg_per_g),
                  "intercept_deg": number(intercept)}


def _step(ctx, state) -> dict:
    ev = events.step_event(ctx, state)
    run = ev.run
    measures = {k: number(scale * getattr(getattr(ev, sig), field))
                for k, (sig, field, scale) in STEP_MEASURES.items()}
    measures |= {
        "yaw_rate.steady_deg_s": number(math.degrees(ev.yaw_rate.steady)),
        "lateral_acceleration.steady_g": number(ev.lateral_acceleration.steady / G),
        "roll.steady_deg": number(math.degrees(ev.roll.steady)),
        "yaw_rate_gain_per_s": number(ev.yaw_rate_gain_per_s),
        "lateral_acceleration_gain_g_per_100deg": number(
            ev.lateral_acceleration_gain / G * math.radians(100.0)),
        "tb_factor_deg_s": number(events.tb_factor_deg_s(ev))}
    return {"t_s": trace(run.t), "steer_sw_deg": trace(np.degrees(run["delta_sw"])),
            "yaw_rate_deg_s": trace(np.degrees(run["r"])), "ay_g": trace(run["ay"] / G),
            "roll_deg": trace(np.degrees(run["phi"])), "measures": measures}


def _lane(ctx, state) -> dict:
    ev = events.lane_event(ctx, state)
    run = ev.run
    return {"x_m": trace(run["X"]), "y_m": trace(run["Y"]),
            "steer_sw_deg": trace(np.degrees(run["delta_sw"])),
            "yaw_rate_deg_s": trace(np.degrees(run["r"])),
            "cones": [[float(x), float(y)] for x, y in ev.cones],
            "hit": [bool(h) for h in ev.hit],
            "lanes": [[ln.x0, ln.x1, ln.y_right, ln.y_left] for ln in ev.lanes],
            "cones_hit": int(ev.cones_hit),
            "peak_yaw_rate_deg_s": number(math.degrees(ev.peak_yaw_rate)),
            "peak_ay_g": number(ev.peak_lateral_acceleration / G),
            "driver_preview_s": ev.driver.preview_time_s, "driver_gain": ev.driver.gain,
            "attempts": ev.attempts}
