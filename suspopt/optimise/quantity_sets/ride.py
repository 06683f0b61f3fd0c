"""Ride, roll and pitch quantities (docs/reference/quantities.md), per load state.

Condensed relations of :mod:`suspopt.dynamics` on the kinematics' motion ratios, roll
centres, tracks and anti-features; in the NLP they are CasADi expressions of the rates,
masses and hardpoints. The roll gradient and the LLTD (each axle's suspension roll
stiffness in series with its tyres') are verified by the quasi-static
lateral-acceleration ramp on both axles' re-solved kinematics with the tyres as vertical
springs (:mod:`suspopt.dynamics.roll_ramp`); the rest by the same relations on the re-solved
kinematics of the written files.
"""

from __future__ import annotations

import math

import numpy as np

from ...axles import AXLES, AxleName
from ...dynamics import his as his_
from ...dynamics import quarter_car, roll, springs
from ...dynamics.roll_ramp import CornerCurves, RampAxle, RollRamp
from ...dynamics.vehicle import sprung_corner_mass_kg
from ...errors import KinematicsError
from ..context import VerifyContext
from ..paths import paths
from ..quantities import Quantity, register

RAMP_G = np.linspace(0.0, 0.2, 5)           # the verification ramp's lateral accelerations
RAMP_TRAVEL_MM = 60.0                       # each corner's kinematics is splined over ±this


def _given(ctx, path: str) -> bool:
    inputs = ctx.problem.inputs
    return path in inputs and math.isfinite(inputs.get(path).value)


def _state(ctx, state):
    return ctx.problem.state(state)


def _corner_mass(ctx, axle, state):
    s = _state(ctx, state)
    return sprung_corner_mass_kg(ctx.input(paths.load_state(s).mass_kg),
                                 ctx.input(paths.load_state(s).front_fraction), axle,
                                 ctx.input(paths.axle(axle).unsprung_mass_kg))


def _his_rates(ctx, axle):
    """(heave wheel rate N/mm, roll stiffness N m/deg) of the axle's HIS, or zeros."""
    pre = paths.axle(axle).his
    if not _given(ctx, pre.piston_radius_mm):
        return 0.0, 0.0
    mr = ctx.input(pre.motion_ratio) if _given(ctx, pre.motion_ratio) \
        else ctx.metric(axle, "damper_mr", 0.0, "")
    return his_.his_rates(*(ctx.input(pre[k]) for k in (
        "piston_radius_mm", "rod_radius_mm", "accumulator_volume_l", "precharge_bar",
        "liquid_volume_l")), mr, _track(ctx, axle), ctx.input(pre.polytropic_index))


def _track(ctx, axle):
    return 2 * ctx.metric(axle, "half_track_mm", 0.0, "")


def _spring_wheel_rate(ctx, axle, state):
    """The coil spring's wheel rate at the load state (F_s from its corner weight); the
    kinematic metric (free-length preload) when the study gives no load-state mass."""
    s = _state(ctx, state)
    if not (_given(ctx, paths.load_state(s).mass_kg)
            and _given(ctx, paths.axle(axle).unsprung_mass_kg)):
        return ctx.metric(axle, "wheel_rate_N_per_mm", 0.0, state)
    mr = ctx.metric(axle, "spring_mr", 0.0, "")
    f_s = springs.spring_force_N(_corner_mass(ctx, axle, state), mr)
    return springs.wheel_rate(ctx.input(paths.axle(axle).spring_rate_N_per_mm), mr, f_s,
                              ctx.metric(axle, "spring_mr_gradient_per_mm", 0.0, ""))


def wheel_rate(ctx, axle, state, z=0.0):
    return _spring_wheel_rate(ctx, axle, state) + _his_rates(ctx, axle)[0]


def ride_rate(ctx, axle, state, z=0.0):
    return springs.series_rate(wheel_rate(ctx, axle, state),
                               ctx.input(paths.axle(axle).tyre_rate_N_per_mm))


def ride_frequency(ctx, axle, state, z=0.0):
    return springs.natural_frequency_hz(ride_rate(ctx, axle, state),
                                        _corner_mass(ctx, axle, state))


def quarter_car_frequency(ctx, axle, state, z=0.0):
    """The verification's ride frequency: the body mode of the corner's 2-DOF quarter car
    (sprung and unsprung masses, wheel and tyre rates: an eigenproblem, not the series
    formula)."""
    return quarter_car.two_dof_natural_frequencies_hz(
        _corner_mass(ctx, axle, state), ctx.input(paths.axle(axle).unsprung_mass_kg),
        1000 * wheel_rate(ctx, axle, state),
        1000 * ctx.input(paths.axle(axle).tyre_rate_N_per_mm))[0]


def bar_stiffness(ctx, axle):
    """The axle's anti-roll bar roll stiffness, N m/deg (0 without a bar)."""
    pre = paths.axle(axle)
    if _given(ctx, pre.arb_N_m_per_deg):
        return ctx.input(pre.arb_N_m_per_deg)
    if not _given(ctx, pre.bar.lever_mm):
        return 0.0
    if _given(ctx, pre.bar.torsional_rate_N_m_per_rad):
        k = ctx.input(pre.bar.torsional_rate_N_m_per_rad)
    else:
        k = roll.bar_torsional_rate(ctx.input(pre.bar.diameter_mm),
                                    ctx.input(pre.bar.active_length_mm),
                                    ctx.input(pre.bar.shear_modulus_MPa))
    return roll.bar_roll_stiffness(k, ctx.input(pre.bar.lever_mm),
                                   ctx.input(pre.bar.installation_ratio), _track(ctx, axle))


def roll_stiffness(ctx, axle, state, z=0.0):
    """The suspension's: springs (wheel rate·t²/2) + bar + HIS, N m/deg (tyres apart)."""
    return roll.wheel_pair_roll_stiffness(_spring_wheel_rate(ctx, axle, state),
                                          _track(ctx, axle)) \
        + bar_stiffness(ctx, axle) + _his_rates(ctx, axle)[1]


def tyre_roll_stiffness(ctx, axle, state="", z=0.0):
    """The axle's two tyres as vertical springs: tyre rate·t²/2, N m/deg."""
    return roll.tyre_roll_stiffness(ctx.input(paths.axle(axle).tyre_rate_N_per_mm),
                                    _track(ctx, axle))


def _load_transfer(ctx, state):
    s = _state(ctx, state)
    axles = {a: dict(track_mm=_track(ctx, a),
                     unsprung_mass_kg=ctx.input(paths.axle(a).unsprung_mass_kg),
                     roll_stiffness=roll_stiffness(ctx, a, state),
                     tyre_roll_stiffness=tyre_roll_stiffness(ctx, a),
                     rc_height_mm=ctx.metric(a, "rc_height_mm", 0.0, ""),
                     loaded_radius_mm=ctx.input(paths.axle(a).loaded_radius_mm))
             for a in AXLES}
    return roll.LoadTransfer(ctx.input(paths.load_state(s).mass_kg),
                             ctx.input(paths.load_state(s).front_fraction),
                             ctx.input(paths.load_state(s).cg_height_mm),
                             ctx.input(paths.vehicle.wheelbase_mm), axles)


def _pitch(ctx, state, anti):
    s = _state(ctx, state)
    return roll.pitch_gradient_deg_per_g(
        ctx.input(paths.load_state(s).mass_kg), ctx.input(paths.load_state(s).cg_height_mm),
        ctx.input(paths.vehicle.wheelbase_mm),
        [wheel_rate(ctx, a, state) for a in AXLES],
        [ctx.input(paths.axle(a).tyre_rate_N_per_mm) for a in AXLES],
        [ctx.metric(a, m, 0.0, state) for a, m in zip(AXLES, anti)])


# -- verification: the lateral-acceleration ramp on the re-solved kinematics -------------
def ramp(ctx: VerifyContext, state, ay_g=RAMP_G) -> RollRamp:
    """The roll ramp of a load state on the numeric context's (re-solved) corners, at
    the lateral accelerations ``ay_g``."""
    s = _state(ctx, state)

    def build():
        axles = {}
        for a in AXLES:
            solver = ctx.solver(a, s)
            if solver.model.type.coupled:
                raise KinematicsError(f"the roll ramp solves each corner on its own; a "
                                      f"{solver.model.type.name} axle couples them: not "
                                      "verified")
            zs = np.arange(-RAMP_TRAVEL_MM, RAMP_TRAVEL_MM + 0.5, 1.0)
            table = solver.metrics(solver.solve(zs))
            x = float(table["contact_point_x_mm"][np.argmin(np.abs(zs))])
            curves = CornerCurves.from_table(table, x, ctx.input(paths.axle(a).loaded_radius_mm))
            axles[a] = RampAxle(curves, ctx.input(paths.axle(a).spring_rate_N_per_mm),
                                ctx.input(paths.axle(a).unsprung_mass_kg),
                                bar_stiffness(ctx, a) + _his_rates(ctx, a)[1],
                                ctx.input(paths.axle(a).tyre_rate_N_per_mm))
        return RollRamp(axles, ctx.input(paths.load_state(s).mass_kg),
                        ctx.input(paths.load_state(s).front_fraction),
                        ctx.input(paths.load_state(s).cg_height_mm)).run(ay_g)
    return ctx.memo(("roll_ramp", s, tuple(np.asarray(ay_g, float))), build)


def _needs_axle(*keys):
    return lambda axle, state: [paths.axle(axle)[k] for k in keys] + [
        paths.load_state(state).mass_kg]


def _needs_both(*keys):
    return lambda axle, state: [paths.axle(a)[k] for a in AXLES for k in keys] + [
        paths.load_state(state).mass_kg, paths.vehicle.wheelbase_mm]


_MASS = ("unsprung_mass_kg", "spring_rate_N_per_mm")
_RIDE = _MASS + ("tyre_rate_N_per_mm",)

register(Quantity("{axle}.wheel_rate_N_per_mm", "N/mm",
                  "spring rate·MR² + F_s·dMR/dz (+ HIS heave), F_s the load state's static "
                  "spring force (the kinematic metric without load-state masses)", wheel_rate,
                  needs=lambda axle, state: [paths.axle(axle).spring_rate_N_per_mm]))
register(Quantity("{axle}.ride_rate_N_per_mm", "N/mm", "wheel rate and tyre rate in series",
                  ride_rate, needs=_needs_axle(*_RIDE)))
register(Quantity("{axle}.ride_frequency_hz", "Hz", "sqrt(ride rate / sprung corner mass)/2π "
                  "(verified: the body mode of the corner's 2-DOF quarter car)",
                  ride_frequency, verify=quarter_car_frequency, needs=_needs_axle(*_RIDE)))
register(Quantity("ride_frequency_ratio", "-", "rear / front ride frequency (verified by "
                  "the quarter cars' body modes)",
                  lambda ctx, axle, state, z: ride_frequency(ctx, AxleName.REAR, state)
                  / ride_frequency(ctx, AxleName.FRONT, state),
                  verify=lambda ctx, axle, state, z:
                  quarter_car_frequency(ctx, AxleName.REAR, state)
                  / quarter_car_frequency(ctx, AxleName.FRONT, state),
                  needs=_needs_both(*_RIDE)))
register(Quantity("{axle}.static_deflection_mm", "mm", "sprung corner weight / wheel rate",
                  lambda ctx, axle, state, z: springs.static_deflection_mm(
                      _corner_mass(ctx, axle, state), wheel_rate(ctx, axle, state)),
                  needs=_needs_axle(*_MASS)))
register(Quantity("{axle}.added_deflection_mm", "mm",
                  "the deflection the load state adds over the design state: "
                  "Δ(sprung corner mass)·g / wheel rate (seed 001 Eq. 7)",
                  lambda ctx, axle, state, z: springs.static_deflection_mm(
                      _corner_mass(ctx, axle, state) - _corner_mass(ctx, axle, ""),
                      wheel_rate(ctx, axle, state)), needs=_needs_axle(*_MASS)))
register(Quantity("{axle}.damping_ratio", "-",
                  "damping / (2·sqrt(ride rate · sprung corner mass))",
                  lambda ctx, axle, state, z: springs.damping_ratio(
                      ctx.input(paths.axle(axle).damping_N_s_per_m), ride_rate(ctx, axle, state),
                      _corner_mass(ctx, axle, state)),
                  needs=_needs_axle(*_RIDE, "damping_N_s_per_m")))
register(Quantity("{axle}.roll_stiffness_N_m_per_deg", "N m/deg",
                  "the suspension's roll stiffness: wheel rate·track²/2 + bar + HIS (the "
                  "tyres, in series with it, apart)", roll_stiffness,
                  needs=_needs_axle(*_MASS)))
register(Quantity("{axle}.tyre_roll_stiffness_N_m_per_deg", "N m/deg",
                  "the tyres' roll stiffness: tyre rate·track²/2 (in series with the "
                  "suspension's in the roll gradient and LLTD)", tyre_roll_stiffness,
                  needs=lambda axle, state: [paths.axle(axle).tyre_rate_N_per_mm]))
register(Quantity("roll_gradient_deg_per_g", "deg/g",
                  "m_s·g·h / (K_f + K_r - m_s·g·h), h the sprung CG above the roll axis, "
                  "K_a each axle's suspension roll stiffness in series with its tyres'; "
                  "verified by the lateral-acceleration ramp on both axles' kinematics "
                  "with the tyres as vertical springs",
                  lambda ctx, axle, state, z: _load_transfer(ctx, state).roll_deg_per_g,
                  verify=lambda ctx, axle, state, z: ramp(ctx, state).roll_gradient_deg_per_g,
                  needs=_needs_both(*_RIDE, "loaded_radius_mm")))
register(Quantity("lltd_front", "-", "front share of the total lateral load transfer "
                  "(elastic through each axle's series suspension-tyre stiffness, geometric, "
                  "unsprung); verified by the ramp",
                  lambda ctx, axle, state, z: _load_transfer(ctx, state).lltd_front,
                  verify=lambda ctx, axle, state, z: ramp(ctx, state).lltd_front,
                  needs=_needs_both(*_RIDE, "loaded_radius_mm")))
register(Quantity("pitch_gradient_braking_deg_per_g", "deg/g",
                  "body pitch per g of braking, front anti-dive and rear anti-lift reacting "
                  "their share of the load transfer (seed 001 Eqs. 11-13)",
                  lambda ctx, axle, state, z: _pitch(ctx, state, ("anti_dive_pct",
                                                                  "anti_lift_pct")),
                  needs=_needs_both(*_RIDE)))
register(Quantity("pitch_gradient_traction_deg_per_g", "deg/g",
                  "body pitch per g of acceleration, front anti-lift and rear anti-squat",
                  lambda ctx, axle, state, z: _pitch(ctx, state, ("anti_lift_pct",
                                                                  "anti_squat_pct")),
                  needs=_needs_both(*_RIDE)))
