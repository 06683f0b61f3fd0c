"""What the design report draws, computed once after the solve and stored beside
``results.json`` (``report_data.json``, :mod:`suspopt.documents.report_data`), so
``suspopt report`` redraws without solving. Each model section's producer is attached
to its registration (:mod:`suspopt.documents.sections`).

Everything here is evaluated for two designs, the study's *baseline* (every input as
given) and the *optimised* one (the verification's context, on the written files read
back), with the same models the quantities use: the continuation solver's sweeps, the
full-car ride model, the roll ramp, the ideal-braking closed forms and the stop
simulation, the strut balance, the adjuster's motor simulation (the K&C rig's part is
in :mod:`.report_kc`, the handling events' in :mod:`.report_handling`; the traces'
rounding in :mod:`.traces`). A section appears only when the study can evaluate its
model (its quantities exist); a model that cannot run on a design (a sweep out of
reach) leaves its part out with the reason in ``notes``.
"""

from __future__ import annotations

import datetime as _dt

import numpy as np

from ..axles import AxleName
from ..documents.base import finite
from ..documents.report_data import (ADJUSTER, BRAKING, FORMAT, MEMBER_LOADS, RIDE, ROLL,
                                     STRUT, AxleData, ReportData)
from ..documents.sections import SECTIONS
from ..dynamics import brake_balance as bb
from ..dynamics.comfort import comfort_label
from ..dynamics.full_car.frequency_response import track_frf
from ..dynamics.full_car.modal import modes
from ..dynamics.stop.brakes import BrakeCommand
from ..dynamics.stop.equations import ABS_MIN_SPEED
from ..dynamics.strut_loads import both_directions, inclination_sweep
from ..errors import KinematicsError, SuspoptError
from ..kinematics.axle import Axle
from ..kinematics.metrics import METRICS
from ..optimise.context import VerifyContext
from ..optimise.numeric import numeric_context
from ..optimise.paths import paths
from ..optimise.quantities import resolve
from ..optimise.quantity_sets import adjuster as q_adjuster
from ..optimise.quantity_sets import braking as q_braking
from ..optimise.quantity_sets import comfort as q_comfort
from ..optimise.quantity_sets import ride as q_ride
from ..optimise.quantity_sets.strut import case_names, load_cases
from . import member_table
from . import report_handling, report_kc  # noqa: F401  (attach their sections' producers)
from .report_kc import kc_names
from .traces import number, trace
from .verify import target_values

DESIGNS = ("baseline", "optimised")
#: kinematic curves (column, which sweeps)
KIN_COLUMNS = ("camber_deg", "toe_deg", "track_change_mm", "rc_height_mm",
               "axle_rc_height_mm", "spring_mr", "anti_dive_pct", "anti_lift_pct",
               "anti_squat_pct", "caster_deg", "kpi_deg", "scrub_radius_mm",
               "mechanical_trail_mm", "road_wheel_angle_deg", "wheel_travel_mm")
#: the steering curves of the rack sweep (the axle's two wheels: :class:`~suspopt.
#: kinematics.axle.Axle`)
STEER_COLUMNS = ("ackermann_pct", "ackermann_ideal_inner_pct", "turning_circle_m",
                 "steering_ratio")
TRAVEL_MM = 50.0
ROLL_DEG = 4.0
RACK_MM = 30.0
FRF_HZ = (0.3, 30.0, 160)
FRF_OUTPUTS = ("driver_acceleration", "heave_acceleration", "pitch_acceleration",
               "travel_fl", "travel_rl", "tyre_load_fl", "tyre_load_rl")


def collect(problem, study, values_opt: dict, ctx_opt: VerifyContext, quantities: dict
            ) -> ReportData:
    """The report's data document for a solved and verified study."""
    values_base = problem.values()
    s0 = problem.states[0]
    hps = {"baseline": {a: am.hardpoints_at(values_base, s0) for a, am in problem.axles.items()},
           "optimised": ctx_opt.hardpoints}
    ctxs = {"baseline": numeric_context(problem, values_base, hps["baseline"]),
            "optimised": ctx_opt}
    vals = {"baseline": values_base, "optimised": values_opt}
    notes: list[str] = []
    axles = {axle: AxleData.model_validate(finite(
        _axle(axle, hps, problem, notes) | {"design": _design(axle, problem, ctxs, vals,
                                                                quantities)}))
             for axle in problem.axles}
    baseline = _baseline(problem, ctxs["baseline"])
    have = {k for k, v in quantities.items() if v is not None}
    parts = {}
    for key, section in SECTIONS.items():
        if section.needs is not None and section.needs not in have:
            continue
        try:
            part = section.produce(ctxs, vals, problem, study)
        except (SuspoptError, ValueError, RuntimeError, ArithmeticError) as err:
            notes.append(f"{key}: not drawn ({err})")
            continue
        if part is not None:
            parts[key] = section.model.model_validate(finite(part))
    return ReportData(
        format=FORMAT, notes=notes,
        date=_dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        study_file=str(study.file), vehicle=_vehicle(study, problem), design_state=s0,
        axles=axles, baseline_quantities=baseline,
        baseline_targets=_baseline_targets(problem, ctxs["baseline"]),
        target_curves={t.name: _curve(t) for t in problem.targets if t.kind == "curve"},
        units=_units(problem, [*quantities, *baseline]), **parts)


def _units(problem, names) -> dict[str, str]:
    """Every quantity's unit, from the registry (the report labels its values by it)."""
    out = {}
    for n in names:
        if n not in out:
            out[n] = resolve(n, tuple(problem.axles), problem.states).quantity.unit
    return out


#: quantities the report shows before → after besides the targets'
HEADLINE = ("front.ride_frequency_hz", "rear.ride_frequency_hz", "front.damping_ratio",
            "rear.damping_ratio", "ride_frequency_ratio", "roll_gradient_deg_per_g",
            "lltd_front", "front.roll_stiffness_N_m_per_deg", "rear.roll_stiffness_N_m_per_deg",
            "pitch_gradient_braking_deg_per_g", "pitch_gradient_traction_deg_per_g",
            "braking.max_decel_g", "braking.distance_m", "braking.mfdd_m_per_s2",
            "braking.front_lock_margin")


def _baseline(problem, ctx) -> dict:
    """The baseline's verified value of each design-position target and headline
    quantity (targets over travel are judged at their stations: left out here)."""
    names = [t.ref.name for t in problem.targets if len(t.stations) == 1]
    names += [n for n in HEADLINE if n not in names]
    out = {}
    for n in names:
        try:
            ref = resolve(n, tuple(problem.axles), problem.states)
            out[n] = number(np.ravel(ref.verify(ctx, 0.0))[0])
        except (SuspoptError, KeyError, ValueError, RuntimeError, ArithmeticError):
            continue
    return out


def _design(axle, problem, ctxs, vals, quantities) -> dict:
    """The K&C summary of a corner at the design position: every kinematic metric, the
    roll steer and, where the corner has bushings, its K&C quantities. The optimised
    values are the verification's own (``quantities``, results.json's), the baseline's
    are evaluated here by the same verification models on the design as given."""
    have = {n for n in quantities if n.startswith(axle + ".") and "@" not in n}
    rows = [f"{axle}.{m}" for m in METRICS if m != "wheel_rate_N_per_mm"]
    rows.append(f"{axle}.roll_steer_deg_per_deg")
    if any(ctx.hardpoints[axle].bushings for ctx in ctxs.values()):
        rows += kc_names(axle, vals["optimised"])
    rows = [n for n in rows if n in have]
    base = {}
    for n in rows:
        ref = resolve(n, tuple(problem.axles), problem.states)
        try:
            base[n] = number(np.ravel(ref.verify(ctxs["baseline"], 0.0))[0])
        except (SuspoptError, ValueError, RuntimeError, ArithmeticError):
            base[n] = None                   # undefined on the design as given
    return {"baseline": base, "optimised": {n: quantities[n] for n in rows}}


def _baseline_targets(problem, ctx) -> dict:
    """Each target's baseline value, judged as its verified value is (its verification
    stations and reduction: a target over travel its worst station or RMS error)."""
    out = {}
    for t in problem.targets + problem.checks:
        try:
            v = target_values(t, ctx)
            out[t.name] = number(t.reduce(v, t.verify_stations)) if np.isfinite(v).all() \
                else None
        except (SuspoptError, KeyError, ValueError, RuntimeError, ArithmeticError):
            out[t.name] = None
    return out


def _curve(t) -> list:
    """A curve target's goal over its travel: its given points there and both ends."""
    z0, z1 = float(t.stations[0]), float(t.stations[-1])
    z = np.union1d([z0, z1], [c for c in t.curve[0] if z0 <= c <= z1])
    return [trace(z), trace(t.curve_at(z))]


def _vehicle(study, problem) -> str:
    names = []
    for a, am in problem.axles.items():
        hp = am.hardpoints
        kind = hp.type.replace("_", " ")
        names.append(f"{a}: {hp.suspension.name}" + (
            "" if kind.lower() in hp.suspension.name.lower() else f" ({kind})"))
    return "; ".join(names) or study.name


# -- geometry and kinematics ---------------------------------------------------------
def _links(hp) -> list[list[str]]:
    """The point pairs drawn as lines: the layout's links and axes, the wheel-carrier
    points joined to the wheel centre, and the spring/damper axes."""
    lay = hp.layout
    pairs = {tuple(p) for p in lay.distinct}
    pairs |= {("wheel_center", k) for k in lay.knuckle if k != "wheel_center"}
    pairs |= {("spring_upper", "spring_lower"), ("damper_upper", "damper_lower"),
              ("arb_link_lower", "arb_link_upper")}
    return sorted([a, b] for a, b in pairs if a in hp.points and b in hp.points)


def _axle(axle, hps, problem, notes) -> dict:
    base = hps["baseline"][axle]
    out = {"name": base.suspension.name, "type": base.type, "side": base.suspension.side,
           "loaded_radius_mm": number(base.wheel.loaded_radius_mm), "links": _links(base),
           "points": {d: {k: [round(float(c), 4) for c in v]
                          for k, v in hps[d][axle].points.items()} for d in DESIGNS},
           "sweeps": {}}
    steered = problem.axles[axle].model.type.steered
    sweeps = {"travel": [np.linspace(-TRAVEL_MM, TRAVEL_MM, 41), 0.0, 0.0],
              "roll": [0.0, 0.0, np.linspace(-ROLL_DEG, ROLL_DEG, 17)]}
    if steered and axle == AxleName.FRONT:       # a rear "rack" is a rear-steer actuator: not drawn
        sweeps["rack"] = [0.0, np.linspace(-RACK_MM, RACK_MM, 25), 0.0]
    for kind, (t, r, f) in sweeps.items():
        curves = {}
        for d in DESIGNS:
            table = _sweep(hps[d][axle], kind, t, r, f)
            if table is None:
                notes.append(f"{axle}: the {d} {kind} sweep could not be solved; left out")
                curves = None
                break
            x = {"travel": "travel_mm", "rack": "rack_mm", "roll": "roll_deg"}[kind]
            cols = KIN_COLUMNS + (STEER_COLUMNS if kind == "rack" else ())
            curves[d] = {"x": trace(table[x])} | {
                c: trace(table[c]) for c in cols
                if c in table and np.isfinite(table[c].to_numpy()).any()}
        if curves:
            out["sweeps"][kind] = curves
    return out


def _sweep(hp, kind, t, r, f):
    """The sweep's table; a shorter one when the full range is out of reach."""
    for scale in (1.0, 0.6, 0.3):
        try:
            return Axle(hp).sweep(*(v * scale if np.ndim(v) else v for v in (t, r, f))).table
        except KinematicsError:
            continue
    return None


# -- ride ------------------------------------------------------------------------------
@RIDE.producer
def _ride(ctxs, vals, problem, study) -> dict:
    speed = vals["optimised"][paths.ride.speed_kmh]
    f = np.geomspace(*FRF_HZ)
    out = {"speed_kmh": speed, "f_hz": trace(f), "frf": {}, "modes": {}, "bump": {},
           "weighted_rms_m_s2": {}, "comfort": {}}
    aw = resolve("ride.weighted_rms_m_s2", tuple(problem.axles), problem.states).quantity
    for d, ctx in ctxs.items():
        p = q_comfort.vehicle_of(ctx, "")
        frf = track_frf(p, speed / 3.6, f, "left")
        out["frf"][d] = {k: trace(np.hypot(*(np.asarray(c, float).ravel() for c in frf[k])))
                         for k in FRF_OUTPUTS if k in frf}
        out["modes"][d] = [{"kind": m.kind, "frequency_hz": number(m.natural_frequency_hz),
                            "damping_ratio": number(m.damping_ratio)}
                           for m in modes(p)]
        a = float(aw.fn(ctx, None, "", 0.0))          # the spectral integral (the NLP's)
        out["weighted_rms_m_s2"][d] = number(a)
        out["comfort"][d] = comfort_label(a)
        try:
            run = q_comfort._bump_run(ctx, "")
        except (KeyError, ValueError):
            continue
        out["bump"][d] = {"t_s": trace(run.t_s), "driver_acc_m_s2": trace(run.driver_acc_m_s2),
                          "travel_fl_mm": trace(1000 * run.travel_m[:, 0]),
                          "travel_rl_mm": trace(1000 * run.travel_m[:, 2]),
                          "tyre_load_fl_N": trace(run.tyre_load_N[:, 0])}
    if not out["bump"]:
        del out["bump"]
    return out


@ROLL.producer
def _roll(ctxs, vals, problem, study) -> dict:
    out = {"ramp": {}}
    for d, ctx in ctxs.items():
        r = q_ride.ramp(ctx, "")
        out["ramp"][d] = {"ay_g": trace(r.ay_g), "roll_deg": trace(r.roll_deg),
                          "pitch_deg": trace(r.pitch_deg),
                          "roll_gradient_deg_per_g": number(r.roll_gradient_deg_per_g),
                          "lltd_front": number(r.lltd_front),
                          "camber_front_deg": trace(r.camber_to_ground_deg[AxleName.FRONT, "right"]),
                          "camber_rear_deg": trace(r.camber_to_ground_deg[AxleName.REAR, "right"])}
    return out


# -- braking ---------------------------------------------------------------------------
@BRAKING.producer
def _braking(ctxs, vals, problem, study) -> dict:
    s0 = problem.states[0]
    v = vals["optimised"]
    m, ff = v[paths.load_state(s0).mass_kg], v[paths.load_state(s0).front_fraction]
    h, L = v[paths.load_state(s0).cg_height_mm] / 1000, v[paths.vehicle.wheelbase_mm] / 1000
    mus = np.linspace(0.0, max(1.2, v[paths.braking.mu_max]), 61)
    f1, f2 = (np.asarray(x, float) for x in bb.ideal_forces(m, mus, ff, h, L))
    lines = {}
    for mu in sorted({v[paths.braking.mu_min], v[paths.braking.mu], v[paths.braking.mu_max]}):
        x = np.linspace(0.0, mu * m * bb.G * 1.05, 40)
        front, rear = (np.asarray(y, float) for y in bb.lock_lines(mu, m, ff, h, L, x))
        lines[f"{mu:g}"] = {"fx_front_N": trace(x), "front_lock_N": trace(front),
                            "rear_lock_N": trace(rear)}
    out = {"state": s0, "mass_kg": m, "mu": v[paths.braking.mu], "speed_kmh": v[paths.braking.speed_kmh],
           "parabola": {"mu": trace(mus), "fx_front_N": trace(f1), "fx_rear_N": trace(f2)},
           "lock_lines": lines, "share": {}, "stop": {}}
    on = bool(v[paths.braking.abs] > 0.5)         # as the stop simulation reads it
    out["abs"] = on
    if on:
        out |= {"abs_slip_high": BrakeCommand.abs_slip_high,
                "abs_slip_low": BrakeCommand.abs_slip_low,
                "abs_min_speed_kmh": ABS_MIN_SPEED * 3.6}
    for d, ctx in ctxs.items():
        out["share"][d] = vals[d][paths.brakes.front_share]
        r = q_braking.stop_at(ctx, "")
        out["stop"][d] = {"t_s": trace(r.t), "speed_kmh": trace(np.asarray(r.speed) * 3.6),
                          "decel_g": trace(r.decel_g), "pitch_deg": trace(r.pitch_deg),
                          "distance_m": trace(r.states["s"]),
                          "slip_front": trace(r.outputs["slip_f"]),
                          "slip_rear": trace(r.outputs["slip_r"]),
                          "stop_distance_m": number(r.distance), "first_lock": r.first_lock}
    return out


# -- strut -------------------------------------------------------------------------------
@STRUT.producer
def _strut(ctxs, vals, problem, study) -> dict | None:
    """The side load of the study's ``[strut]`` axle (none without one)."""
    strut = getattr(study.spec, "strut", None)
    if strut is None or strut.axle not in problem.axles:
        return None
    axle = strut.axle
    hps = {d: ctx.hardpoints for d, ctx in ctxs.items()}
    # a case with a lateral acceleration as its inner and its outer wheel
    names = case_names(vals["optimised"])
    cases = [c for c in names if f"{c}.inner" not in names]
    axles, states = tuple(problem.axles), problem.states
    # over the side-load targets' travel when there are any (their worst case is then
    # the table's), else +-TRAVEL_MM
    spans = [(float(t.stations[0]), float(t.stations[-1])) for t in problem.targets
             if t.ref.name.startswith(f"{axle}.strut_side_load_N") and len(t.stations) > 1]
    lo, hi = (min(a for a, _ in spans), max(b for _, b in spans)) if spans else \
        (-TRAVEL_MM, TRAVEL_MM)
    zs = np.linspace(lo, hi, 21)
    out = {"axle": axle, "cases": cases, "travel_mm": trace(zs), "side_load_N": {},
           "inclination": {}}
    for d, ctx in ctxs.items():
        out["side_load_N"][d] = {}
        for c in cases:
            ref = resolve(f"{axle}.strut_side_load_N.{c}", axles, states)
            try:
                out["side_load_N"][d][c] = trace(ref.verify(ctx, zs))
            except KinematicsError:
                out["side_load_N"][d][c] = trace(ref.verify(ctx, zs * 0.5))
                out["travel_mm"] = trace(zs * 0.5)
    s0 = problem.states[0]
    v = vals["optimised"]
    spec = both_directions({c: {k: v[paths.load_case(c)[k]] for k in
                                ("ax_g", "ay_g", "vertical_factor")}
                            for c in load_cases(v)}, problem.axles[axle].hardpoints.side_sign)
    veh = {"mass_kg": v[paths.load_state(s0).mass_kg],
           "front_fraction": v[paths.load_state(s0).front_fraction],
           "unsprung_mass_kg": v[paths.axle(axle).unsprung_mass_kg]}
    offset = v.get(paths.axle(axle).strut.spring_offset_mm, 0.0)
    offset = offset if offset == offset else 0.0
    df = inclination_sweep(hps["optimised"][axle], spec, veh, range(-20, 31, 2), offset)
    out["inclination"] = {"offset_mm": offset, "deg": trace(sorted(set(df["inclination_deg"])))}
    out["inclination"]["side_load_N"] = {
        c: trace(df[df["case"] == c].sort_values("inclination_deg")["side_load_N"])
        for c in cases}
    beta = v.get(paths.axle(axle).strut.spring_inclination_deg)
    out["inclination"]["design_deg"] = number(beta) if beta is not None else None
    return out


# -- member loads ------------------------------------------------------------------------
@MEMBER_LOADS.producer
def _member_loads(ctxs, vals, problem, study) -> dict | None:
    """Each axle's member loads per load case, baseline and optimised: the outer wheel of
    a case with a lateral acceleration (results.json has both wheels)."""
    tables = {d: member_table.table(ctx) for d, ctx in ctxs.items()}
    if tables["optimised"] is None:
        return None
    keep = ("case", "wheel", "member", "kind", "at", "F", "axial_N")
    out = {a: {d: [{k: r[k] for k in keep} for r in rows if r["axle"] == a
                   and r["wheel"] != "inner"] for d, rows in tables.items()}
           for a in problem.axles}
    return {"cases": load_cases(vals["optimised"]), "axles": out}


# -- adjuster ----------------------------------------------------------------------------
@ADJUSTER.producer
def _adjuster(ctxs, vals, problem, study) -> dict:
    out = {"kind": problem.settings["adjuster"]["kind"], "sim": {}, "model": {}}
    for d, ctx in ctxs.items():
        sim = q_adjuster.simulation(ctx, "")
        out["sim"][d] = {k: trace(sim[k]) for k in ("t", "current_A", "speed_rad_s", "lift_mm",
                                                   "load_N") if k in sim}
        out["model"][d] = {k: number(v) for k, v in q_adjuster.model(ctx, "").items()
                           if np.ndim(v) == 0}
    return out
