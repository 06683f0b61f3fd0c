"""Handling quantities (DESIGN.md, "Handling"): roll steer and the steady-state cornering
of the linear two-axle model (:mod:`suspopt.dynamics.handling`).

The NLP's values are the condensed relations on the kinematics (roll steer and roll
camber at the station's pose, exact derivatives), the body's and each axle's suspension
roll and lateral load transfer of :func:`suspopt.dynamics.roll.roll_with_tyres` (on the
roll and tyre stiffnesses of :mod:`.ride`, the roll centres, camber gains and the
contact's rise of the kinematics), and the K&C compliances of :mod:`.kc`. The roll steer is
verified by the central difference of the re-solved kinematics' road-wheel angles at
±0.5 deg of body roll; the cornering quantities by the constant-speed ramp steer of
:mod:`suspopt.dynamics.steady_state` on the roll ramp of both axles' kinematics.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from ...axles import AXLES, AxleName
from ...dynamics import handling as hd
from ...dynamics.roll import AxleRoll, roll_with_tyres
from ...dynamics.springs import G
from ...dynamics.steady_state import SteadyTyre, SteadyWheel, ramp_steer
from ...dynamics.tyre_lateral import cornering_stiffness_N_per_rad
from ...errors import KinematicsError
from ...kinematics.metrics import (contact_point, roll_rotation, roll_travel, total_dz,
                                   wheel_angles)
from ...kinematics.primitives import unit
from ...kinematics.templates import Corner
from ..paths import paths
from ..quantities import QUANTITIES, Quantity, register
from ..stations import StationFunction
from . import kc as _kc  # noqa: F401  (the K&C quantities this module reads)
from .ride import _corner_mass, ramp, tyre_roll_stiffness
from .ride import roll_stiffness as ride_roll_stiffness

ROLL_STEP_DEG = 0.5                      # the roll-steer verification's central difference
RAMP_STEER_G = np.round(np.arange(0.0, 0.401, 0.025), 3)   # the ramp steer's a_y
FIT_G = (0.05, 0.4)                      # its fitted range
#: the ramp steer is a fuller model (Magic Formula curvature, nonlinear roll kinematics,
#: load transfer at finite a_y): predicted and verified agree within this
HANDLING_MODEL_TOL = 0.01
KC_KEYS = ("lateral_toe_deg_per_kN", "lateral_camber_deg_per_kN",
           "aligning_toe_deg_per_kN_m", "aligning_camber_deg_per_kN_m")


def _roll_steer_build(model):
    """d(road-wheel angle, + left)/d(body roll, + left side up) at the station, rad/rad:
    the body's rotation of the wheel plus the roll travel −s·t/2·tan φ through the pose
    (on a coupled axle the other wheel moving opposite, as the roll camber)."""
    o = model.options
    q, z, phi, w = ca.SX.sym("q", 6), ca.SX.sym("z"), ca.SX.sym("phi"), ca.SX.sym("w")
    p, a = ca.SX.sym("p", len(model.layout)), ca.SX.sym("a", 0)
    P, V = model.layout.unpack(p)
    C = Corner(o.type, P, q, 0.0, o.side_sign, o.spring_lower_body, w)
    res = C.closure(z)
    Jq = ca.jacobian(res, q)
    q_roll = -ca.solve(Jq, ca.jacobian(res, z))
    if o.type.coupled:                   # dw = -2 dz
        q_roll = q_roll + 2 * ca.solve(Jq, ca.jacobian(res, w))
    spin = roll_rotation(phi) @ (C.R @ unit(P["spindle"] - P["wheel_center"]))
    yaw = -o.side_sign * wheel_angles(spin, o.side_sign)[1]
    dz_dphi = ca.jacobian(roll_travel(phi, P, V["loaded_radius_mm"], o.side_sign), phi)
    body = ca.jacobian(yaw, phi)         # the wheel turned with the body, travel apart
    eps = body + ca.jacobian(yaw, q) @ q_roll * dz_dphi
    out = ca.substitute(ca.vertcat(eps, body), ca.vertcat(phi, w), ca.DM.zeros(2))
    return ca.Function("roll_steer", [q, z, p, a], [out], {"cse": True})


_ROLL_STEER = StationFunction("roll_steer", 2, _roll_steer_build)


def roll_steer(ctx, axle, state, z=0.0):
    """The axle's roll steer, deg/deg (the corner's and its mirror's mean: the same)."""
    return ctx.station(axle, _ROLL_STEER, z, state, [])[0]


def _roll_steer_parts(ctx, axle, state):
    """(through the suspension's travel, with the body's rotation) of the roll steer."""
    out = ctx.station(axle, _ROLL_STEER, 0.0, state, [])
    return out[0] - out[1], out[1]


def roll_steer_by_difference(ctx, axle, state, z=0.0):
    """Central difference of the mean road-wheel angle of the re-solved corner and its
    mirror at ±ROLL_STEP_DEG of roll (the mirror at φ is the corner at −φ, yaw negated)."""
    s = ctx.solver(axle, state)
    yaw = s.metrics(s.solve(z, roll_deg=np.array([ROLL_STEP_DEG, -ROLL_STEP_DEG])))[
        "road_wheel_angle_deg"].to_numpy()
    mean = {+1: (yaw[0] - yaw[1]) / 2, -1: (yaw[1] - yaw[0]) / 2}
    return float((mean[+1] - mean[-1]) / (2 * ROLL_STEP_DEG))


# -- the condensed cornering --------------------------------------------------------------
def _tyre(axle):
    return paths.axle(axle).tyre


def _kc_value(ctx, axle, state, key, verify=False):
    q = QUANTITIES["{axle}.kc." + key]
    return (q.verify if verify else q.fn)(ctx, axle, state, 0.0)


def _left_corner(ctx, axle, state):
    """The axle's corner solver; the handling models take left corners, a right-hand
    file leaves them undefined (a reason, not a traceback)."""
    s = ctx.solver(axle, state)
    if s.hp.suspension.side != "left":
        raise KinematicsError(f"the handling models take the corner files as left corners; "
                              f"the {axle} file is a right one")
    return s


def _static_tyre_load(ctx, axle, state):
    s = ctx.problem.state(state)
    share = ctx.input(paths.load_state(s).front_fraction)
    share = share if axle == AxleName.FRONT else 1 - share
    return ctx.input(paths.load_state(s).mass_kg) * G * share / 2


def _contact_rise_build(model):
    """(dz_cp/dz, d²z_cp/dz² in 1/mm) of the contact point's height in the body frame
    against the wheel-centre travel at the station, exact (the pose's first and second
    sensitivities): a cambering wheel lifts its contact."""
    q, z = ca.SX.sym("q", 6), ca.SX.sym("z")
    p, a = ca.SX.sym("p", len(model.layout)), ca.SX.sym("a", 0)
    o = model.options
    P, V = model.layout.unpack(p)
    C = Corner(o.type, P, q, 0.0, o.side_sign, o.spring_lower_body, 0.0)
    qz, qzz = ca.SX.sym("qz", 6), ca.SX.sym("qzz", 6)
    res = C.closure(z)
    Jq = ca.jacobian(res, q)
    r_z = Jq @ qz + ca.jacobian(res, z)                  # = 0 along the travel
    qz_sol = -ca.solve(Jq, ca.jacobian(res, z))
    qzz_sol = -ca.solve(Jq, ca.substitute(total_dz(r_z, q, z, qz, ca.DM.zeros(6)), qz,
                                          qz_sol))
    spin = C.R @ unit(P["spindle"] - P["wheel_center"])
    height = contact_point(C.knuckle(P["wheel_center"]), spin, V["loaded_radius_mm"])[2]
    rise = total_dz(height, q, z, qz, qzz)
    curvature = total_dz(rise, q, z, qz, qzz)
    out = ca.substitute(ca.substitute(ca.vertcat(rise, curvature), qzz, qzz_sol), qz, qz_sol)
    return ca.Function("contact_rise", [q, z, p, a], [out], {"cse": True})


_CONTACT_RISE = StationFunction("contact_rise", 2, _contact_rise_build)


def roll_per_g(ctx, state):
    """(body roll to the ground, {axle: suspension roll}, {axle: load transfer}) per g,
    deg/g and N/g: :func:`~suspopt.dynamics.roll.roll_with_tyres` on the kinematics
    (roll centre, camber gain, the contact's rise) at the load state."""
    def build():
        s = ctx.problem.state(state)
        axles = {}
        for a in AXLES:
            rise = ctx.station(a, _CONTACT_RISE, 0.0, state, [])
            axles[a] = AxleRoll(
                ride_roll_stiffness(ctx, a, state), tyre_roll_stiffness(ctx, a),
                2 * _corner_mass(ctx, a, state), ctx.input(paths.axle(a).unsprung_mass_kg),
                2 * ctx.metric(a, "half_track_mm", 0.0, state),
                ctx.metric(a, "rc_height_mm", 0.0, state),
                ctx.input(paths.axle(a).loaded_radius_mm),
                ctx.metric(a, "camber_gain_deg_per_mm", 0.0, state), rise[0], rise[1])
        return roll_with_tyres(ctx.input(paths.load_state(s).mass_kg),
                               ctx.input(paths.load_state(s).cg_height_mm), axles)
    return ctx.memo(("roll_with_tyres", state), build)


def _terms(ctx, state):
    """Every axle's part of the bicycle model at the load state: weight W, axle
    cornering stiffness C (N/rad), roll steer ε, camber thrust τ (N/g, roll camber,
    compliance camber and the static toe under the load transfer), compliance steer c
    (rad/g); and the body's roll φ′ (deg/g, :func:`roll_per_g`)."""
    phi, phi_s, transfer = roll_per_g(ctx, state)
    out = {"roll_deg_per_g": phi}
    loads = _axle_forces(ctx, state)
    for a in AXLES:
        t = _tyre(a)
        f0 = _static_tyre_load(ctx, a, "")
        fz = _static_tyre_load(ctx, a, state)
        lam = ctx.input(t.load_sensitivity_per_kN)
        c0 = ctx.input(t.cornering_stiffness_N_per_deg)
        c_tyre = cornering_stiffness_N_per_rad(c0, fz, f0, lam)
        kc = {k: _kc_value(ctx, a, state, k) if _bushed(ctx, a) else 0.0 for k in KC_KEYS}
        tp = ctx.input(t.pneumatic_trail_mm)
        w = loads[a]
        # the travel's steer and camber follow the suspension's roll, the body's
        # rotation and the tyres' tilt the whole roll (module docstring of .handling)
        eps_travel, eps_body = _roll_steer_parts(ctx, a, state)
        camber = (ctx.metric(a, "roll_camber_coeff", 0.0, state) + 1) * phi_s[a] - phi
        thrust = hd.axle_camber_thrust_N_per_g(
            ctx.input(t.camber_stiffness_N_per_deg), camber, 1.0, w,
            kc["lateral_camber_deg_per_kN"], kc["aligning_camber_deg_per_kN_m"], tp)
        # static toe-in τ0 under the transfer Δ: C(F0+Δ)·τ0 − C(F0−Δ)·τ0 per g
        toe = ctx.metric(a, "toe_deg", 0.0, state) * hd.DEG
        dC_dF = c0 / hd.DEG / f0 * (1 - lam * (2 * fz - f0) / 1000)   # dC/dF_z at fz
        thrust = thrust + 2 * toe * dC_dF * transfer[a]
        roll_steer_per_g = (eps_travel * phi_s[a] + eps_body * phi) * hd.DEG     # rad/g
        out[a] = dict(W=w, C=2 * c_tyre, tau=thrust, s=roll_steer_per_g + (
            hd.axle_compliance_steer_rad_per_g(
                w, kc["lateral_toe_deg_per_kN"], kc["aligning_toe_deg_per_kN_m"], tp)))
    return out


def _axle_forces(ctx, state):
    """Each axle's lateral force per g, N: the yaw balance with the aligning moments
    −t_p·F_y, F_f·(a − t_f) = F_r·(b + t_r) (:func:`~suspopt.dynamics.handling.
    axle_lateral_forces_N_per_g`)."""
    s = ctx.problem.state(state)
    ff = ctx.input(paths.load_state(s).front_fraction)
    L = ctx.input(paths.vehicle.wheelbase_mm)
    f, r = hd.axle_lateral_forces_N_per_g(
        ctx.input(paths.load_state(s).mass_kg), L * (1 - ff), L * ff,
        *(ctx.input(_tyre(a).pneumatic_trail_mm) for a in AXLES))
    return dict(zip(AXLES, (f, r)))


def _bushed(ctx, axle):
    hps = getattr(ctx, "hardpoints", None)
    hp = hps[axle] if hps else ctx.problem.axles[axle].hardpoints
    return bool(hp.bushings)


def understeer_rad_per_g(ctx, state):
    t = _terms(ctx, state)
    f, r = t[AxleName.FRONT], t[AxleName.REAR]
    return hd.understeer_gradient_rad_per_g(f["W"], r["W"], f["C"], r["C"], f["tau"],
                                            r["tau"], f["s"], r["s"])


def _speed(ctx):
    return ctx.input(paths.handling.speed_kmh) / 3.6


def _wheelbase(ctx):
    return ctx.input(paths.vehicle.wheelbase_mm) / 1000


def sideslip_rad_per_g(ctx, state):
    t = _terms(ctx, state)
    r = t[AxleName.REAR]
    s = ctx.problem.state(state)
    b = _wheelbase(ctx) * ctx.input(paths.load_state(s).front_fraction)
    return hd.sideslip_gradient_rad_per_g(_speed(ctx), b, r["W"], r["C"], r["tau"], r["s"])


# -- the verification: the ramp steer ----------------------------------------------------
def _corner_angles(ctx, axle, state, travel, roll_deg):
    """Road-wheel angle (rad, + left) and camber to the ground (deg) of the corner and
    its mirror at the ramp's wheel travels and body roll (the re-solved kinematics)."""
    s = ctx.solver(axle, state)
    out = {}
    for side, sign in (("left", 1.0), ("right", -1.0)):
        f = sign * np.asarray(roll_deg, float)     # the mirror at φ: the corner at −φ
        rt = s.solve(np.zeros_like(f), roll_deg=f).wheel_travel_mm
        m = s.metrics(s.solve(travel[axle, side] - rt, roll_deg=f))
        out[side] = (sign * np.radians(m["road_wheel_angle_deg"].to_numpy()),
                     m["camber_deg"].to_numpy())
    return out


def ramp_steer_result(ctx, state):
    s = ctx.problem.state(state)

    def build():
        rr = ramp(ctx, s, RAMP_STEER_G)
        ff = ctx.input(paths.load_state(s).front_fraction)
        L = _wheelbase(ctx)
        wheels = []
        for a in AXLES:
            _left_corner(ctx, a, s)
            t = _tyre(a)
            tyre = SteadyTyre(ctx.input(t.cornering_stiffness_N_per_deg),
                              _static_tyre_load(ctx, a, ""),
                              ctx.input(t.load_sensitivity_per_kN),
                              ctx.input(t.camber_stiffness_N_per_deg),
                              ctx.input(t.pneumatic_trail_mm), ctx.input(t.peak_mu),
                              ctx.input(t.shape_factor))
            kc = {k: _kc_value(ctx, a, s, k, verify=True) if _bushed(ctx, a) else 0.0
                  for k in KC_KEYS}
            angles = _corner_angles(ctx, a, s, rr.travel_mm, rr.roll_deg)
            x = L * (1 - ff) if a == AxleName.FRONT else -L * ff
            half = ctx.solver(a, s).design()["half_track_mm"] / 1000
            for side, sign in (("left", 1.0), ("right", -1.0)):
                wheels.append(SteadyWheel(a, sign, x, sign * half, tyre, kc,
                                          rr.fz_N[a, side], *angles[side]))
        return ramp_steer(wheels, ctx.input(paths.load_state(s).mass_kg), _speed(ctx), L,
                          RAMP_STEER_G)
    return ctx.memo(("ramp_steer", s), build)


def _needs(axle, state):
    keys = ("tyre_rate_N_per_mm", "unsprung_mass_kg", "spring_rate_N_per_mm",
            "loaded_radius_mm")
    return [paths.axle(a)[k] for a in AXLES for k in keys] + [
        _tyre(a).cornering_stiffness_N_per_deg for a in AXLES] + [
        paths.load_state(state).mass_kg, paths.vehicle.wheelbase_mm]


def _needs_speed(axle, state):
    return _needs(axle, state) + [paths.handling.speed_kmh]


def _deg(f):
    return f / hd.DEG


register(Quantity(
    "{axle}.roll_steer_deg_per_deg", "deg/deg",
    "the axle's steer (mean road-wheel angle, + left) per degree of body roll (+ left "
    "side up) at zero roll, the exact derivative of the kinematics; verified by the "
    "central difference of the re-solved road-wheel angles at ±0.5 deg of roll",
    roll_steer, over_travel=True, verify=roll_steer_by_difference))
register(Quantity(
    "handling.understeer_gradient_deg_per_g", "deg/g",
    "K = (W_f − τ_f)/C_f − (W_r − τ_r)/C_r + (ε_r − ε_f)·φ′ + (c_r − c_f) at a_y → 0 "
    "(W the axle forces per g, the aligning moments in the yaw balance; camber thrust τ "
    "from roll camber, camber compliance and static toe under the load transfer; roll "
    "steer on each axle's suspension roll and the body's roll of the roll model with "
    "the tyres under the whole transfer; compliance steer c from the K&C "
    "quantities); verified by the "
    "constant-speed ramp steer's steady states (Magic Formula tyres, roll-ramp loads, "
    "kinematics at the roll), the linear term of an odd fit over 0.05-0.4 g",
    lambda ctx, axle, state, z: _deg(understeer_rad_per_g(ctx, state)),
    verify=lambda ctx, axle, state, z: _deg(
        ramp_steer_result(ctx, state).understeer_rad_per_g(FIT_G)),
    needs=_needs, model_rel_tol=HANDLING_MODEL_TOL))
register(Quantity(
    "handling.yaw_rate_gain_per_s", "1/s",
    "steady yaw rate per rad of front road-wheel steer at [handling] speed_kmh: "
    "U/(L + K·U²/g); verified by the ramp steer (r = a_y·g/U against the steer)",
    lambda ctx, axle, state, z: hd.yaw_rate_gain_per_s(
        _speed(ctx), _wheelbase(ctx), understeer_rad_per_g(ctx, state)),
    verify=lambda ctx, axle, state, z: ramp_steer_result(ctx, state).yaw_rate_gain_per_s(
        FIT_G), needs=_needs_speed, model_rel_tol=HANDLING_MODEL_TOL))
register(Quantity(
    "handling.characteristic_speed_kmh", "km/h",
    "√(g·L/|K|): the characteristic speed (understeer) or the critical speed "
    "(oversteer); verified by the ramp steer's gradient",
    lambda ctx, axle, state, z: 3.6 * hd.characteristic_speed_m_per_s(
        _wheelbase(ctx), understeer_rad_per_g(ctx, state)),
    verify=lambda ctx, axle, state, z: 3.6 * hd.characteristic_speed_m_per_s(
        _wheelbase(ctx), ramp_steer_result(ctx, state).understeer_rad_per_g(FIT_G)),
    needs=_needs, model_rel_tol=HANDLING_MODEL_TOL))
register(Quantity(
    "handling.sideslip_gradient_deg_per_g", "deg/g",
    "body sideslip at the CG per g at [handling] speed_kmh (+ velocity left of the "
    "heading): b·g/U² − (W_r − τ_r)/C_r + the rear axle's own steer; verified by the "
    "ramp steer's solved sideslip",
    lambda ctx, axle, state, z: _deg(sideslip_rad_per_g(ctx, state)),
    verify=lambda ctx, axle, state, z: _deg(
        ramp_steer_result(ctx, state).sideslip_rad_per_g(FIT_G)),
    needs=_needs_speed, model_rel_tol=HANDLING_MODEL_TOL))
