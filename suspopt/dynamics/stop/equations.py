"""The stop's equations: the state, the parameter vector and the right-hand side, once
(CasADi SX; the model in :mod:`suspopt.dynamics.stop`)."""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import casadi as ca
import numpy as np

from ..brake_balance import G
from ..tyre_longitudinal import MagicFormula, deflection_rate, shape, transient_slip
from ..vehicle import Vehicle
from .brakes import TABLE_POINTS, BrakeCommand, BrakeHardware

# RK4 step: stable while the wheel-on-tyre mode (about 120-250 rad/s, damped by the
# relaxation and the carcass) stays well below 2.78/DT; the stick-slip brake adds no
# stiffness (a stopping wheel is held, not driven back)
DT = 2e-3               # s
SLIP_FLOOR = 1.0        # m/s: the wheel slip (ABS, locks) is taken over max(V, this)
LOCK_SLIP = 0.5         # a wheel with more slip than this is locked
ABS_MIN_SPEED = 2.5     # m/s: ABS control ends below this (9 km/h), as in production units
LOCK_MIN_SPEED = ABS_MIN_SPEED  # m/s: a wheel stopping below this is the stop's end
MIN_LAG = 2e-3          # s, floor of the hydraulic lag (an ideal step is not integrable)
N_STATE = 12            # s, v, z, z', θ, θ', ω1, ω2, u1, u2, p1, p2
STATE_NAMES = ("s", "v", "z", "zd", "pitch", "pitch_rate", "omega_f", "omega_r", "u_f",
               "u_r", "p_f", "p_r")


@dataclass(frozen=True)
class StopConditions:
    """Where the stop happens: the grade (rad, + uphill), the air density (kg/m³) and
    the tyres' rolling resistance coefficient f."""

    grade: float = 0.0
    air_density: float = 1.2
    rolling: float = 0.0


# -- the equations ----------------------------------------------------------------------
P_NAMES = ("m", "ff", "h", "L", "Iy", "k1", "k2", "c1", "c2", "tan1", "tan2", "R", "Iw",
            "cxs", "rho", "f", "grade", "mu", "B", "C", "E", "sigma", "tc", "ratio",
            "tau", "t_r", "t_b", "p1", "t_hold", "rate", "tau_dump") + tuple(
    f"{row}{i}" for row in ("tp", "t1_", "t2_") for i in range(TABLE_POINTS))


def params_vector(vehicle: Vehicle, brakes: BrakeHardware, tyre: MagicFormula,
                  mu: float, cmd: BrakeCommand,
                  conditions: StopConditions = StopConditions()) -> np.ndarray:
    """The equations' parameter vector P (:data:`P_NAMES`, the torque table last): the
    axles' ride rates and dampers for both wheels (2 × the corner's: wheel and tyre
    in series), the anti slopes front (anti-dive) and rear (anti-lift)."""
    v, b, c = vehicle, brakes, conditions
    f, r = v.front, v.rear
    vals = dict(m=v.mass_kg, ff=v.front_fraction, h=v.cg_height_m, L=v.wheelbase_m,
                Iy=v.pitch_inertia_kg_m2, k1=2 * f.ride_rate_N_per_m,
                k2=2 * r.ride_rate_N_per_m, c1=2 * f.damping_N_s_per_m,
                c2=2 * r.damping_N_s_per_m, tan1=f.anti_slope, tan2=r.anti_slope,
                R=v.wheel_radius_m, Iw=v.wheel_inertia_kg_m2, cxs=v.drag_area_m2,
                rho=c.air_density, f=c.rolling, grade=c.grade, mu=mu,
                B=tyre.B, C=tyre.C, E=tyre.E, sigma=tyre.relaxation_length_m,
                tc=tyre.carcass_damping_s,
                ratio=b.rear_ratio,
                tau=max(b.time_constant, MIN_LAG), t_r=cmd.reaction_time,
                t_b=cmd.build_up_time, p1=cmd.pressure, t_hold=cmd.hold_time,
                rate=cmd.rate, tau_dump=cmd.abs_dump_time)
    for row, values in zip(("tp", "t1_", "t2_"), b.table()):
        vals.update({f"{row}{i}": x for i, x in enumerate(values)})
    return np.array([vals[k] for k in P_NAMES], float)


def _equations(t, x, mode, P):
    """dx/dt and the outputs (normal loads, tyre forces, slips, command)."""
    p = dict(zip(P_NAMES, ca.vertsplit(P)))
    s, v, z, zd, th, thd, w1, w2, u1, u2, p1, p2 = ca.vertsplit(x)
    m, h, L, R = p["m"], p["h"], p["L"], p["R"]
    a, b = (1 - p["ff"]) * L, p["ff"] * L
    cg, sg = ca.cos(p["grade"]), ca.sin(p["grade"])
    # suspension and loads
    d1, d2 = -z + a * th, -z - b * th
    d1d, d2d = -zd + a * thd, -zd - b * thd
    # the contact points' deflections: their rates and the transient slips
    vs1, vs2 = v - w1 * R, v - w2 * R
    u1d = deflection_rate(v, vs1, u1, p["sigma"], p["tc"])
    u2d = deflection_rate(v, vs2, u2, p["sigma"], p["tc"])
    kap1 = transient_slip(u1, u1d, p["sigma"], p["tc"])
    kap2 = transient_slip(u2, u2d, p["sigma"], p["tc"])
    g1 = p["mu"] * shape(kap1, p["B"], p["C"], p["E"])    # F_x / F_z
    g2 = p["mu"] * shape(kap2, p["B"], p["C"], p["E"])
    # the weight's normal component; the slope's moment comes in through the tyre
    # forces, which hold it (at rest on a grade F = -m·g·sin α gives the seed's
    # m·g·(b·cos α - h·sin α)/L)
    w0 = m * G / L
    s1 = w0 * b * cg + p["k1"] * d1 + p["c1"] * d1d     # static + spring
    s2 = w0 * a * cg + p["k2"] * d2 + p["c2"] * d2d
    # F_z1 = s1 + tan θ1·g1·F_z1 (the linkage carries part of the load): solved exactly,
    # the Magic Formula being linear in the load
    fz1 = ca.fmax(s1, 0) / (1 - p["tan1"] * g1)
    fz2 = ca.fmax(s2, 0) / (1 + p["tan2"] * g2)
    fx1, fx2 = g1 * fz1, g2 * fz2
    U1 = fz1 - w0 * b * cg
    U2 = fz2 - w0 * a * cg
    moving = ca.if_else(v > 0, 1.0, 0.0)
    resist = 0.5 * p["rho"] * p["cxs"] * v ** 2 / m + p["f"] * G * cg + G * sg
    vd = -(fx1 + fx2) / m - resist * moving
    zdd = (U1 + U2) / m
    thdd = ((fx1 + fx2) * h - a * U1 + b * U2) / p["Iy"]
    # brakes
    tt = t - p["t_r"]
    ramp = ca.if_else(p["t_b"] > 0, ca.fmin(ca.fmax(tt / ca.fmax(p["t_b"], 1e-9), 0), 1),
                      ca.if_else(tt >= 0, 1.0, 0.0))
    cmd = p["p1"] * ramp + p["rate"] * ca.fmax(tt - p["t_b"] - p["t_hold"], 0)
    m1, m2 = mode[0], mode[1]

    def pdot(target, pr, md):
        normal = (target - pr) / p["tau"]
        return ca.if_else(md < 0.5, normal, ca.if_else(md < 1.5, 0.0, -pr / p["tau_dump"]))

    p1d = pdot(cmd, p1, m1)
    p2d = pdot(p["ratio"] * cmd, p2, m2)
    tab = {r: ca.vertcat(*(p[f"{r}{i}"] for i in range(TABLE_POINTS)))
           for r in ("tp", "t1_", "t2_")}
    T1 = ca.pw_lin(ca.fmax(p1, 0), tab["tp"], tab["t1_"])
    T2 = ca.pw_lin(ca.fmax(p2, 0), tab["tp"], tab["t2_"])
    w1d = (fx1 * R - 2 * _friction_torque(w1, T1, fx1 * R / 2)) / (2 * p["Iw"])
    w2d = (fx2 * R - 2 * _friction_torque(w2, T2, fx2 * R / 2)) / (2 * p["Iw"])
    xd = ca.vertcat(v, vd, zd, zdd, thd, thdd, w1d, w2d, u1d, u2d, p1d, p2d)
    floor = ca.fmax(v, SLIP_FLOOR)
    y = ca.vertcat(fz1, fz2, fx1, fx2, vs1 / floor, vs2 / floor, cmd)
    return xd, y


def _friction_torque(omega, capacity, held):
    """The brake's torque on a wheel (N·m, + against forward rotation): Coulomb
    friction of ``capacity`` against a forward rotation; a wheel at rest (or, inside a
    Runge-Kutta stage, past it) is held by whatever torque keeps it there (``held``, the
    tyre's), up to the capacity (Karnopp's stick-slip model; a stop never turns a wheel
    backwards)."""
    return ca.if_else(omega > 0, capacity, ca.fmin(ca.fmax(held, -capacity), capacity))


Y_NAMES = ("fz_f", "fz_r", "fx_f", "fx_r", "slip_f", "slip_r", "p_cmd")


@lru_cache(maxsize=1)
def rhs_function() -> ca.Function:
    """rhs(t, x, mode, P) -> (dx/dt, outputs): the equations, once."""
    t, x, mode = ca.SX.sym("t"), ca.SX.sym("x", N_STATE), ca.SX.sym("mode", 2)
    P = ca.SX.sym("P", len(P_NAMES))
    xd, y = _equations(t, x, mode, P)
    return ca.Function("stop_rhs", [t, x, mode, P], [xd, y], ["t", "x", "mode", "P"],
                       ["xdot", "y"])
