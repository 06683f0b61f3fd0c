"""The builders of the model sections (ride, roll, braking, strut, adjuster), each
attached to its registration (:mod:`suspopt.documents.sections`). A quantity's row is
labelled by its name and the unit the document carries (the quantity registry's); a
section's own values by what their model declares (:func:`described`)."""

from __future__ import annotations

from functools import partial

from ...axles import AXLES
from ...documents.report_data import (ADJUSTER, BRAKING, RIDE, ROLL, STRUT, Braking, Ramp,
                                      Ride, Stop, described)
from .. import figures as F
from .. import figures_stop
from ..document import Figure, Section, Table
from ..style import fmt, unit_text

COLUMNS = ["quantity", "baseline", "optimised", "unit"]
NUMERIC = [False, True, True, False]


def _q(results, name):
    return results.quantities.get(name)


def _unit(data, name) -> str:
    return unit_text(data.units.get(name, ""))


def _qrows(results, data, names) -> list[list[str]]:
    """A row per quantity the study has: its name, baseline, optimised (verified), unit."""
    base = data.baseline_quantities
    return [[n, fmt(base.get(n)), fmt(_q(results, n)), _unit(data, n)]
            for n in names if _q(results, n) is not None]


def _own(model, field, baseline, optimised) -> list[str]:
    label, unit = described(model, field)
    return [label, fmt(baseline), fmt(optimised), unit_text(unit)]


@RIDE.builder
def ride(results, data, r) -> Section:
    s = Section("ride", "Ride")
    rows = [_own(Ride, "weighted_rms_m_s2", r.weighted_rms_m_s2.get("baseline"),
                 r.weighted_rms_m_s2.get("optimised")),
            _own(Ride, "comfort", r.comfort.get("baseline"), r.comfort.get("optimised"))]
    s.blocks.append(f"At {fmt(r.speed_kmh)} km/h on the study's ISO 8608 road. The "
                    f"verification's time-domain run on a random road gives "
                    f"{fmt(_q(results, 'ride.weighted_rms_m_s2'))} "
                    f"{_unit(data, 'ride.weighted_rms_m_s2')} for the optimised design.")
    rows += _qrows(results, data, [f"{a}.{q}" for a in AXLES
                                   for q in ("ride_frequency_hz", "damping_ratio")])
    s.blocks.append(Table("Ride comfort and frequencies (baseline, optimised)", COLUMNS,
                          rows, NUMERIC))
    mrows = []
    for mb, mo in zip(r.modes["baseline"], r.modes["optimised"]):
        mrows.append([mo.kind, fmt(mb.frequency_hz), fmt(mo.frequency_hz),
                      fmt(mb.damping_ratio, 3), fmt(mo.damping_ratio, 3)])
    s.blocks.append(Table("Full-car modes: natural frequency [Hz] and damping ratio [-]",
                          ["mode", "f baseline [Hz]", "f optimised [Hz]", "ζ baseline",
                           "ζ optimised"], mrows, [False, True, True, True, True]))
    s.blocks.append(Figure("ride_frf", "Frequency responses to one wheel track (left) at "
                           "the study speed: magnitudes per metre of road height.",
                           partial(F.ride_frf, r)))
    if r.bump:
        s.blocks.append(Figure("ride_bump", "Response to the study's speed bump.",
                               partial(F.ride_bump, r.bump)))
    return s


@ROLL.builder
def roll(results, data, r) -> Section:
    rows = _qrows(results, data, ("roll_gradient_deg_per_g", "lltd_front",
                                  "front.roll_stiffness_N_m_per_deg",
                                  "rear.roll_stiffness_N_m_per_deg",
                                  "pitch_gradient_braking_deg_per_g",
                                  "pitch_gradient_traction_deg_per_g"))
    s = Section("roll", "Roll and pitch")
    rb, ro = r.ramp["baseline"], r.ramp["optimised"]
    for name in ("roll_gradient_deg_per_g", "lltd_front"):    # else the same (verified)
        if _q(results, name) is None:
            rows.append(_own(Ramp, name, getattr(rb, name), getattr(ro, name)))
    s.blocks.append("Roll gradient and load transfer as verified: the quasi-static "
                    "lateral-acceleration ramp on the re-solved kinematics, drawn below.")
    s.blocks.append(Table("Roll and pitch (verified values)", COLUMNS, rows, NUMERIC))
    s.blocks.append(Figure("roll_ramp", "The quasi-static lateral-acceleration ramp on "
                           "the re-solved kinematics (a left-hand turn: the outer "
                           "wheels are the right-hand ones).", partial(F.roll_ramp, r)))
    return s


@BRAKING.builder
def braking(results, data, b) -> Section:
    s = Section("braking", "Braking")
    sb, so = b.stop["baseline"], b.stop["optimised"]
    rows = [_own(Braking, "share", b.share.get("baseline"), b.share.get("optimised")),
            _own(Stop, "stop_distance_m", sb.stop_distance_m, so.stop_distance_m),
            _own(Stop, "first_lock", sb.first_lock or "none", so.first_lock or "none")]
    rows += _qrows(results, data, ("braking.max_decel_g", "braking.front_lock_margin",
                                   "braking.distance_m", "braking.mfdd_m_per_s2"))
    s.blocks.append(f"A stop from {fmt(b.speed_kmh)} km/h at μ = {fmt(b.mu)}, load "
                    f"state {b.state} ({fmt(b.mass_kg)} kg).")
    s.blocks.append(Table("Braking: baseline and optimised", COLUMNS, rows, NUMERIC))
    s.blocks.append(Figure("braking_parabola", "Ideal braking parabola with the bias lines "
                           "of both designs and the front/rear lock lines: below the "
                           "parabola the front axle locks first where the bias line meets "
                           "a front lock line first.", partial(F.braking_parabola, b)))
    s.blocks.append(Figure("braking_stop", stop_caption(b),
                           partial(figures_stop.braking_stop, b)))
    return s


def stop_caption(b: Braking) -> str:
    """The stop figure's caption: what the simulation holds, and whether its ABS is on."""
    text = ("The simulated stop (load transfer, tyre slip, brake lag) and each axle's "
            "wheel slip. ")
    if b.abs:
        return text + (f"ABS on: it releases a wheel's brake above {b.abs_slip_high:g} "
                       f"slip and reapplies it below {b.abs_slip_low:g} (the shaded "
                       f"band), down to {b.abs_min_speed_kmh:g} km/h, below which the "
                       "plain brake stops the car.")
    if b.abs is None:
        return text + "Whether ABS was on is not recorded (an older result folder)."
    return text + ("ABS off: a wheel braked past its tyre's peak slip locks (slip 1) "
                   "and slides.")


@STRUT.builder
def strut(results, data, st) -> Section:
    s = Section("strut", "Strut side load")
    z = st.travel_mm
    i0 = min(range(len(z)), key=lambda i: abs(z[i]))
    rows = []
    for c in st.cases:
        b, o = st.side_load_N["baseline"][c], st.side_load_N["optimised"][c]
        rows.append([c, fmt(b[i0]), fmt(o[i0]), fmt(max(v for v in b if v is not None)),
                     fmt(max(v for v in o if v is not None))])
    s.blocks.append(Table(f"{st.axle} top-mount side load per load case [N]: at the design "
                          f"position and the largest over {z[0]:g} to {z[-1]:g} mm",
                          ["load case", "design, baseline", "design, optimised",
                           "largest, baseline", "largest, optimised"], rows,
                          [False, True, True, True, True]))
    s.blocks.append(Figure("strut_travel", "Side load over wheel travel per load case "
                           "(dashed: baseline).", partial(F.strut_travel, st)))
    s.blocks.append(Figure("strut_inclination", "Side load at the design position against "
                           f"the spring-axis inclination (optimised geometry, upper-seat "
                           f"offset {fmt(st.inclination.offset_mm)} mm).",
                           partial(F.strut_inclination, st)))
    return s


#: the closed form's values the adjuster's table shows (adjuster.<key> quantities)
ADJ_ROWS = ("efficiency_raise", "self_locking_margin_deg", "lead_angle_deg", "load_N",
            "screw_torque_N_m", "motor_torque_N_m", "lift_speed_mm_per_s",
            "running_current_A", "lift_time_s", "peak_current_A", "mean_power_W", "energy_J")


@ADJUSTER.builder
def adjuster(results, data, a) -> Section:
    s = Section("adjuster", "Ride-height adjuster")
    mb, mo = a.model.get("baseline", {}), a.model.get("optimised", {})
    rows = [[f"adjuster.{k}", fmt(mb.get(k)), fmt(mo.get(k)), fmt(_q(results, f"adjuster.{k}")),
             _unit(data, f"adjuster.{k}")] for k in ADJ_ROWS
            if mo.get(k) is not None or _q(results, f"adjuster.{k}") is not None]
    s.blocks.append(f"Screw type: {a.kind}. Closed form (the NLP's model: the load at "
                    "the start of the lift held constant) for both designs, and the "
                    "verified value for the optimised one (the thread force balance; the "
                    "lift simulated with the load over the lift from the re-solved corner, "
                    "the screw torque at each instant and the supply's current limit).")
    s.blocks.append(Table("Height adjuster: screw and motor", ["quantity", "baseline",
                                                               "optimised", "verified",
                                                               "unit"], rows,
                          [False, True, True, True, False]))
    s.blocks.append(Figure("adjuster_lift", "Simulated lift from rest at the supply voltage "
                           "(the verification model), with the screw's load over the lift.",
                           partial(F.adjuster_lift, a)))
    return s
