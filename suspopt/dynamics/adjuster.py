"""The electromechanical ride-height adjuster (seed 000, "Height Adjustment Suspension
control"): a DC motor drives, through a belt/gear reduction, a power screw that raises
the spring's lower seat against the spring force.

:func:`closed_form` is the condensed model the NLP uses (floats or CasADi symbols):
the axial load held at its start value, the screw's efficiencies and torques from the
friction angle, the reflected torque, the steady lift speed from the motor's
torque–speed line, and the exact start-up corrections of the linear state space
(:func:`suspopt.dynamics.motor.start_up`) ⇒ lift time, currents, power, energy.

:func:`simulate` is the verification, a fuller model integrated in time (CVODES): what
the closed form leaves out, i.e. the load varying over the lift (given at
:func:`load_nodes_mm`, from the corner's kinematics in the quantity set), the screw
torque from the thread force balance at each instant for the direction of motion (raise
or lower; the reduction's efficiency on the side the power flows), and the supply's
current limit. With a constant load and no limit it reduces to the closed form's state
space, which the tests check against the analytic first-order solution.

Parameters are a mapping with the keys of :data:`PARAMETERS` (units in the names); the
screw ``kind`` is ``"trapezoidal"`` or ``"ball"``. Assumptions of both: a quasi-static
lift of a standing car (the wheel stays on the ground, the body rises); the mass lifted
is the start load's mass (``load_N / g``) moving with the seat (its kinetic energy is
a few hundredths of a joule); a constant reduction efficiency.
"""

from __future__ import annotations

import math
from functools import lru_cache

import casadi as ca
import numpy as np

from . import motor as dc
from . import screw as sc
from .springs import G

#: every parameter the model reads, with its unit
PARAMETERS = {
    "load_N": "N", "lift_mm": "mm", "supply_voltage_V": "V",
    "diameter_mm": "mm", "pitch_mm": "mm", "starts": "-", "friction": "-",
    "wall_mm": "mm", "ball_diameter_mm": "mm", "collar_friction": "-",
    "collar_diameter_mm": "mm", "reduction": "-", "reduction_efficiency": "-",
    "screw_inertia_kg_cm2": "kg cm2", "damper_tube_diameter_mm": "mm",
    "k_t_N_m_per_A": "N m/A", "k_e_V_s_per_rad": "V s/rad", "resistance_ohm": "ohm",
    "inductance_mH": "mH", "inertia_kg_cm2": "kg cm2", "no_load_current_A": "A",
    "rated_current_A": "A", "rated_power_W": "W",
}
KINDS = ("trapezoidal", "ball")


def screw_geometry(kind: str, p):
    """(mean diameter mm, minor diameter mm, thread half-angle deg, lead mm)."""
    lead = sc.lead_mm(p["pitch_mm"], p["starts"])
    if kind == "trapezoidal":
        return (sc.trapezoidal_mean_diameter_mm(p["diameter_mm"], p["pitch_mm"]),
                sc.trapezoidal_minor_diameter_mm(p["diameter_mm"], p["pitch_mm"]),
                sc.TRAPEZOIDAL_HALF_ANGLE_DEG, lead)
    if kind == "ball":          # rolling contact: the ball circle, no thread wedge
        return (p["diameter_mm"], sc.ball_minor_diameter_mm(p["diameter_mm"],
                                                            p["ball_diameter_mm"]), 0.0, lead)
    raise ValueError(f"unknown screw kind {kind!r}")


def _si_motor(p):
    return (p["k_t_N_m_per_A"], p["k_e_V_s_per_rad"], p["resistance_ohm"],
            1e-3 * p["inductance_mH"])


def inertia_kg_m2(p, lead_mm_):
    """Equivalent inertia at the motor: rotor + the screw side over τ² + the lifted mass
    (``load/g``) at the screw's radius of gyration ``l/(2π)`` over τ², kg·m²."""
    tau = p["reduction"]
    lifted = p["load_N"] / G * (1e-3 * lead_mm_ / (2 * math.pi)) ** 2
    return 1e-4 * p["inertia_kg_cm2"] + (1e-4 * p["screw_inertia_kg_cm2"] + lifted) / tau ** 2


def closed_form(kind: str, p) -> dict:
    """The condensed adjuster model: a dict of named outputs (see the keys)."""
    dm, dmin, alpha, lead = screw_geometry(kind, p)
    lam = sc.lead_angle(lead, dm)
    phi = sc.friction_angle(p["friction"], alpha, lam)
    eta_s = sc.efficiency_raise(lam, phi)
    collar = sc.collar_torque_N_m(p["load_N"], p["collar_friction"], p["collar_diameter_mm"])
    t_screw = sc.torque_raise_N_m(p["load_N"], dm, lam, phi) + collar
    eta_screw = p["load_N"] * 1e-3 * lead / (2 * math.pi * t_screw)    # with the collar
    tau, eta_tr = p["reduction"], p["reduction_efficiency"]
    k_t, k_e, r, ind = _si_motor(p)
    t_motor = t_screw / (tau * eta_tr) + k_t * p["no_load_current_A"]
    j_eq = inertia_kg_m2(p, lead)
    su = dc.start_up(p["supply_voltage_V"], t_motor, k_t, k_e, r, ind, j_eq)
    w = su["speed_rad_s"]
    speed = w * lead / (2 * math.pi * tau)                              # mm/s
    lift = p["lift_mm"]
    running = su["hold_s"] + su["lag_s"] + lift / speed
    time = ca.if_else(w > 0, running, 1e9)            # stalled: never gets there
    charge = (su["hold_charge_C"] + su["current_A"] * (time - su["hold_s"])
              + su["extra_charge_C"])
    energy = p["supply_voltage_V"] * charge
    eta_tot = eta_screw * eta_tr
    return {
        "load_N": p["load_N"], "mean_diameter_mm": dm, "minor_diameter_mm": dmin,
        "lead_mm": lead,
        "bore_mm": dmin - 2 * p["wall_mm"],
        "bore_clearance_mm": dmin - 2 * p["wall_mm"] - p["damper_tube_diameter_mm"],
        "lead_angle_deg": lam * 180 / math.pi, "friction_angle_deg": phi * 180 / math.pi,
        "self_locking_margin_deg": (phi - lam) * 180 / math.pi,
        "efficiency_raise": eta_s, "efficiency_back": sc.efficiency_lower(lam, phi),
        "efficiency_screw": eta_screw, "efficiency_total": eta_tot,
        "screw_torque_N_m": t_screw,
        "lowering_torque_N_m": sc.torque_lower_N_m(p["load_N"], dm, lam, phi) + collar,
        "motor_torque_N_m": t_motor, "running_current_A": su["current_A"],
        "motor_speed_rpm": w * 30 / math.pi, "lift_speed_mm_per_s": speed,
        "lift_time_s": time, "peak_current_A": su["peak_current_A"],
        "mean_current_A": charge / time, "mean_power_W": energy / time, "energy_J": energy,
        "required_power_W": required_power_W(p["load_N"], eta_tot, lift, time),
        "rated_current_ratio": su["current_A"] / p["rated_current_A"],
        "reduction_ratio": tau, "inertia_kg_m2": j_eq,
    }


def required_power_W(load_N, efficiency_total, lift_mm, time_s):
    """Seed 000: ``P_req,EM = F_n / η_tot · s / t`` (the motor's mechanical power), W."""
    return load_N / efficiency_total * 1e-3 * lift_mm / time_s


# -- the verification: the fuller lift in time --------------------------------------------
#: Chebyshev–Lobatto points over the lift at which the verification takes the load
LOAD_NODES = 9
#: the lift simulation's parameters (``coef`` the load's Chebyshev coefficients)
_SIM_PARAMS = ("V", "I_lim", "k_t", "k_e", "R", "L", "J", "gear", "moving", "T",
               "d_m", "lead", "alpha", "mu", "collar", "tau", "eta_tr", "T_0", "dir", "s_0",
               "lift")
_I = {k: j for j, k in enumerate(_SIM_PARAMS)}
NO_LIMIT_A = 1e12                   # "no current limit" (a finite stand-in for the ODE)


def load_nodes_mm(lift_mm, n: int = LOAD_NODES) -> np.ndarray:
    """Seat positions over the lift (0 … lift, ends included) where the load is given."""
    return 0.5 * lift_mm * (1.0 - np.cos(np.pi * np.arange(n) / (n - 1)))


def load_coefficients(lift_mm, forces_N) -> np.ndarray:
    """The Chebyshev interpolant (on ``u = 2s/lift − 1``) through the load at
    :func:`load_nodes_mm`; a constant load when ``forces_N`` is a number."""
    forces = np.broadcast_to(np.asarray(forces_N, float), (LOAD_NODES,))
    u = 2.0 * load_nodes_mm(lift_mm) / lift_mm - 1.0
    return np.polynomial.chebyshev.chebfit(u, forces, LOAD_NODES - 1)


def _cheb(u, coef):
    t0, t1, out = 1.0, u, coef[0] + coef[1] * u
    for k in range(2, LOAD_NODES):
        t0, t1 = t1, 2.0 * u * t1 - t0
        out = out + coef[k] * t1
    return out


@lru_cache(maxsize=None)
def _model():
    """The fuller lift: the state space ``(ω, I, x, q, e, w)`` (x the travel in the
    direction of motion, mm; q = ∫I dt; e = ∫V I dt the supply's energy; w = ∫F dx the
    work on the seat, J) with, at each instant, the load F(s) at the seat position
    ``s = s_0 + dir·x``, the screw torque from the thread force balance for the direction
    of motion (plus the collar), the reduction's efficiency on the side the power flows,
    the motor's friction, and the driver's current limit (the voltage it applies is
    clipped to ``R I_lim + k_e ω``, so the current settles at ``I_lim`` instead of
    rising past it)."""
    w, i, x, q, e, wk = (ca.SX.sym(n) for n in ("w", "i", "x", "q", "e", "wk"))
    par = ca.SX.sym("p", len(_SIM_PARAMS))
    coef = ca.SX.sym("c", LOAD_NODES)
    g = {k: par[j] for k, j in _I.items()}
    pos = g["s_0"] + g["dir"] * x
    load = _cheb(2.0 * pos / g["lift"] - 1.0, coef)
    t_screw = sc.thread_drive_torque_N_m(load, g["d_m"], g["lead"], g["alpha"], g["mu"],
                                         g["dir"]) + load * g["collar"]
    t_r = ca.if_else(t_screw >= 0, t_screw / (g["tau"] * g["eta_tr"]),
                     t_screw * g["eta_tr"] / g["tau"]) + g["T_0"]
    v = ca.fmin(g["V"], g["R"] * g["I_lim"] + g["k_e"] * w)
    dw, di = dc.rhs(w, i, v, t_r, g["k_t"], g["k_e"], g["R"], g["L"], g["J"], g["moving"])
    dx = g["gear"] * w
    ode = g["T"] * ca.vertcat(dw, di, dx, i, v * i, 1e-3 * load * dx)
    xs = ca.vertcat(w, i, x, q, e, wk)
    p_all = ca.vertcat(par, coef)
    aux = ca.Function("adjuster_aux", [xs, p_all], [t_r, v, load])
    dae = {"x": xs, "p": p_all, "ode": ode}
    opts = {"abstol": 1e-11, "reltol": 1e-11, "max_num_steps": 200000}
    step = ca.integrator("adjuster_step", "cvodes", dae, 0.0, 1.0, opts)
    grid = ca.integrator("adjuster_grid", "cvodes", dae, 0.0, GRID[1:], opts)
    return step, grid, aux


#: the output grid of one integration, in normalised time: geometric over the start-up
#: (the current peak comes within milliseconds of a lift of seconds), then even
GRID = np.unique(np.concatenate([[0.0], np.geomspace(1e-9, 1e-2, 200),
                                 np.linspace(1e-2, 1.0, 300)]))


def simulation_parameters(kind: str, p, load=None, current_limit_A=None,
                          direction: str = "raise") -> np.ndarray:
    """The lift model's parameters and load coefficients for a numeric design. ``load``:
    the axial load (N) at :func:`load_nodes_mm` over the lift, or None for ``load_N``
    held constant; ``current_limit_A`` the supply's/driver's limit (None or NaN: none)."""
    dm, _, alpha, lead = screw_geometry(kind, p)
    k_t, k_e, r, ind = _si_motor(p)
    lift = float(p["lift_mm"])
    forces = p["load_N"] if load is None else load
    coef = load_coefficients(lift, forces)
    start = 0.0 if direction == "raise" else lift
    if direction not in ("raise", "lower"):
        raise ValueError(f"direction {direction!r}: 'raise' or 'lower'")
    f0 = float(_cheb(2.0 * start / lift - 1.0, coef))
    limit = NO_LIMIT_A if current_limit_A is None or not current_limit_A == current_limit_A \
        else float(current_limit_A)
    par = dict(V=p["supply_voltage_V"], I_lim=limit, k_t=k_t, k_e=k_e, R=r, L=ind,
               J=float(inertia_kg_m2(p | {"load_N": f0}, lead)),
               gear=lead / (2 * math.pi * p["reduction"]), moving=1.0, T=0.0, d_m=dm,
               lead=lead, alpha=alpha, mu=p["friction"],
               collar=p["collar_friction"] * 0.5e-3 * p["collar_diameter_mm"],
               tau=p["reduction"], eta_tr=p["reduction_efficiency"],
               T_0=k_t * p["no_load_current_A"], dir=1.0 if direction == "raise" else -1.0,
               s_0=start, lift=lift)
    return np.concatenate([[float(par[k]) for k in _SIM_PARAMS], coef])


_STALLED = ("lift_time_s", "mean_current_A", "mean_power_W", "energy_J", "work_J")


def simulate(kind: str, p, load=None, current_limit_A=None, direction: str = "raise"
             ) -> dict:
    """Move the seat over ``lift_mm`` from rest (``direction`` "raise": up from its low
    position against the load; "lower": down from the top) with the fuller model of
    :func:`_model`; ``load`` and ``current_limit_A`` as in :func:`simulation_parameters`.
    A dict of ``lift_time_s``, ``peak_current_A``, ``mean_current_A``, ``mean_power_W``
    and ``energy_J`` (from the supply), ``running_current_A`` (at the end), ``work_J``
    (∫F ds on the seat), ``hold_s``, and the time series (``t``, ``current_A``,
    ``speed_rad_s``, ``lift_mm`` the seat's travel, ``load_N``, ``voltage_V`` the
    applied voltage) from the end of the hold (rotor at rest while the current rises
    to the breakaway torque) to the end of the lift. The start of motion, the lift's
    end and the current peak (where ``L İ = 0``) are located by root-finding on the
    integrated solution."""
    from scipy.optimize import brentq    # on first use: scipy.optimize takes ~1 s to import

    par = simulation_parameters(kind, p, load, current_limit_A, direction)
    step, grid, aux = _model()
    v, i_lim, k_t, k_e, r = (par[_I[k]] for k in ("V", "I_lim", "k_t", "k_e", "R"))
    lift = float(p["lift_mm"])
    x0 = np.zeros(6)
    t_r0 = float(aux(x0, par)[0])
    i_max = min(v / r, i_lim)
    if k_t * i_max <= t_r0:                             # cannot overcome the load
        return {k: math.inf for k in _STALLED} | {"peak_current_A": i_max,
                                                  "running_current_A": i_max}

    def advance(x, dt):
        par[_I["T"]] = dt
        return np.array(step(x0=x, p=par)["xf"]).ravel()

    # the start-up: the rotor held until the motor torque reaches the resisting torque
    par[_I["moving"]] = 0.0
    t_hold = 0.0
    if t_r0 > 0:
        tau_e = par[_I["L"]] / r
        t_hold = brentq(lambda dt: advance(x0, dt)[1] - t_r0 / k_t, 0.0, 200.0 * tau_e,
                        xtol=1e-15, rtol=1e-14)
    start = advance(x0, t_hold) if t_hold > 0 else x0
    par[_I["moving"]] = 1.0
    # a first horizon from the steady speed at the start load; doubled until lifted
    w_ss = max((v - r * t_r0 / k_t) / k_e, 1e-6)
    horizon = 2.0 * lift / (par[_I["gear"]] * w_ss)
    while True:
        par[_I["T"]] = horizon
        xs = np.vstack([start, np.array(grid(x0=start, p=par)["xf"]).T])
        ts = t_hold + horizon * GRID
        if np.any(xs[1:, 0] < -1e-9 * w_ss) or horizon > 1e4:      # stalls on the way
            return {k: math.inf for k in _STALLED} | {
                "peak_current_A": float(xs[:, 1].max()), "running_current_A": i_max}
        if xs[-1, 2] >= lift:
            break
        horizon *= 2.0
    k = int(np.argmax(xs[:, 2] >= lift))
    t_end = brentq(lambda dt: advance(xs[k - 1], dt)[2] - lift, 0.0, ts[k] - ts[k - 1],
                   xtol=1e-13, rtol=1e-14)
    end = advance(xs[k - 1], t_end)
    t_lift = ts[k - 1] + t_end
    ts, xs = np.append(ts[:k], t_lift), np.vstack([xs[:k], end])
    applied = np.array([float(aux(x, par)[1]) for x in xs])
    loads = np.array([float(aux(x, par)[2]) for x in xs])
    # the peak current: the sign change of L İ = V − R I − k_e ω
    didt = applied - r * xs[:, 1] - k_e * xs[:, 0]
    j = int(np.argmax((didt[1:] <= 0) & (didt[:-1] > 0))) + 1
    peak = float(xs[:, 1].max())
    if didt[j] <= 0 < didt[j - 1]:
        def slope(dt):
            y = advance(xs[j - 1], dt)
            return float(aux(y, par)[1]) - r * y[1] - k_e * y[0]
        h = ts[j] - ts[j - 1]
        if slope(0.0) > 0 >= slope(h):          # (on a current limit's plateau: no root)
            dt = brentq(slope, 0.0, h, xtol=1e-15, rtol=1e-14)
            peak = max(peak, advance(xs[j - 1], dt)[1])
    charge, energy = float(end[3]), float(end[4])
    return {"lift_time_s": float(t_lift), "peak_current_A": float(peak),
            "mean_current_A": charge / t_lift, "energy_J": energy,
            "mean_power_W": energy / t_lift, "running_current_A": float(end[1]),
            "work_J": float(end[5]), "hold_s": float(t_hold),
            "t": ts, "current_A": xs[:, 1], "speed_rad_s": xs[:, 0],
            "lift_mm": xs[:, 2], "load_N": loads, "voltage_V": applied}
