"""Straight-line stop in the time domain: longitudinal, heave/pitch and wheel-spin
dynamics with load transfer, anti-dive/anti-lift, Magic Formula tyres, hydraulic brakes
with a first-order lag and an optional slip-threshold ABS.

Model (one wheel model per axle carrying both wheels, straight line, symmetric):

- vehicle: m·dv/dt = -(F_x1 + F_x2) - ½ρ·CxS·v² - f·m·g·cos α - m·g·sin α;
- body heave z (up) and pitch θ (nose down, ISO 8855) on the axle ride rates k_i and
  dampers c_i (whole vehicle mass, the unsprung masses' own vertical motion neglected):
  suspension compressions δ1 = -z + a·θ, δ2 = -z - b·θ; the braking forces reach the
  body through the linkage with vertical components F_x1·tan θ1 (anti-dive) and
  -F_x2·tan θ2 (anti-lift, rear), so U1 = k1·δ1 + c1·δ1' + F_x1·tan θ1,
  U2 = k2·δ2 + c2·δ2' - F_x2·tan θ2, m·z'' = U1 + U2 and
  I_y·θ'' = (F_x1 + F_x2)·h - a·U1 + b·U2; normal loads F_zi = static_i + U_i. In the
  steady state U1 = (F_x1 + F_x2)·h/L: the load transfer of the closed forms, whatever
  the anti-dive (which changes how the body pitches, not the loads); the static
  loads are the weight's normal component m·g·cos α·(b, a)/L, the slope's moment
  entering through the tyre forces that hold it;
- wheels: 2·I_w·dω/dt = F_x·R - 2·T_b, the brake's T_b = T while the wheel turns and,
  once it has stopped, whatever holds it (up to T: Karnopp's stick-slip friction, so a
  locked wheel stays at ω = 0 and the brake never drives it backwards); tyre force from
  the transient slip of the contact point's deflection u, relaxation length and carcass
  damping (:mod:`.tyre_longitudinal`: no division by V, damped at standstill);
- brakes: the master-cylinder pressure command (reaction, linear build-up, hold, an
  optional further ramp) reaches the front callipers at ratio 1 and the rear at
  ``rear_ratio`` through first-order lags τ; torque per wheel T = K·p (Eq. 29 of seed
  001 or seed 000's CarSim coefficients 650/320 N·m/MPa) or from a torque table;
- ABS (optional, seed 000): per axle, reduce (dump, dp/dt = -p/τ_dump) above
  ``abs_slip_high``, hold between, increase (normal lag) below ``abs_slip_low``; off
  below ``ABS_MIN_SPEED``, where production ABS stops controlling (the wheels may then
  lock for the last metres). The slips are the wheels' (V - ω·R)/max(V, SLIP_FLOOR).

The right-hand side is written once (:func:`rhs_function`, CasADi SX) and integrated by a
fixed-step RK4 built as a CasADi Function and repeated with ``mapaccum``, so the whole
stop is one compiled call; the ABS modes are updated once per step from the slips at
its start, and a wheel whose rotation would reverse within a step is stopped. The stop
runs to rest: the step in which v crosses zero is cut to the length that ends at v = 0
(the event located to 1e-7 m/s), after which the vehicle and its wheels stay at rest.
No extrapolation: distance and time are the trace's last point.

SI units throughout (m, s, N, Pa, rad) unless a name says otherwise.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from functools import lru_cache

import casadi as ca
import numpy as np

from ..kinematics.compiled import compiled
from .brake_balance import G
from .brake_sizing import rear_pressure_ratio, wheel_torque_for_decel
from .tyre_longitudinal import (DRY, MagicFormula, deflection_rate, shape,
                                transient_slip)

# RK4 step: stable while the wheel-on-tyre mode (about 120-250 rad/s, damped by the
# relaxation and the carcass) stays well below 2.78/DT; the stick-slip brake adds no
# stiffness (a stopping wheel is held, not driven back)
DT = 2e-3               # s
SLIP_FLOOR = 1.0        # m/s: the wheel slip (ABS, locks) is taken over max(V, this)
LOCK_SLIP = 0.5         # a wheel with more slip than this is locked
ABS_MIN_SPEED = 2.5     # m/s: ABS control ends below this (9 km/h), as in production units
LOCK_MIN_SPEED = ABS_MIN_SPEED  # m/s: a wheel stopping below this is the stop's end
TABLE_POINTS = 12       # rows of a brake torque table
MIN_LAG = 2e-3          # s, floor of the hydraulic lag (an ideal step is not integrable)
N_STATE = 12            # s, v, z, z', θ, θ', ω1, ω2, u1, u2, p1, p2
STATE_NAMES = ("s", "v", "z", "zd", "pitch", "pitch_rate", "omega_f", "omega_r", "u_f",
               "u_r", "p_f", "p_r")


@dataclass(frozen=True)
class StopVehicle:
    """The vehicle of a stop: mass (kg), static front weight share, CG height (m),
    wheelbase (m), pitch inertia (kg m²), axle ride rates (N/m, both wheels, tyre in
    series) and dampers (N s/m, both wheels), anti-dive/anti-lift slopes tan θ of the
    side-view force lines (from the kinematics' anti_dive_pct / anti_lift_pct), rolling
    radius (m), wheel + brake rotating inertia per wheel (kg m²; seed 000's ABS example
    uses 1 kg m²), drag area CxS (m²), air density (kg/m³), rolling resistance f, grade
    (rad, + uphill)."""

    mass: float
    front_fraction: float
    cg_height: float
    wheelbase: float
    pitch_inertia: float
    ride_rate_front: float
    ride_rate_rear: float
    damping_front: float
    damping_rear: float
    anti_dive_slope: float = 0.0
    anti_lift_slope: float = 0.0
    wheel_radius: float = 0.3
    wheel_inertia: float = 1.0
    drag_area: float = 0.0
    air_density: float = 1.2
    rolling: float = 0.0
    grade: float = 0.0


@dataclass(frozen=True)
class BrakeHardware:
    """Torque per line pressure per wheel (N·m/Pa), the rear delivery/line pressure
    ratio (a proportioning valve; 1 = none) and the fluid lag (s). Or, instead of the
    coefficients, a torque table (seed 000's CarSim "torque as nonlinear function of
    pressure"): (pressures Pa, front torques N·m, rear torques N·m) per wheel, pressures
    rising, at most ``TABLE_POINTS`` rows, linear between and beyond the rows."""

    torque_per_pa_front: float = 650e-6       # seed 000 CarSim: 650 N·m/MPa
    torque_per_pa_rear: float = 320e-6        # 320 N·m/MPa
    rear_ratio: float = 1.0
    time_constant: float = 0.06               # seed 000 CarSim: 0.06 s
    torque_table: tuple[tuple[float, ...], tuple[float, ...], tuple[float, ...]] | None = None

    def table(self) -> np.ndarray:
        """(3, TABLE_POINTS): pressures and the two torques, the coefficients as a
        straight line when no table is given; short tables padded along their last
        segment (the same piecewise-linear function)."""
        if self.torque_table is None:
            p = np.array([0.0, 1e6])
            rows = np.vstack([p, self.torque_per_pa_front * p, self.torque_per_pa_rear * p])
        else:
            rows = np.array(self.torque_table, float)
            if rows.ndim != 2 or rows.shape[0] != 3 or not 2 <= rows.shape[1] <= TABLE_POINTS:
                raise ValueError(f"a torque table has 3 rows of 2 to {TABLE_POINTS} values")
            if np.any(np.diff(rows[0]) <= 0):
                raise ValueError("the torque table's pressures must rise")
        n = rows.shape[1]
        if n < TABLE_POINTS:
            step = rows[:, -1] - rows[:, -2]
            extra = rows[:, -1:] + step[:, None] * np.arange(1, TABLE_POINTS - n + 1)
            rows = np.hstack([rows, extra])
        return rows

    def torque(self, pressure, axle: str):
        """Torque per wheel (N·m) at a calliper pressure (Pa), numbers."""
        rows = self.table()
        p = np.asarray(pressure, float)
        t = rows[1 if axle == "front" else 2]
        return _pw_lin(p, rows[0], t)

    def pressure(self, torque, axle: str):
        """The calliper pressure (Pa) that gives ``torque`` (torques rising with p)."""
        rows = self.table()
        t = rows[1 if axle == "front" else 2]
        if np.any(np.diff(t) <= 0):
            raise ValueError("the torque table's torques must rise with the pressure")
        return _pw_lin(np.asarray(torque, float), t, rows[0])


def _pw_lin(x, xs, ys):
    """Piecewise linear through (xs, ys), extended linearly beyond both ends."""
    k = np.clip(np.searchsorted(xs, x) - 1, 0, len(xs) - 2)
    return ys[k] + (ys[k + 1] - ys[k]) * (x - xs[k]) / (xs[k + 1] - xs[k])


@dataclass(frozen=True)
class BrakeCommand:
    """Master-cylinder pressure command: 0 for ``reaction_time``, a linear build-up to
    ``pressure`` (Pa) over ``build_up_time``, held for ``hold_time``, then rising at
    ``rate`` (Pa/s; 0 = a plain stop). ABS thresholds are slips."""

    pressure: float
    reaction_time: float = 0.0
    build_up_time: float = 0.2
    hold_time: float = 0.0
    rate: float = 0.0
    abs: bool = False
    abs_slip_high: float = 0.25
    abs_slip_low: float = 0.14
    abs_dump_time: float = 0.03


def anti_slopes(anti_dive_pct, anti_lift_pct, share, cg_height, wheelbase):
    """tan θ of the front and rear side-view force lines from the anti-dive and
    (rear, braking) anti-lift percentages, which count them against the load transfer
    of each axle's braking share: AD = 100·β·(L/h)·tan θ1 (DESIGN.md's metrics)."""
    return (anti_dive_pct / 100 * cg_height / (wheelbase * max(share, 1e-6)),
            anti_lift_pct / 100 * cg_height / (wheelbase * max(1 - share, 1e-6)))


def rear_ratio_for_share(share, vehicle: StopVehicle, brakes: BrakeHardware):
    """Rear delivery ratio that makes the front share of the *tyre* braking force β in a
    steady stop: per wheel T = R·(F_axle/2) + I_w·a/R, so T1/T2 = (β·m + 2·I_w/R²) /
    ((1-β)·m + 2·I_w/R²) at any deceleration. Linear brakes only: a torque table sets
    the split itself."""
    if brakes.torque_table is not None:
        raise ValueError("a torque table sets the brake split itself")
    return float(rear_pressure_ratio(share, vehicle.mass, vehicle.wheel_radius,
                                     vehicle.wheel_inertia, brakes.torque_per_pa_front,
                                     brakes.torque_per_pa_rear))


def line_pressure_for_decel(decel_g, share, vehicle: StopVehicle, brakes: BrakeHardware):
    """Front line pressure (Pa) for a steady deceleration (g) by the tyres' braking
    force alone (no grade, no drag) with front force share β:
    T1 = R·β·m·j·g/2 + I_w·j·g/R per wheel."""
    return float(brakes.pressure(wheel_torque_for_decel(
        decel_g * G, share, vehicle.mass, vehicle.wheel_radius, vehicle.wheel_inertia),
        "front"))


# -- the equations ----------------------------------------------------------------------
_P_NAMES = ("m", "ff", "h", "L", "Iy", "k1", "k2", "c1", "c2", "tan1", "tan2", "R", "Iw",
            "cxs", "rho", "f", "grade", "mu", "B", "C", "E", "sigma", "tc", "ratio",
            "tau", "t_r", "t_b", "p1", "t_hold", "rate", "tau_dump") + tuple(
    f"{row}{i}" for row in ("tp", "t1_", "t2_") for i in range(TABLE_POINTS))


def params_vector(vehicle: StopVehicle, brakes: BrakeHardware, tyre: MagicFormula,
                  mu: float, cmd: BrakeCommand) -> np.ndarray:
    """The equations' parameter vector P (:data:`_P_NAMES`, the torque table last)."""
    v, b = vehicle, brakes
    vals = dict(m=v.mass, ff=v.front_fraction, h=v.cg_height, L=v.wheelbase,
                Iy=v.pitch_inertia, k1=v.ride_rate_front, k2=v.ride_rate_rear,
                c1=v.damping_front, c2=v.damping_rear, tan1=v.anti_dive_slope,
                tan2=v.anti_lift_slope, R=v.wheel_radius, Iw=v.wheel_inertia,
                cxs=v.drag_area, rho=v.air_density, f=v.rolling, grade=v.grade, mu=mu,
                B=tyre.B, C=tyre.C, E=tyre.E, sigma=tyre.relaxation_length_m,
                tc=tyre.carcass_damping_s,
                ratio=b.rear_ratio,
                tau=max(b.time_constant, MIN_LAG), t_r=cmd.reaction_time,
                t_b=cmd.build_up_time, p1=cmd.pressure, t_hold=cmd.hold_time,
                rate=cmd.rate, tau_dump=cmd.abs_dump_time)
    for row, values in zip(("tp", "t1_", "t2_"), b.table()):
        vals.update({f"{row}{i}": x for i, x in enumerate(values)})
    return np.array([vals[k] for k in _P_NAMES], float)


def _equations(t, x, mode, P):
    """dx/dt and the outputs (normal loads, tyre forces, slips, command)."""
    p = dict(zip(_P_NAMES, ca.vertsplit(P)))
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
    P = ca.SX.sym("P", len(_P_NAMES))
    xd, y = _equations(t, x, mode, P)
    return ca.Function("stop_rhs", [t, x, mode, P], [xd, y], ["t", "x", "mode", "P"],
                       ["xdot", "y"])


def _step(X, P, h):
    """One RK4 step of ``h`` with the ABS update: X = [x; mode; t; abs_on; high; low].
    A wheel whose rotation would reverse within the step stops (the brake holds it,
    :func:`_friction_torque`; a stop never turns a wheel backwards); a vehicle at rest
    stays there."""
    f = rhs_function()
    x, mode, t = X[:N_STATE], X[N_STATE:N_STATE + 2], X[N_STATE + 2]
    abs_on, high, low = X[N_STATE + 3], X[N_STATE + 4], X[N_STATE + 5]
    k1, y = f(t, x, mode, P)
    k2, _ = f(t + h / 2, x + h / 2 * k1, mode, P)
    k3, _ = f(t + h / 2, x + h / 2 * k2, mode, P)
    k4, _ = f(t + h, x + h * k3, mode, P)
    xn = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    for i in (6, 7):
        xn[i] = ca.fmax(xn[i], 0.0)
    xn = ca.if_else(x[1] > 0, xn, x)                  # at rest: held
    new_modes = []
    for i, slip in enumerate((y[4], y[5])):
        md = mode[i]
        nxt = ca.if_else(slip > high, 2.0, ca.if_else(slip < low, 0.0,
                                                      ca.if_else(md > 1.5, 1.0, md)))
        new_modes.append(ca.if_else(ca.logic_and(abs_on > 0.5, x[1] > ABS_MIN_SPEED),
                                    nxt, 0.0))
    return ca.vertcat(xn, *new_modes, t + h, abs_on, high, low), y


@lru_cache(maxsize=1)
def step_function() -> ca.Function:
    """One step of DT: (X, P) -> (X next, outputs at X)."""
    X = ca.SX.sym("X", N_STATE + 6)
    P = ca.SX.sym("P", len(_P_NAMES))
    return ca.Function("stop_step", [X, P], list(_step(X, P, DT)))


@lru_cache(maxsize=1)
def partial_step_function() -> ca.Function:
    """One step of a given length h <= DT (the last, to the stop): (X, P, h) -> X."""
    X = ca.SX.sym("X", N_STATE + 6)
    P = ca.SX.sym("P", len(_P_NAMES))
    h = ca.SX.sym("h")
    return ca.Function("stop_partial_step", [X, P, h], [_step(X, P, h)[0]])


CHUNK = 512             # steps per compiled call (the stop is checked between calls)


@lru_cache(maxsize=4)
def _integrator(n: int) -> ca.Function:
    """``n`` steps as one call, compiled to C once per machine (cached library; the
    CasADi virtual machine without a compiler)."""
    return compiled(step_function().mapaccum("stop_run", n))


@dataclass
class StopResult:
    """A simulated stop: traces over time and the events."""

    t: np.ndarray
    states: dict[str, np.ndarray]
    outputs: dict[str, np.ndarray]
    distance: float                  # m, to rest (nan when it did not stop)
    stop_time: float                 # s
    locks: dict[str, float] = field(default_factory=dict)   # axle -> first lock time (s)
    mass: float = 1.0                # kg, for the deceleration in g

    @property
    def speed(self):
        return self.states["v"]

    @property
    def decel_g(self) -> np.ndarray:
        """Deceleration from the tyres alone (g): (F_x1 + F_x2)/(m·g)."""
        return (self.outputs["fx_f"] + self.outputs["fx_r"]) / (self.mass * G)

    @property
    def pitch_deg(self) -> np.ndarray:
        return np.degrees(self.states["pitch"])

    @property
    def first_lock(self) -> str | None:
        """"front", "rear" (or None): the axle that locked first."""
        if not self.locks:
            return None
        return min(self.locks, key=self.locks.get)


def simulate_stop(vehicle: StopVehicle, brakes: BrakeHardware, cmd: BrakeCommand,
                  speed: float, mu: float, tyre: MagicFormula = DRY,
                  t_end: float | None = None, stop_at_lock: bool = False) -> StopResult:
    """Simulate a stop from ``speed`` (m/s) on friction ``mu`` to rest; ``t_end``
    defaults to a horizon long enough to stop at a third of the friction.
    ``stop_at_lock``: end the run once a wheel has locked."""
    if t_end is None:
        t_end = cmd.reaction_time + cmd.build_up_time + cmd.hold_time + \
            5 * brakes.time_constant + speed / (max(mu, 0.05) * G / 3) + 0.5
    P = params_vector(vehicle, brakes, tyre, mu, cmd)
    Pt = np.tile(P[:, None], (1, CHUNK))
    X = initial_state(vehicle, speed, cmd)
    xs, ys = [X[:, None]], []
    run = _integrator(CHUNK)
    for _ in range(int(math.ceil(t_end / (DT * CHUNK)))):    # chunks until it stops
        Xc, Yc = run(X, Pt)
        xs.append(Xc.full())
        ys.append(Yc.full())
        X = xs[-1][:, -1]
        if X[1] <= 0 or (stop_at_lock and ys[-1][4:6].max() > LOCK_SLIP):
            break
    Xs, Ys = np.hstack(xs), np.hstack(ys)        # Xs[:, k + 1] after step k, at Ys[:, k]
    at_rest = np.nonzero(Xs[1] <= 0)[0]
    if at_rest.size:                             # the stop: the last step cut to v = 0
        k = at_rest[0]
        Xs = np.hstack([Xs[:, :k], _to_rest(Xs[:, k - 1], P)[:, None]])
        Ys = np.hstack([Ys[:, :k], _outputs(Xs[:, -1], P)[:, None]])
    else:
        Xs = Xs[:, :-1]                          # the state at the start of each step
    return _result(Xs, Ys, vehicle, stopped=bool(at_rest.size))


def _to_rest(X0: np.ndarray, P: np.ndarray, tol: float = 1e-7) -> np.ndarray:
    """The state at v = 0 from the step's start X0 (v > 0; a full step of DT passes
    it): the step's length found by regula falsi on v(h) (smooth within a step), then
    v set to zero exactly."""
    step = partial_step_function()

    def v_after(h):
        return float(step(X0, P, h)[1])
    lo, v_lo, hi, v_hi = 0.0, float(X0[1]), DT, v_after(DT)
    h = DT * v_lo / (v_lo - v_hi)
    for _ in range(20):
        v = v_after(h)
        if abs(v) < tol:
            break
        lo, v_lo, hi, v_hi = (h, v, hi, v_hi) if v > 0 else (lo, v_lo, h, v)
        h = lo + (hi - lo) * v_lo / (v_lo - v_hi)        # regula falsi, bracketed
    X = np.array(step(X0, P, h)).ravel()
    X[1] = 0.0
    return X


def _outputs(X: np.ndarray, P: np.ndarray) -> np.ndarray:
    return np.array(rhs_function()(X[N_STATE + 2], X[:N_STATE], X[N_STATE:N_STATE + 2],
                                   P)[1]).ravel()


def initial_state(vehicle: StopVehicle, speed: float, cmd: BrakeCommand) -> np.ndarray:
    x0 = np.zeros(N_STATE + 6)
    x0[1] = speed
    x0[6] = x0[7] = speed / vehicle.wheel_radius
    x0[N_STATE + 3] = 1.0 if cmd.abs else 0.0
    x0[N_STATE + 4], x0[N_STATE + 5] = cmd.abs_slip_high, cmd.abs_slip_low
    return x0


def _result(Xs: np.ndarray, Ys: np.ndarray, vehicle: StopVehicle,
            stopped: bool) -> StopResult:
    states = {k: Xs[i] for i, k in enumerate(STATE_NAMES)}
    t = Xs[N_STATE + 2]
    outputs = {k: Ys[i] for i, k in enumerate(Y_NAMES)}
    distance = float(states["s"][-1]) if stopped else math.nan
    stop_time = float(t[-1]) if stopped else math.nan
    locks = {}
    for axle in ("front", "rear"):
        slip = outputs[f"slip_{axle[0]}"]
        hit = np.nonzero((slip > LOCK_SLIP) & (states["v"] > LOCK_MIN_SPEED))[0]
        if hit.size:
            locks[axle] = float(t[hit[0]])
    return StopResult(t, states, outputs, distance, stop_time, locks, mass=vehicle.mass)


@dataclass(frozen=True)
class LockTest:
    """Where the first wheel locks in a slowly rising pressure: the axle (None: none
    locked), and at the peak of its tyre force on the way to the lock: the deceleration
    (g) that force means at the design's force split (F_x,axle / (share·m·g) + sin α,
    the closed forms' measure), the deceleration actually reached (g, tyres and
    grade; the callipers
    split torque, and near its peak the locking wheel spends torque on spinning down, so
    the other axle's share rises) and the front line pressure (Pa)."""

    axle: str | None
    decel_g: float
    tyre_decel_g: float
    pressure: float
    result: StopResult | None = None


def lock_test(vehicle: StopVehicle, brakes: BrakeHardware, share: float, speed: float,
              mu: float, expected_decel_g: float, tyre: MagicFormula = DRY,
              start: float = 0.85, rate: float = 0.15) -> LockTest:
    """Ramp the pressure to ``start`` × the pressure of the expected lock deceleration
    (g, grade included) in 0.3 s, hold 0.4 s (the pitch settles), then raise it by
    ``rate`` × that pressure per second until a wheel locks. The expectation only paces
    the test: the lock is found, not assumed. ``brakes`` should realise ``share``
    (:func:`with_share`)."""
    expected_pressure = line_pressure_for_decel(
        expected_decel_g - math.sin(vehicle.grade), share, vehicle, brakes)
    cmd = BrakeCommand(pressure=start * expected_pressure, build_up_time=0.3,
                       hold_time=0.4, rate=rate * expected_pressure)
    t_end = 0.7 + (2.0 - start) / rate
    r = simulate_stop(vehicle, brakes, cmd, speed, mu, tyre, t_end=t_end,
                      stop_at_lock=True)
    axle = r.first_lock
    if axle is None:
        return LockTest(None, math.nan, math.nan, math.nan, r)
    k_lock = int(np.searchsorted(r.t, r.locks[axle]))
    fx = r.outputs[f"fx_{axle[0]}"][:k_lock + 1]
    k = int(np.argmax(fx))
    part = share if axle == "front" else 1 - share
    slope = math.sin(vehicle.grade)            # gravity's share of the deceleration
    return LockTest(axle, float(fx[k] / (part * vehicle.mass * G)) + slope,
                    float(r.decel_g[k]) + slope, float(r.states["p_f"][k]), r)


def with_share(vehicle: StopVehicle, brakes: BrakeHardware, share: float) -> BrakeHardware:
    """The hardware with the rear delivery ratio that realises front force share β."""
    return replace(brakes, rear_ratio=rear_ratio_for_share(share, vehicle, brakes))
