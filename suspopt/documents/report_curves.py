"""``report_curves.csv``: the curves the report's figures draw, from ``report_data.json``,
as one long-format table an engineer loads into pandas or a spreadsheet.

One row per point: ``figure`` (the report's figure key, e.g. ``kin_front_travel``),
``design`` (baseline / optimised), ``case`` (what else tells the curve apart: a load
case, a load state, a rig test, a friction; empty when nothing does), then the x
quantity, its unit and value and the y quantity, its unit and value; an undefined
point has an empty value. One table of one shape for every figure: a single
``pd.read_csv`` then ``query``/``pivot`` (or a spreadsheet's filter) picks any curve,
whichever figure it came from and however many points it has, and the result folder
stays one flat folder written in one transaction.
"""

from __future__ import annotations

import csv
import io
from typing import Iterator

from .report_data import ReportData

CURVES = "report_curves.csv"
COLUMNS = ("figure", "design", "case", "x", "x_unit", "x_value", "y", "y_unit", "y_value")
#: the unit of each trace the sections store (a corner metric's is its quantity's, in
#: ``data.units``; the axle's own sweep columns are here)
UNITS = {
    "travel_mm": "mm", "rack_mm": "mm", "roll_deg": "deg", "t_s": "s", "t": "s",
    "f_hz": "Hz", "ay_g": "g", "speed_kmh": "km/h", "decel_g": "g", "distance_m": "m",
    "pitch_deg": "deg", "slip_front": "-", "slip_rear": "-", "driver_acc_m_s2": "m/s2",
    "travel_fl_mm": "mm", "travel_rl_mm": "mm", "tyre_load_fl_N": "N",
    "camber_front_deg": "deg", "camber_rear_deg": "deg", "mu": "-", "fx_front_N": "N",
    "fx_rear_N": "N", "front_lock_N": "N", "rear_lock_N": "N", "side_load_N": "N",
    "inclination_deg": "deg", "current_A": "A", "speed_rad_s": "rad/s", "lift_mm": "mm",
    "load_N": "N", "toe_deg": "deg", "camber_deg": "deg", "wc_mm": "mm",
    "excess_steer_deg": "deg", "static_ay_g": "g", "static_excess_steer_deg": "deg",
    "steer_sw_deg": "deg", "yaw_rate_deg_s": "deg/s", "x_m": "m", "y_m": "m",
    "driver_acceleration": "(m/s2)/m", "heave_acceleration": "(m/s2)/m",
    "pitch_acceleration": "(rad/s2)/m", "travel_fl": "m/m", "travel_rl": "m/m",
    "tyre_load_fl": "N/m", "tyre_load_rl": "N/m", "wheel_travel_mm": "mm",
    "ackermann_pct": "%", "ackermann_ideal_inner_pct": "%", "turning_circle_m": "m",
    "axle_rc_height_mm": "mm",
}
SWEEP_X = {"travel": "travel_mm", "rack": "rack_mm", "roll": "roll_deg"}
#: the steering figure's curves (of the rack sweep)
STEERING = ("ackermann_pct", "turning_circle_m", "steering_ratio")


def _unit(name: str, units: dict | None = None) -> str:
    if units and name in units:
        return units[name]
    return UNITS.get(name, "")


def _series(figure, design, case, xname, x, ys: dict, units: dict | None = None
            ) -> Iterator[tuple]:
    """Each y trace against x, a row per point (x and y of one length)."""
    for yname, y in ys.items():
        if yname in ("x", xname) or not y or len(y) != len(x):
            continue
        xu, yu = _unit(xname, units), _unit(yname, units)
        for xv, yv in zip(x, y):
            yield figure, design, case, xname, xu, xv, yname, yu, yv


def curves(data: ReportData) -> Iterator[tuple]:
    """Every figure's curves as rows of :data:`COLUMNS`, in the report's order."""
    for axle, a in data.axles.items():
        units = {k.removeprefix(f"{axle}."): u for k, u in data.units.items()
                 if k.startswith(f"{axle}.")}
        for kind, by_design in a.sweeps.items():
            for d, c in by_design.items():
                yield from _series(f"kin_{axle}_{kind}", d, "", SWEEP_X[kind], c["x"], c,
                                   units)
        for d, c in a.sweeps.get("rack", {}).items():
            yield from _series(f"steering_{axle}", d, "", "rack_mm", c["x"],
                               {k: c[k] for k in STEERING if k in c}, units)
    kc = data.section("kc")
    if kc is not None:
        for axle, a in kc.axles.items():
            units = {k.removeprefix(f"{axle}.kc."): u for k, u in data.units.items()
                     if k.startswith(f"{axle}.kc.")}
            for d, tests in a.tests.items():
                for test, t in tests.items():
                    load = {"load": "kN m" if test == "aligning" else "kN"}
                    yield from _series(f"kc_{axle}_tests", d, test, "load", t.load,
                                       t.model_dump(exclude={"load"}), load)
            for d, c in a.over_travel.items():
                yield from _series(f"kc_{axle}_travel", d, "", "travel_mm", a.travel_mm, c,
                                   units)
    yield from _models(data)


def _models(data: ReportData) -> Iterator[tuple]:
    r = data.section("ride")
    if r is not None:
        for d, frf in r.frf.items():
            yield from _series("ride_frf", d, "", "f_hz", r.f_hz, frf)
        for d, b in (r.bump or {}).items():
            yield from _series("ride_bump", d, "", "t_s", b.t_s, b.model_dump(exclude={"t_s"}))
    ro = data.section("roll")
    if ro is not None:
        for d, ramp in ro.ramp.items():
            yield from _series("roll_ramp", d, "", "ay_g", ramp.ay_g,
                               {k: v for k, v in ramp.model_dump().items()
                                if isinstance(v, list) and k != "ay_g"})
    yield from _handling(data)
    b = data.section("braking")
    if b is not None:
        if b.parabola is not None:
            yield from _series("braking_parabola", "", "ideal braking", "fx_front_N",
                               b.parabola.fx_front_N, {"fx_rear_N": b.parabola.fx_rear_N})
        for mu, ln in b.lock_lines.items():
            yield from _series("braking_parabola", "", f"mu={mu}", "fx_front_N",
                               ln.fx_front_N, ln.model_dump(exclude={"fx_front_N"}))
        for d, s in b.stop.items():
            yield from _series("braking_stop", d, "", "t_s", s.t_s,
                               {k: v for k, v in s.model_dump().items()
                                if isinstance(v, list) and k != "t_s"})
    st = data.section("strut")
    if st is not None:
        for d, by_case in st.side_load_N.items():
            for c, y in by_case.items():
                yield from _series("strut_travel", d, c, "travel_mm", st.travel_mm,
                                   {"side_load_N": y})
        inc = st.inclination
        for c, y in inc.side_load_N.items():
            yield from _series("strut_inclination", "optimised", c, "inclination_deg",
                               inc.deg, {"side_load_N": y})
    adj = data.section("adjuster")
    if adj is not None:
        for d, sim in adj.sim.items():
            yield from _series("adjuster_lift", d, "", "t", sim.get("t", []), sim)


def _handling(data: ReportData) -> Iterator[tuple]:
    h = data.section("handling")
    if h is None:
        return
    for state, runs in h.states.items():
        for d, run in runs.items():
            if run.ramp is not None:
                yield from _series("handling_ramp", d, state, "ay_g", run.ramp.ay_g,
                                   {"excess_steer_deg": run.ramp.excess_steer_deg})
                yield from _series("handling_ramp", d, state, "static_ay_g",
                                   run.ramp.static_ay_g, {"static_excess_steer_deg":
                                                          run.ramp.static_excess_steer_deg})
            if run.step is not None:
                s = run.step
                yield from _series("handling_step", d, state, "t_s", s.t_s,
                                   {k: getattr(s, k) for k in ("steer_sw_deg",
                                                               "yaw_rate_deg_s", "ay_g",
                                                               "roll_deg")})
            if run.lane is not None:
                ln = run.lane
                yield from _series(f"handling_lane_{state}", d, state, "x_m", ln.x_m,
                                   {k: getattr(ln, k) for k in ("y_m", "steer_sw_deg",
                                                                "yaw_rate_deg_s")})


def csv_text(data: ReportData) -> str:
    """The file's text: a header of :data:`COLUMNS`, then :func:`curves`' rows."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(COLUMNS)
    for row in curves(data):
        w.writerow(["" if v is None else v for v in row])
    return buf.getvalue()
