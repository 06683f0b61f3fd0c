"""Handling events as quantities: the time-domain model
(:mod:`suspopt.dynamics.handling_sim`) built from the study's own corners, run through
the constant-speed ramp steer, the ISO 7401 step steer and the ISO 3888-2 double lane
change.

The vehicle (:func:`handling_vehicle`) takes from the corner models, not from the
condensed formulas: each corner's road-wheel angle and camber over its wheel travel
(the re-solved kinematics over ±RAMP_TRAVEL_MM), each front wheel's road-wheel angle
over the steering-wheel angle (the rack through ``c_factor_mm_per_rev``: the Ackermann
geometry and the kinematic steering ratio), the K&C rig's lateral-force and aligning
compliances (bushed corners), the roll centres at the design position, the roll
stiffnesses of springs, bars and HIS and the tyres' in series. Both directions of
travel enter because each wheel reads its own travel (the outer in bump, the inner in
rebound).

The events' results are analysis outputs (``target=False``): no NLP expression stands
for them, a target may bound them and the simulation checks it. The ramp steer's
understeer gradient is the time-domain check of the condensed
``handling.understeer_gradient_deg_per_g`` (reported beside it, its own quantity).

Simplifications (said where they matter): the steering's and the travel's effects on a
wheel's angle add (no cross term of steer and travel); the compliances are the rig's
linear ones at the design position; the roll damping is the wheel dampers' c·t²/2 (or
0.3 of critical on the roll inertia without dampers); the body's plan is a rectangle of
the overall length and width with the overhangs equal front and rear.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from ...axles import AXLES, AxleName
from ...dynamics import vehicle as vehicle_data
from ...dynamics.handling_sim.events import (LaneChange, RampSteer, StepSteer, lane_change,
                                             ramp_steer, step_steer)
from ...dynamics.handling_sim.params import N_LOOKUP, AxleHandling, HandlingVehicle
from ...dynamics.springs import G
from ...dynamics.tyre_lateral import DEG
from ..paths import paths
from ..quantities import Quantity, register
from .braking import DEFAULT_DAMPING_RATIO
from ...errors import SuspoptError
from ...kinematics.compliance import RESPONSES, joints_of, rate_values
from ...kinematics.rig import Rig
from .handling import (_CONTACT_RISE, _bushed, _left_corner, _needs_speed, _speed,
                       _static_tyre_load, _tyre)
from .ride import RAMP_TRAVEL_MM, _given, _load_transfer, tyre_roll_stiffness
from .ride import roll_stiffness as suspension_roll_stiffness

STEER_SPAN_REV = 0.5       # the steering lookup's steering-wheel range, ± turns
STEP_AY = 4.0              # m/s²: ISO 7401's level for the default step
STEP_START_S = 1.0         # seed 001's Table 27
STEP_HOLD_S = 6.0          # long enough for a slow yaw mode near the critical speed
STEP_SECANTS = 5           # at most this many runs to find the step for STEP_AY
STEP_AY_TOL = 0.01         # ... within this share of it
FORCE_SPAN_FZ = 1.5        # the compliance lookups' lateral force, ± static tyre loads


def _travel_curves(ctx, axle, state):
    """(travel m, road-wheel angle rad + left, camber rad + top outward) of the left
    corner over ±RAMP_TRAVEL_MM, N_LOOKUP points."""
    s = _left_corner(ctx, axle, state)
    z = np.linspace(-RAMP_TRAVEL_MM, RAMP_TRAVEL_MM, N_LOOKUP)
    m = s.metrics(s.solve(z))
    return (tuple(z / 1000), tuple(np.radians(m["road_wheel_angle_deg"].to_numpy())),
            tuple(np.radians(m["camber_deg"].to_numpy())))


def _steering(ctx, state):
    """The left front wheel's road-wheel angle change (rad, + left) over the
    steering-wheel angle (rad, + left) through the rack, ±STEER_SPAN_REV."""
    s = _left_corner(ctx, AxleName.FRONT, state)
    c = ctx.input(paths.vehicle.c_factor_mm_per_rev)
    rack = np.linspace(-STEER_SPAN_REV, STEER_SPAN_REV, N_LOOKUP) * c
    yaw = np.radians(s.metrics(s.solve(np.zeros_like(rack), rack_mm=rack))[
        "road_wheel_angle_deg"].to_numpy())
    yaw = yaw - yaw[N_LOOKUP // 2]
    sign = 1.0 if yaw[-1] - yaw[0] > 0 else -1.0      # + steering wheel turns left
    sw = sign * rack / c * 2 * math.pi
    order = np.argsort(sw)
    return tuple(sw[order]), tuple(yaw[order])


def _compliance_curves(ctx, axle, state, trail_mm) -> dict:
    """The left wheel's steer and inclination (rad) under its own lateral force F at
    the contact point and its aligning moment −t_p·F, over ±FORCE_SPAN_FZ static tyre
    loads: the nonlinear K&C rig at the design position, each equilibrium started from
    its neighbour's; a force it cannot carry ends that side. No bushings: none."""
    if not _bushed(ctx, axle):
        return {}
    hp = ctx.hardpoints[axle]
    joints = joints_of(hp)
    s = ctx.solver(axle, state)
    rig = Rig(s.model, joints, s.p, rate_values(hp, joints), what=f"{axle} corner")
    q0 = ctx.poses(axle, np.array([0.0]), state)[:, 0]
    span = FORCE_SPAN_FZ * _static_tyre_load(ctx, axle, state)
    forces = np.linspace(-span, span, N_LOOKUP)
    rest = rig.equilibrium(q0)
    out = {}
    toe, camber = RESPONSES.index("toe"), RESPONSES.index("camber")
    i0 = N_LOOKUP // 2
    for step in (1, -1):
        start = rest["y"]
        for i in range(i0, N_LOOKUP if step > 0 else -1, step):
            try:
                eq = rig.equilibrium(q0, f_cp=(0.0, forces[i], 0.0),
                                     m_z=-trail_mm * forces[i], start=start)
            except SuspoptError:
                break
            out[i], start = eq["responses"] - rest["responses"], eq["y"]
    keep = sorted(out)
    f = tuple(forces[keep])
    # toe-in + turns the left wheel to the right; its camber + leans it to +y
    return {"steer_over_force": (f, tuple(-np.radians([out[i][toe] for i in keep]))),
            "inclination_over_force": (f, tuple(np.radians([out[i][camber] for i in keep])))}


def handling_vehicle(ctx, state) -> HandlingVehicle:
    """The time-domain model's vehicle at a load state, from the study's corners."""
    s = ctx.problem.state(state)

    def build():
        pre = paths.load_state(s)
        m = ctx.input(pre.mass_kg)
        ff = ctx.input(pre.front_fraction)
        L = ctx.input(paths.vehicle.wheelbase_mm)
        lt = _load_transfer(ctx, s)
        axles = {}
        for a in AXLES:
            t = _tyre(a)
            z, steer, camber = _travel_curves(ctx, a, s)
            tp = ctx.input(t.pneumatic_trail_mm)
            rise = ctx.station(a, _CONTACT_RISE, 0.0, s, [])
            track = ctx.solver(a, s).design()["half_track_mm"] * 2
            damping = ctx.input(paths.axle(a).damping_N_s_per_m)
            c_roll = damping * (track / 1000) ** 2 / 2 if _given(
                ctx, paths.axle(a).damping_N_s_per_m) else math.nan
            axles[a] = AxleHandling(
                ctx.input(t.cornering_stiffness_N_per_deg) / DEG, ctx.input(t.peak_mu),
                ctx.input(t.shape_factor), ctx.input(t.relaxation_length_mm) / 1000,
                track / 1000, suspension_roll_stiffness(ctx, a, s) / DEG,
                ctx.metric(a, "rc_height_mm", 0.0, s) / 1000,
                load_sensitivity_per_kN=ctx.input(t.load_sensitivity_per_kN),
                camber_stiffness_N_per_rad=ctx.input(t.camber_stiffness_N_per_deg) / DEG,
                pneumatic_trail_m=tp / 1000, roll_damping_N_m_s_per_rad=c_roll,
                unsprung_mass_kg=2 * ctx.input(paths.axle(a).unsprung_mass_kg),
                unsprung_cg_height_m=ctx.input(paths.axle(a).loaded_radius_mm) / 1000,
                tyre_roll_stiffness_N_m_per_rad=tyre_roll_stiffness(ctx, a) / DEG,
                contact_rise=rise[0], contact_rise_curvature_per_m=rise[1] * 1000,
                steer_over_travel=(z, steer), camber_over_travel=(z, camber),
                **_compliance_curves(ctx, a, s, tp),
                design_load_N=_static_tyre_load(ctx, a, ""))
        steering = _steering(ctx, s)
        # the kinematics' own steering ratio (steering wheel per road wheel) at the centre
        ratio = 1 / ctx.metric(AxleName.FRONT, "steering_ratio", 0.0, s)
        iz = ctx.input(pre.yaw_inertia_kg_m2) if _given(ctx, pre.yaw_inertia_kg_m2) else (
            vehicle_data.yaw_inertia_kg_m2(m, L, ctx.input(paths.vehicle.overall_length_mm))
            if _given(ctx, paths.vehicle.overall_length_mm) else None)
        ix = ctx.input(pre.roll_inertia_kg_m2) if _given(ctx, pre.roll_inertia_kg_m2) else (
            vehicle_data.roll_inertia_kg_m2(m, ctx.input(paths.vehicle.roof_height_mm),
                                            ctx.input(pre.cg_height_mm),
                                            axles[AxleName.FRONT].track_m * 1000)
            if _given(ctx, paths.vehicle.roof_height_mm) else None)
        v = HandlingVehicle(m, ff, L / 1000, lt.m_s, lt.h_s / 1000, ratio,
                            axles[AxleName.FRONT], axles[AxleName.REAR],
                            yaw_inertia_kg_m2=iz, roll_inertia_kg_m2=ix, steering=steering,
                            name=s)
        return _with_roll_damping(v)
    return ctx.memo(("handling_vehicle", s), build)


def _with_roll_damping(v: HandlingVehicle) -> HandlingVehicle:
    """Axles without dampers: DEFAULT_DAMPING_RATIO of the roll mode's critical damping
    (2·ζ·√(K·I_x), shared as the roll stiffnesses)."""
    k = v.front.roll_stiffness_N_m_per_rad + v.rear.roll_stiffness_N_m_per_rad
    crit = 2 * DEFAULT_DAMPING_RATIO * math.sqrt(k * v.roll_inertia)
    out = {}
    for name in ("front", "rear"):
        ax = getattr(v, name)
        if math.isnan(ax.roll_damping_N_m_s_per_rad):
            ax = replace(ax, roll_damping_N_m_s_per_rad=crit * ax.roll_stiffness_N_m_per_rad / k)
        out[name] = ax
    return replace(v, **out)


# -- the events -------------------------------------------------------------------------
def ramp_event(ctx, state) -> RampSteer:
    """The constant-speed ramp steer at [handling] speed_kmh."""
    s = ctx.problem.state(state)
    return ctx.memo(("ramp_event", s), lambda: ramp_steer(handling_vehicle(ctx, s),
                                                          _speed(ctx)))


def step_event(ctx, state) -> StepSteer:
    """The ISO 7401 step steer at [handling] speed_kmh (seed 001's Table 27 timing):
    [handling] step_steer_deg, or the steering-wheel angle whose steady state is
    STEP_AY (the standard's 4 m/s²), found by secant steps on the model itself from the
    ramp steer's slope at small a_y (the tyres' curvature makes it larger)."""
    s = ctx.problem.state(state)

    def build():
        v = handling_vehicle(ctx, s)
        U = _speed(ctx)
        rate = math.radians(ctx.input(paths.handling.step_rate_deg_per_s))

        def run(sw):
            return step_steer(v, U, sw, rate, start_s=STEP_START_S, duration_s=STEP_HOLD_S)
        if _given(ctx, paths.handling.step_steer_deg):
            return run(math.radians(ctx.input(paths.handling.step_steer_deg)))
        ramp = ramp_event(ctx, s).run
        k = int(np.argmax(ramp["ay"] >= 0.25 * STEP_AY)) or -1
        sw, out = [STEP_AY / ramp["ay"][k] * ramp["delta_sw"][k]], []
        for _ in range(STEP_SECANTS):
            out.append(run(sw[-1]))
            ay = [o.lateral_acceleration.steady for o in out]
            if abs(ay[-1] / STEP_AY - 1) < STEP_AY_TOL or len(out) == STEP_SECANTS:
                break
            sw.append(sw[-1] * STEP_AY / ay[-1] if len(out) == 1 else
                      sw[-1] + (STEP_AY - ay[-1]) * (sw[-1] - sw[-2]) / (ay[-1] - ay[-2]))
        return out[-1]
    return ctx.memo(("step_event", s), build)


def lane_event(ctx, state) -> LaneChange:
    """The ISO 3888-2 double lane change at [handling] lane_change_speed_kmh."""
    s = ctx.problem.state(state)

    def build():
        v = handling_vehicle(ctx, s)
        length = ctx.input(paths.vehicle.overall_length_mm) / 1000
        return lane_change(v, ctx.input(paths.handling.lane_change_speed_kmh) / 3.6,
                           ctx.input(paths.vehicle.overall_width_mm) / 1000, length,
                           (length - v.wheelbase_m) / 2)
    return ctx.memo(("lane_event", s), build)


def _steady(run, name, tail_s=0.5):
    return float(np.mean(run[name][run.t >= run.t[-1] - tail_s]))


def tb_factor_deg_s(step: StepSteer) -> float:
    """ISO 7401's TB: the yaw rate's peak response time times the steady sideslip
    (deg·s, its magnitude)."""
    return step.yaw_rate.peak_response_time_s * abs(math.degrees(_steady(step.run, "beta")))


def step_yaw_gain_per_s(step: StepSteer) -> float:
    """Steady yaw rate per rad of the front road wheels' steer from the steering."""
    return _steady(step.run, "r") / _steady(step.run, "steer_f")


# -- the quantities ----------------------------------------------------------------------
def _needs(axle, state):
    """The steady-state quantities' inputs, and the rack's (the steering lookup)."""
    return _needs_speed(axle, state) + [paths.vehicle.c_factor_mm_per_rev]


def _needs_lane(axle, state):
    return _needs(axle, state) + [paths.handling.lane_change_speed_kmh,
                                  paths.vehicle.overall_width_mm,
                                  paths.vehicle.overall_length_mm]


def _event(pattern, unit, description, fn, needs=_needs):
    register(Quantity(pattern, unit, description, lambda ctx, axle, state, z: fn(ctx, state),
                      target=False, needs=needs))


_TD = "the time-domain handling model on the corners' kinematics and compliance"
_event("handling.ramp.understeer_gradient_deg_per_g", "deg/g",
       f"constant-speed ramp steer ({_TD}): the front road-wheel steer from the steering "
       "beyond L·r/U against a_y, the linear term of a fit over 0.3-1.2 m/s² (the check of "
       "handling.understeer_gradient_deg_per_g)",
       lambda ctx, s: ramp_event(ctx, s).understeer_deg_per_g)
_event("handling.ramp.sideslip_gradient_deg_per_g", "deg/g",
       "the ramp steer's body sideslip at the CG against a_y (+ velocity left)",
       lambda ctx, s: math.degrees(ramp_event(ctx, s).sideslip_rad_per_m_s2) * G)
_event("handling.ramp.roll_gradient_deg_per_g", "deg/g",
       "the ramp steer's body roll to the ground against a_y",
       lambda ctx, s: math.degrees(ramp_event(ctx, s).roll_rad_per_m_s2) * G)
for _sig, _label in (("yaw", "yaw_rate"), ("lateral_acceleration", "lateral_acceleration"),
                     ("roll", "roll")):
    _event(f"handling.step.{_sig}_response_time_s", "s",
           f"ISO 7401 step steer ({_TD}): the {_sig.replace('_', ' ')} response reaching "
           "90 % of its steady state, from the steering's 50 %",
           lambda ctx, s, k=_label: getattr(step_event(ctx, s), k).response_time_s)
    _event(f"handling.step.{_sig}_peak_time_s", "s",
           f"the step steer's {_sig.replace('_', ' ')} peak, from the steering's 50 %",
           lambda ctx, s, k=_label: getattr(step_event(ctx, s), k).peak_response_time_s)
    _event(f"handling.step.{_sig}_overshoot_pct", "%",
           f"the step steer's {_sig.replace('_', ' ')} overshoot over its steady state",
           lambda ctx, s, k=_label: 100 * getattr(step_event(ctx, s), k).overshoot)
_event("handling.step.yaw_rate_gain_per_s", "1/s",
       "the step steer's steady yaw rate per rad of front road-wheel steer",
       lambda ctx, s: step_yaw_gain_per_s(step_event(ctx, s)))
_event("handling.step.tb_factor_deg_s", "deg s",
       "ISO 7401's TB factor: the yaw rate's peak time times the steady sideslip",
       lambda ctx, s: tb_factor_deg_s(step_event(ctx, s)))
_event("handling.lane_change.cones_hit", "-",
       f"ISO 3888-2 double lane change ({_TD}, the preview driver at "
       "[handling] lane_change_speed_kmh): the cones the body's plan touches",
       lambda ctx, s: float(lane_event(ctx, s).cones_hit), needs=_needs_lane)
_event("handling.lane_change.peak_yaw_rate_deg_per_s", "deg/s",
       "the lane change's largest yaw rate",
       lambda ctx, s: math.degrees(lane_event(ctx, s).peak_yaw_rate), needs=_needs_lane)
_event("handling.lane_change.peak_lateral_acceleration_g", "g",
       "the lane change's largest lateral acceleration",
       lambda ctx, s: lane_event(ctx, s).peak_lateral_acceleration / G, needs=_needs_lane)
