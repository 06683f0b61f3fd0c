"""The electromechanical ride-height adjuster (seed 000, "Height Adjustment Suspension
control"): a DC motor drives, through a belt/gear reduction, a power screw that raises
the spring's lower seat against the spring force.

:func:`closed_form` is the condensed model the NLP uses (floats or CasADi symbols):
the screw's efficiencies and torques, the reflected torque, the steady lift speed from
the motor's torque–speed line, and the exact start-up corrections of the linear state
space (:func:`suspopt.dynamics.motor.start_up`) ⇒ lift time, currents, power, energy.
:func:`simulate` integrates the state space in time (compiled CVODES) for the same lift,
with the screw torque from the thread force balance: the verification.

Parameters are a mapping with the keys of :data:`PARAMETERS` (units in the names); the
screw ``kind`` is ``"trapezoidal"`` or ``"ball"``. Assumptions: the axial load is constant
over the lift (a quasi-static lift of a standing car: the spring force stays the sprung
corner weight over the motion ratio while the body rises); the mass lifted is that
load's mass (``load_N / g``) moving with the seat; a constant reduction efficiency.
"""

from __future__ import annotations

import math
from functools import lru_cache

import casadi as ca
import numpy as np
from scipy.optimize import brentq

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


# -- the verification: the state space in time ------------------------------------------
_SIM_PARAMS = ("V", "T_r", "k_t", "k_e", "R", "L", "J", "gear", "moving", "T")


@lru_cache(maxsize=None)
def _integrators():
    """The state space ``(ω, I, x, q)`` (x the lift, mm; q = ∫I dt) integrated by CVODES
    over a normalised time (the duration ``T`` a parameter, ``moving`` 0 while the rotor
    is held): ``step`` over one interval; :func:`_grid_integrator` outputs on ``GRID``."""
    w, i, x, q = (ca.SX.sym(n) for n in ("w", "i", "x", "q"))
    v, tr, kt, ke, r, ind, j, gear, moving, dur = (ca.SX.sym(n) for n in _SIM_PARAMS)
    dw, di = dc.rhs(w, i, v, tr, kt, ke, r, ind, j, moving)
    ode = dur * ca.vertcat(dw, di, gear * w, i)
    dae = {"x": ca.vertcat(w, i, x, q),
           "p": ca.vertcat(v, tr, kt, ke, r, ind, j, gear, moving, dur), "ode": ode}
    opts = {"abstol": 1e-11, "reltol": 1e-11, "max_num_steps": 200000}
    step = ca.integrator("adjuster_step", "cvodes", dae, 0.0, 1.0, opts)
    return step, dae, opts


#: the output grid of one integration, in normalised time: geometric over the start-up
#: (the current peak comes within milliseconds of a lift of seconds), then even
GRID = np.unique(np.concatenate([[0.0], np.geomspace(1e-9, 1e-2, 200),
                                 np.linspace(1e-2, 1.0, 300)]))


@lru_cache(maxsize=None)
def _grid_integrator():
    _, dae, opts = _integrators()
    return ca.integrator("adjuster_grid", "cvodes", dae, 0.0, GRID[1:], opts)


def simulation_parameters(kind: str, p) -> np.ndarray:
    """The state space's parameters for a numeric design: the resisting torque with the
    screw torque from the thread force balance (not the closed form)."""
    dm, _, alpha, lead = screw_geometry(kind, p)
    t_raise, _ = sc.thread_force_balance(p["load_N"], dm, lead, alpha, p["friction"])
    t_screw = float(t_raise) + float(sc.collar_torque_N_m(
        p["load_N"], p["collar_friction"], p["collar_diameter_mm"]))
    k_t, k_e, r, ind = _si_motor(p)
    t_r = t_screw / (p["reduction"] * p["reduction_efficiency"]) + k_t * p["no_load_current_A"]
    gear = lead / (2 * math.pi * p["reduction"])
    return np.array([p["supply_voltage_V"], t_r, k_t, k_e, r, ind,
                     float(inertia_kg_m2(p, lead)), gear, 1.0, 0.0])


def simulate(kind: str, p) -> dict:
    """Integrate the lift from rest until the seat has risen ``lift_mm``; a dict of
    ``lift_time_s``, ``peak_current_A``, ``mean_current_A``, ``mean_power_W``,
    ``energy_J`` (supply), ``running_current_A`` (at the end), and the time series
    (``t``, ``current_A``, ``speed_rad_s``, ``lift_mm``) from the end of the hold (the
    rotor at rest while the current rises) to the end of the lift. The start of motion,
    the lift's end and the current peak (where ``L İ = 0``) are located by root-finding
    on the integrated solution."""
    par = simulation_parameters(kind, p)            # [..., moving (8), duration (9)]
    v, t_r, k_t, k_e, r = par[:5]
    lift = float(p["lift_mm"])
    if v - r * t_r / k_t <= 0:                          # cannot overcome the load
        return {k: math.inf for k in ("lift_time_s", "mean_current_A", "mean_power_W",
                                       "energy_J")} | {"peak_current_A": v / r,
                                                       "running_current_A": v / r}
    step, _, _ = _integrators()

    def advance(x0, dt):
        par[-1] = dt
        return np.array(step(x0=x0, p=par)["xf"]).ravel()

    # the start-up: the rotor held until the motor torque reaches the resisting torque
    # (an event located on the integrated current), then free
    par[8] = 0.0
    t_hold = brentq(lambda dt: advance(np.zeros(4), dt)[1] - t_r / k_t, 0.0,
                    60.0 * par[5] / r, xtol=1e-15, rtol=1e-14)
    start = advance(np.zeros(4), t_hold)
    par[8] = 1.0
    # a first horizon from the steady speed; doubled until the lift is reached
    horizon = 2.0 * lift / (par[7] * (v - r * t_r / k_t) / k_e)
    while True:
        par[-1] = horizon
        xs = np.vstack([start, np.array(_grid_integrator()(x0=start, p=par)["xf"]).T])
        ts = t_hold + horizon * GRID
        if xs[-1, 2] >= lift:
            break
        horizon *= 2.0
        if horizon > 1e5:
            raise RuntimeError("the lift simulation does not reach the lift")
    k = int(np.argmax(xs[:, 2] >= lift))
    t_end = brentq(lambda dt: advance(xs[k - 1], dt)[2] - lift, 0.0, ts[k] - ts[k - 1],
                   xtol=1e-13, rtol=1e-14)
    end = advance(xs[k - 1], t_end)
    t_lift = ts[k - 1] + t_end
    # the peak current: the sign change of L İ = V − R I − k_e ω
    didt = v - r * xs[:, 1] - k_e * xs[:, 0]
    j = int(np.argmax((didt[1:] <= 0) & (didt[:-1] > 0))) + 1
    if didt[j] <= 0 < didt[j - 1]:
        dt = brentq(lambda dt: (lambda s: v - r * s[1] - k_e * s[0])(advance(xs[j - 1], dt)),
                    0.0, ts[j] - ts[j - 1], xtol=1e-15, rtol=1e-14)
        peak = advance(xs[j - 1], dt)[1]
    else:
        peak = float(xs[:k + 1, 1].max())
    peak = max(peak, float(xs[:k, 1].max()), float(end[1]))
    charge = float(end[3])
    return {"lift_time_s": float(t_lift), "peak_current_A": float(peak),
            "mean_current_A": charge / t_lift, "energy_J": float(v) * charge,
            "mean_power_W": float(v) * charge / t_lift, "running_current_A": float(end[1]),
            "t": np.append(ts[:k], t_lift), "current_A": np.append(xs[:k, 1], end[1]),
            "speed_rad_s": np.append(xs[:k, 0], end[0]), "lift_mm": np.append(xs[:k, 2], lift)}
