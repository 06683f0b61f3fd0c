"""``adjuster.*``: the electromechanical ride-height adjuster (DESIGN.md quantity table).

The NLP evaluates the condensed model (:func:`suspopt.dynamics.adjuster.closed_form`) on
the study's ``adjuster.*`` inputs; the lift quantities are verified by the time-domain
motor simulation (:func:`~suspopt.dynamics.adjuster.simulate`) and the screw's by the
thread force balance. The screw's axial load is ``adjuster.load_N`` when given, else
the corner's static spring force: its sprung corner weight at the load state over the
spring motion ratio at the design position (a kinematic metric, so it follows the
hardpoints when they are variables).
"""

from __future__ import annotations

import math

import casadi as ca

from ...dynamics import adjuster as ad
from ...dynamics import screw as sc
from ...dynamics.springs import spring_force_N
from ...dynamics.vehicle import sprung_corner_mass_kg
from ..quantities import Quantity, register

#: model parameter -> study input path
PATHS = {k: f"adjuster.{k}" for k in ("load_N", "lift_mm", "supply_voltage_V",
                                      "reduction", "reduction_efficiency",
                                      "damper_tube_diameter_mm")}
PATHS |= {k: f"adjuster.screw.{k}" for k in ("diameter_mm", "pitch_mm", "starts",
                                             "friction", "wall_mm", "ball_diameter_mm",
                                             "collar_friction", "collar_diameter_mm")}
PATHS["screw_inertia_kg_cm2"] = "adjuster.screw.inertia_kg_cm2"
PATHS |= {k: f"adjuster.motor.{k}" for k in (
    "k_t_N_m_per_A", "k_e_V_s_per_rad", "resistance_ohm", "inductance_mH",
    "inertia_kg_cm2", "no_load_current_A", "rated_current_A", "rated_power_W")}
#: what every adjuster quantity needs (the load is checked at load: given, or its corner)
CORE = [p for k, p in PATHS.items() if k not in ("load_N", "damper_tube_diameter_mm")]


def _settings(ctx) -> dict:
    return ctx.problem.settings["adjuster"]


def load_N(ctx, state: str):
    """The screw's axial load at load state ``state``, N."""
    given = ctx.input("adjuster.load_N")
    axle = _settings(ctx)["axle"]
    if axle is None:
        return given
    s = ctx.problem.state(state)
    corner = sprung_corner_mass_kg(ctx.input(f"load_states.{s}.mass_kg"),
                                   ctx.input(f"load_states.{s}.front_fraction"), axle,
                                   ctx.input(f"axle.{axle}.unsprung_mass_kg"))
    return spring_force_N(corner, ctx.metric(axle, "spring_mr", 0.0, state))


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
    kind = _settings(ctx)["kind"]
    return ctx.memo(("simulation", ctx.problem.state(state)),
                 lambda: ad.simulate(kind, {k: float(v) for k, v in
                                            parameters(ctx, state).items()}))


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


def _add(name, unit, description, verify=None, extra=()):
    # the motor simulation integrates the closed form's own linear ODE under the same
    # constant screw torque: its agreement follows by construction (issue 18, item 1)
    simulated = getattr(verify, "simulated", False)
    register(Quantity(f"adjuster.{name}", unit, description,
                      lambda ctx, axle, state, z: model(ctx, state)[name],
                      verify=verify, needs=_needs(*extra),
                      independent=False if simulated else None))


def _simulated(name=None, fn=None):
    f = fn or (lambda ctx, axle, state, z: simulation(ctx, state)[name])
    f.simulated = True
    return f


_add("efficiency_raise", "-", "screw efficiency raising the load, tan λ / tan(λ + φ')",
     verify=_verify_efficiency)
_add("self_locking_margin_deg", "deg", "friction angle − lead angle (≥ 0: self-locking, "
     "the load cannot back-drive the screw)", verify=_verify_margin)
_add("efficiency_back", "-", "back-drive efficiency tan(λ − φ')/tan λ (≤ 0: self-locking)")
_add("efficiency_total", "-", "screw (with collar) × reduction efficiency")
_add("lead_angle_deg", "deg", "screw lead angle")
_add("friction_angle_deg", "deg", "virtual friction angle atan(μ / cos α_n)")
_add("bore_clearance_mm", "mm", "screw bore (minor diameter − 2 walls) − damper tube "
     "diameter", extra=("adjuster.damper_tube_diameter_mm",))
_add("load_N", "N", "screw axial load: the corner's static spring force, or as given")
_add("screw_torque_N_m", "N m", "screw torque raising the load (with the collar)")
_add("motor_torque_N_m", "N m", "resisting torque at the motor: reflected load + friction")
_add("lift_speed_mm_per_s", "mm/s", "steady lift speed on the motor's torque-speed line")
_add("reduction_ratio", "-", "reduction ratio, motor to screw")
_add("running_current_A", "A", "steady motor current while lifting, T_r / k_t",
     verify=_simulated("running_current_A"))
_add("rated_current_ratio", "-", "running current / the motor's rated current",
     verify=_simulated(fn=lambda ctx, axle, state, z: simulation(ctx, state)[
         "running_current_A"] / ctx.input("adjuster.motor.rated_current_A")))
_add("lift_time_s", "s", "time for the lift from rest at the supply voltage",
     verify=_simulated("lift_time_s"))
_add("peak_current_A", "A", "start-up current peak", verify=_simulated("peak_current_A"))
_add("mean_current_A", "A", "mean current over the lift", verify=_simulated("mean_current_A"))
_add("mean_power_W", "W", "mean electrical power over the lift",
     verify=_simulated("mean_power_W"))
_add("energy_J", "J", "electrical energy of the lift", verify=_simulated("energy_J"))
_add("required_power_W", "W", "seed 000: P_req = F_n / η_tot · s / t (motor shaft power)",
     verify=_simulated(fn=lambda ctx, axle, state, z: ad.required_power_W(
         float(load_N(ctx, state)), float(model(ctx, state)["efficiency_total"]),
         ctx.input("adjuster.lift_mm"), simulation(ctx, state)["lift_time_s"])))
