"""``adjuster.*``: the electromechanical ride-height adjuster (docs/reference/quantities.md).

The NLP evaluates the condensed model (:func:`suspopt.dynamics.adjuster.closed_form`) on
the study's ``adjuster.*`` inputs: the screw's axial load held at its value at the start
of the lift, the screw torque from the friction angle, no current limit. The screw's
load is ``adjuster.load_N`` when given, else the corner's static spring force: its
sprung corner weight at the load state over the spring motion ratio at the design
position (a kinematic metric, so it follows the hardpoints when they are variables).

The lift quantities are verified by the fuller time-domain model
(:func:`~suspopt.dynamics.adjuster.simulate`): the load over the lift from the
re-solved corner (:func:`load_over_lift`: as the seat rises the body rises, the corner
goes into rebound and the spring's motion ratio changes), the screw torque from the
thread force balance at each instant, and the supply's current limit
(``adjuster.current_limit_A``) when given. A study whose load is ``load_N`` has no
corner: its verification holds that load constant. The screw's efficiency and
self-locking margin are verified by the thread force balance.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

from ...dynamics import adjuster as ad
from ...dynamics import screw as sc
from ...dynamics.springs import G, spring_force_N
from ...dynamics.vehicle import sprung_corner_mass_kg
from ...errors import KinematicsError
from ..paths import paths
from ..quantities import Quantity, register

#: model parameter -> study input path
PATHS = {k: paths.adjuster[k] for k in ("load_N", "lift_mm", "supply_voltage_V",
                                      "reduction", "reduction_efficiency",
                                      "damper_tube_diameter_mm")}
PATHS |= {k: paths.adjuster.screw[k] for k in ("diameter_mm", "pitch_mm", "starts",
                                             "friction", "wall_mm", "ball_diameter_mm",
                                             "collar_friction", "collar_diameter_mm")}
PATHS["screw_inertia_kg_cm2"] = paths.adjuster.screw.inertia_kg_cm2
PATHS |= {k: paths.adjuster.motor[k] for k in (
    "k_t_N_m_per_A", "k_e_V_s_per_rad", "resistance_ohm", "inductance_mH",
    "inertia_kg_cm2", "no_load_current_A", "rated_current_A", "rated_power_W")}
#: what every adjuster quantity needs (the load is checked at load: given, or its corner)
CORE = [p for k, p in PATHS.items() if k not in ("load_N", "damper_tube_diameter_mm")]


def _settings(ctx) -> dict:
    return ctx.problem.settings["adjuster"]


def _corner_kg(ctx, axle: str, state: str):
    s = ctx.problem.state(state)
    return sprung_corner_mass_kg(ctx.input(paths.load_state(s).mass_kg),
                                 ctx.input(paths.load_state(s).front_fraction), axle,
                                 ctx.input(paths.axle(axle).unsprung_mass_kg))


def load_N(ctx, state: str):
    """The screw's axial load at load state ``state`` (the start of the lift), N."""
    given = ctx.input(paths.adjuster.load_N)
    axle = _settings(ctx)["axle"]
    if axle is None:
        return given
    return spring_force_N(_corner_kg(ctx, axle, state),
                          ctx.metric(axle, "spring_mr", 0.0, state))


def load_over_lift(ctx, state: str) -> np.ndarray | None:
    """The screw's load (N) at the seat positions :func:`~suspopt.dynamics.adjuster.
    load_nodes_mm` over the lift, from the re-solved corner (numeric contexts only); None
    when the load is given (held constant).

    Raising the seat by ``s`` on a standing car lifts the body: the corner goes into
    rebound to the travel ``z(s)`` where the spring, its seats now ``L(z) − s`` apart,
    carries the corner weight ``W`` through the motion ratio there: ``k (L_free − L(z) +
    s) = W / MR(z)``, i.e. with the design position the static one,
    ``L(z) − L(0) = s − (W/k)(1/MR(z) − 1/MR(0))`` (``L`` the seat-to-seat length of the
    kinematics; without a spring rate the spring's length is held, ``k → ∞``). The load
    is ``F(s) = W / MR(z(s))`` with MR re-solved at ``z(s)``."""
    axle = _settings(ctx)["axle"]
    if axle is None:
        return None
    w = float(_corner_kg(ctx, axle, state)) * G
    k = float(ctx.input(paths.axle(axle).spring_rate_N_per_mm))
    comp = w / k if math.isfinite(k) and k > 0 else 0.0
    lift = float(ctx.input(paths.adjuster.lift_mm))
    mr0 = float(ctx.metric(axle, "spring_mr", 0.0, state))
    zg = np.linspace(5.0, -(1.3 * lift / mr0 + 10.0), 33)
    from scipy.interpolate import CubicSpline  # on first use: ~1 s to import
    from scipy.optimize import brentq

    length = CubicSpline(zg[::-1], ctx.metric(axle, "spring_length_mm", zg, state)[::-1])
    mr = CubicSpline(zg[::-1], ctx.metric(axle, "spring_mr", zg, state)[::-1])
    l0 = float(length(0.0))

    def z_of(s):
        def gap(z):
            return length(z) - l0 - s + comp * (1 / mr(z) - 1 / mr0)
        if gap(zg[-1]) * gap(zg[0]) > 0:
            raise KinematicsError(f"the seat lift of {s:.4g} mm does not fit the corner's "
                                  f"rebound to {zg[-1]:.4g} mm")
        return brentq(gap, zg[-1], zg[0], xtol=1e-10)
    zs = np.array([0.0] + [z_of(s) for s in ad.load_nodes_mm(lift)[1:]])
    return w / np.asarray(ctx.metric(axle, "spring_mr", zs, state), float)


def parameters(ctx, state: str) -> dict:
    p = {k: ctx.input(path) for k, path in PATHS.items() if k != "load_N"}
    p["load_N"] = load_N(ctx, state)
    return p


def model(ctx, state: str) -> dict:
    """The condensed model's outputs (expressions in the NLP, numbers in verification)."""
    kind = _settings(ctx)["kind"]

    def build():
        out = ad.closed_form(kind, parameters(ctx, state))
        return {k: float(v) if isinstance(v, ca.DM) else v for k, v in out.items()}
    return ctx.memo(("model", ctx.problem.state(state)), build)


def simulation(ctx, state: str) -> dict:
    """The fuller lift (numeric contexts only): the load over the lift, the thread force
    balance, the current limit."""
    kind = _settings(ctx)["kind"]

    def run():
        p = {k: float(v) for k, v in parameters(ctx, state).items()}
        return ad.simulate(kind, p, load=load_over_lift(ctx, state),
                           current_limit_A=float(ctx.input(paths.adjuster.current_limit_A)))
    return ctx.memo(("simulation", ctx.problem.state(state)), run)


def _balance(ctx, state: str):
    """(raise, lower) screw torques from the thread force balance, and the geometry."""
    kind = _settings(ctx)["kind"]
    p = {k: float(v) for k, v in parameters(ctx, state).items()}
    dm, _, alpha, lead = ad.screw_geometry(kind, p)
    up, down = sc.thread_force_balance(p["load_N"], dm, lead, alpha, p["friction"])
    return float(up), float(down), p["load_N"], dm, lead


def _verify_efficiency(ctx, axle, state, z):
    up, _, f, _, lead = _balance(ctx, state)
    return f * 1e-3 * lead / (2 * math.pi * up)


def _verify_margin(ctx, axle, state, z):
    _, down, f, dm, _ = _balance(ctx, state)
    return math.degrees(math.atan(down / (f * 0.5e-3 * dm)))      # φ' − λ


def _needs(*extra):
    return lambda axle, state: CORE + list(extra)


#: how far the fuller lift model may differ from the condensed closed form and still
#: "agree": the load's rise over the lift (2.4 % on the generic MacPherson front, about
#: 3 % on the sedan's, over 50 mm) moves the end-of-lift current by about as much and the
#: power and energy by about half; a current limit that clips the start-up, or a closed
#: form that is wrong, shows as a disagreement. Every difference above the usual 1 % of
#: the unit's scale is named in the target's message. Bounds are judged on the verified
#: value alone.
LIFT_MODEL_REL_TOL = 0.05


def _add(name, unit, description, verify=None, extra=(), fn=None, fuller=False):
    register(Quantity(f"adjuster.{name}", unit, description,
                      fn or (lambda ctx, axle, state, z: model(ctx, state)[name]),
                      verify=verify, needs=_needs(*extra),
                      model_rel_tol=LIFT_MODEL_REL_TOL if fuller else 0.0))


def _simulated(name):
    return lambda ctx, axle, state, z: simulation(ctx, state)[name]


def _verify_eta_total(ctx, state):
    """Screw (thread force balance, with the collar) × reduction efficiency."""
    up, _, f, _, lead = _balance(ctx, state)
    collar = f * ctx.input(paths.adjuster.screw.collar_friction) * 0.5e-3 * \
        ctx.input(paths.adjuster.screw.collar_diameter_mm)
    return f * 1e-3 * lead / (2 * math.pi * (up + collar)) * \
        ctx.input(paths.adjuster.reduction_efficiency)


def _verify_required(ctx, state, time_s):
    """``P_req = ∫F ds / (η_tot t)``: the seed's F·s with the load over the lift."""
    return simulation(ctx, state)["work_J"] / (_verify_eta_total(ctx, state) * time_s)


_add("efficiency_raise", "-", "screw efficiency raising the load, tan λ / tan(λ + φ')",
     verify=_verify_efficiency)
_add("self_locking_margin_deg", "deg", "friction angle − lead angle (≥ 0: self-locking, "
     "the load cannot back-drive the screw)", verify=_verify_margin)
_add("efficiency_back", "-", "back-drive efficiency tan(λ − φ')/tan λ (≤ 0: self-locking)")
_add("efficiency_total", "-", "screw (with collar) × reduction efficiency",
     verify=lambda ctx, axle, state, z: _verify_eta_total(ctx, state))
_add("lead_angle_deg", "deg", "screw lead angle")
_add("friction_angle_deg", "deg", "virtual friction angle atan(μ / cos α_n)")
_add("bore_clearance_mm", "mm", "screw bore (minor diameter − 2 walls) − damper tube "
     "diameter", extra=(paths.adjuster.damper_tube_diameter_mm,))
_add("load_N", "N", "screw axial load at the start of the lift: the corner's static "
     "spring force, or as given")
_add("screw_torque_N_m", "N m", "screw torque raising the load (with the collar)")
_add("motor_torque_N_m", "N m", "resisting torque at the motor: reflected load + friction")
_add("lift_speed_mm_per_s", "mm/s", "steady lift speed on the motor's torque-speed line")
_add("reduction_ratio", "-", "reduction ratio, motor to screw")
_add("running_current_A", "A", "motor current while lifting: the closed form's steady "
     "T_r / k_t at the start load; verified, the current at the end of the lift",
     verify=_simulated("running_current_A"), fuller=True)
_add("rated_current_ratio", "-", "running current / the motor's rated current",
     verify=lambda ctx, axle, state, z: simulation(ctx, state)["running_current_A"]
     / ctx.input(paths.adjuster.motor.rated_current_A), fuller=True)
_add("lift_time_s", "s", "time for the lift from rest at the supply voltage",
     verify=_simulated("lift_time_s"), fuller=True)
_add("peak_current_A", "A", "start-up current peak", verify=_simulated("peak_current_A"),
     fuller=True)
_add("mean_current_A", "A", "mean current over the lift", verify=_simulated("mean_current_A"),
     fuller=True)
_add("mean_power_W", "W", "mean electrical power over the lift",
     verify=_simulated("mean_power_W"), fuller=True)
_add("energy_J", "J", "electrical energy of the lift", verify=_simulated("energy_J"),
     fuller=True)
_add("required_power_W", "W", "seed 000's P_req = F_n / η_tot · s / t (motor shaft power) "
     "with t the achieved lift time (see required_power_spec_W for the specified one)",
     verify=lambda ctx, axle, state, z: _verify_required(
         ctx, state, simulation(ctx, state)["lift_time_s"]), fuller=True)
_add("required_power_spec_W", "W", "seed 000's sizing P_req = F_n / η_tot · s / t with t "
     "the specified actuation time ([adjuster.limits] lift_time_s, the input adjuster."
     "actuation_time_s): the motor shaft power the specification asks for, whatever the "
     "design achieves (required_power_W uses the achieved lift time)",
     fn=lambda ctx, axle, state, z: ad.required_power_W(
         model(ctx, state)["load_N"], model(ctx, state)["efficiency_total"],
         ctx.input(paths.adjuster.lift_mm), ctx.input(paths.adjuster.actuation_time_s)),
     verify=lambda ctx, axle, state, z: _verify_required(
         ctx, state, ctx.input(paths.adjuster.actuation_time_s)),
     extra=(paths.adjuster.actuation_time_s,), fuller=True)
