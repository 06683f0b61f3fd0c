"""Braking quantities (``braking.*`` in docs/reference/quantities.md), per load state (``@state``).

Predicted by the closed forms of :mod:`suspopt.dynamics.brake_balance`,
:mod:`~suspopt.dynamics.braking_distance` and :mod:`~suspopt.dynamics.brake_sizing`
(CasADi expressions of the inputs in the NLP, so ``brakes.front_share`` and the sizing
inputs can be decision variables), verified by the time-domain stop of
:mod:`~suspopt.dynamics.stop_simulation` (load transfer through the suspension's pitch
and heave, anti-dive from the kinematics, Magic Formula slip, brake lag):

- ``max_decel_g``, ``efficiency``: a slow pressure ramp until a wheel locks; the
  deceleration its axle's peak force means at the design's force split;
- ``front_lock_margin``: β - (b + h·μ_max)/L, smooth and exact (the ideal share grows
  with μ, so μ_max binds; one constraint row per load state when no state is named).
  Verified by lock tests at μ_min, mid-range and μ_max in every load state: the margin
  when each shows the predicted locking order, minus its magnitude (a negative number)
  when one does not;
- ``distance_m``, ``mfdd_m_per_s2``: the stop itself, the driver braking to the
  predicted limit over the build-up (with ABS when ``[braking] abs``);
- ``line_pressure_bar`` and the hydraulics: a stop at 80 % of the limit, the pressure
  scaled by the deceleration it actually gave (the rear pressure ratio by the force
  split it gave);
- ``fluid_volume_ratio`` and ``capsize_decel_g`` are statics with nothing to simulate
  (the rear wheels cannot lift before a lock below μ = a/h, beyond the schema's μ <= 2
  for any usual car): their closed forms are their verification.
"""

from __future__ import annotations

import math
from dataclasses import replace

import casadi as ca
import numpy as np

from ...axles import AXLES, AxleName
from ...dynamics import brake_balance as bb
from ...dynamics import brake_sizing as bs
from ...dynamics import braking_distance as bd
from ...dynamics import vehicle as vehicle_data
from ...dynamics.stop.brakes import (BrakeCommand, BrakeHardware, line_pressure_for_decel,
                                     with_share)
from ...dynamics.stop.equations import StopConditions
from ...dynamics.stop.simulate import LockTest, StopResult, lock_test, simulate_stop
from ...dynamics.tyre_longitudinal import MagicFormula
from ...dynamics.vehicle import AxleData, Vehicle
from ..context import Context
from ..paths import paths
from ..quantities import Quantity, register
from . import ride

KMH = 1 / 3.6
LENGTH_PER_WHEELBASE = 3.2 / 2.35      # seed 001: vehicle length over wheelbase (Eq. 25)
DEFAULT_DAMPING_RATIO = 0.3            # only when no damping is given anywhere
VERIFY_MU_SAMPLES = 3                  # lock tests across mu_range per load state
LOCK_TEST_KMH = 100.0                  # lowest start speed of a lock test


# -- the inputs ---------------------------------------------------------------------------
def _state(ctx, state):
    s = ctx.problem.state(state)
    return (ctx.input(paths.load_state(s).mass_kg),
            ctx.input(paths.load_state(s).front_fraction),
            ctx.input(paths.load_state(s).cg_height_mm) / 1000,
            ctx.input(paths.vehicle.wheelbase_mm) / 1000)


def _grade(ctx):
    return ca.atan(ctx.input(paths.braking.grade_pct) / 100)


def _balance(ctx, state, mu=None):
    """(share, μ, front fraction, h, L, grade) for the brake-balance functions."""
    _, ff, h, L = _state(ctx, state)
    mu = ctx.input(paths.braking.mu) if mu is None else mu
    return ctx.input(paths.brakes.front_share), mu, ff, h, L, _grade(ctx)


def _max_decel(ctx, state):
    return bb.max_decel_g(*_balance(ctx, state))


def _torque_per_pa(ctx, axle):
    """Brake torque per line pressure, one wheel (N·m/Pa), from the calliper sizing."""
    b = "brakes."
    return bs.torque_per_pressure(ctx.input(b + "pads_per_caliper"), ctx.input(b + "pad_mu"),
                                  ctx.input(f"{b}{axle}_pistons")
                                  * ctx.input(f"{b}{axle}_piston_area_mm2") * 1e-6,
                                  ctx.input(f"{b}{axle}_effective_radius_mm") / 1000)


def _wheel_torque(ctx, state, axle, decel_g):
    """Brake torque per wheel (N·m) for a steady stop at ``decel_g``: R·F_axle/2 plus
    the wheel's spin-down I_w·a/R."""
    share = ctx.input(paths.brakes.front_share)
    return bs.wheel_torque_for_decel(decel_g * bb.G,
                                     share if axle == AxleName.FRONT else 1 - share,
                                     _state(ctx, state)[0],
                                     ctx.input(paths.braking.rolling_radius_mm) / 1000,
                                     ctx.input(paths.braking.wheel_inertia_kg_m2))


def _line_pressure(ctx, state, axle=AxleName.FRONT):
    """Pressure (bar) at the callipers of ``axle`` at the predicted limit."""
    return _wheel_torque(ctx, state, axle, _max_decel(ctx, state)) \
        / _torque_per_pa(ctx, axle) / 1e5


def _stop_args(ctx):
    return (ctx.input(paths.braking.speed_kmh) * KMH, ctx.input(paths.braking.reaction_time_s),
            ctx.input(paths.braking.build_up_time_s), ctx.input(paths.brakes.time_constant_s))


def _distance(ctx, state):
    v, tr, tb, lag = _stop_args(ctx)
    return bd.stopping_distance(v, _max_decel(ctx, state) * bb.G, tr, tb, lag)


def _mfdd(ctx, state):
    v, tr, tb, lag = _stop_args(ctx)
    return bd.mfdd(v, _max_decel(ctx, state) * bb.G, tr, tb, lag)


def _margins(ctx, state):
    def one(s):
        share, _, ff, h, L, _ = _balance(ctx, s)
        return bb.front_lock_margin(share, ctx.input(paths.braking.mu_max), ff, h, L)
    states = [state] if state else list(ctx.problem.states)
    return ca.vertcat(*(one(s) for s in states))


# -- the stop simulation's vehicle, from the study ---------------------------------------
def _finite(x) -> bool:
    return x is not None and math.isfinite(x)


def _ride_rates(ctx, state, axle):
    """Per wheel (N/mm): (wheel rate, tyre rate) for the stop's ride rate (the two in
    series): [braking]'s ride rate as a whole (the tyre's not known apart), or the
    axle's kinematic wheel rate and its tyre rate (not known: NaN); None without
    either."""
    r = ctx.input(paths.braking[f"{axle}_ride_rate_N_per_mm"])
    if _finite(r):
        return r, math.nan
    if axle in ctx.problem.axles and _finite(ctx.input(paths.axle(axle).spring_rate_N_per_mm)):
        return float(ride.wheel_rate(ctx, axle, state)), ctx.input(
            paths.axle(axle).tyre_rate_N_per_mm)
    return None


def _damping(ctx, axle):
    d = ctx.input(paths.braking[f"{axle}_damping_N_s_per_m"])
    if _finite(d):
        return d
    if axle in ctx.problem.axles and _finite(ctx.input(paths.axle(axle).damping_N_s_per_m)):
        return ctx.input(paths.axle(axle).damping_N_s_per_m)
    return None


def _anti(ctx, state, axle, key, metric):
    v = ctx.input(paths.braking[key])
    if _finite(v):
        return v
    if axle in ctx.problem.axles:
        v = float(ctx.metric(axle, metric, 0.0, state))
        return v if _finite(v) else 0.0
    return 0.0


def stop_vehicle(ctx: Context, state) -> Vehicle:
    """The stop simulation's vehicle at a load state, from the study's inputs (numeric
    context). Ride rates: the ride set's wheel rate at the load state in series with
    the tyre (or [braking]'s). An axle without ride rate takes the other's (the steady
    loads, which decide the locking, do not depend on them); without any damping, a
    damping ratio of 0.3 of each axle's bounce."""
    m, ff, h, L = _state(ctx, state)
    share = ctx.input(paths.brakes.front_share)
    rates = {a: _ride_rates(ctx, state, a) for a in AXLES}
    damp = {a: _damping(ctx, a) for a in AXLES}
    for a in AXLES:
        rates[a] = rates[a] if rates[a] is not None else rates[a.other]
        damp[a] = damp[a] if damp[a] is not None else damp[a.other]
    if rates[AxleName.FRONT] is None:
        raise ValueError("no ride rate for the stop simulation")    # refused at load
    axles = {a: AxleData.from_study_units(wheel_rate_N_per_mm=rates[a][0],
                                          tyre_rate_N_per_mm=rates[a][1]) for a in AXLES}
    corner = {a: vehicle_data.axle_mass_kg(m, ff, a) / 2 for a in AXLES}
    c = {a: damp[a] if damp[a] is not None else
         2 * DEFAULT_DAMPING_RATIO * math.sqrt(axles[a].ride_rate_N_per_m * corner[a])
         for a in AXLES}
    iy = ctx.input(paths.load_state(ctx.problem.state(state)).pitch_inertia_kg_m2)
    if not _finite(iy):
        length = ctx.input(paths.vehicle.overall_length_mm)
        length = length if _finite(length) else LENGTH_PER_WHEELBASE * L * 1000
        iy = vehicle_data.pitch_inertia_kg_m2(m, L * 1000, length)
    slopes = vehicle_data.anti_slopes(
        _anti(ctx, state, AxleName.FRONT, "anti_dive_pct", "anti_dive_pct"),
        _anti(ctx, state, AxleName.REAR, "anti_lift_pct", "anti_lift_pct"), share, h, L)
    front, rear = (replace(axles[a], damping_N_s_per_m=c[a], anti_slope=t)
                   for a, t in zip(AXLES, slopes))
    return Vehicle(mass_kg=m, front_fraction=ff, cg_height_m=h, wheelbase_m=L,
                   front=front, rear=rear, pitch_inertia_kg_m2=iy,
                   wheel_radius_m=ctx.input(paths.braking.rolling_radius_mm) / 1000,
                   wheel_inertia_kg_m2=ctx.input(paths.braking.wheel_inertia_kg_m2),
                   drag_area_m2=ctx.input(paths.braking.drag_area_m2))


def stop_conditions(ctx: Context) -> StopConditions:
    """The stop's grade, air density and rolling resistance, from [braking]."""
    return StopConditions(grade=float(_grade(ctx)),
                          air_density=ctx.input(paths.braking.air_density_kg_per_m3),
                          rolling=ctx.input(paths.braking.rolling_resistance))


def stop_hardware(ctx: Context, vehicle) -> BrakeHardware:
    """Torque per pressure from the sizing (else the given coefficients, else seed 000's
    CarSim 650/320 N·m/MPa), the rear delivery ratio realising the front share."""
    k = {}
    for axle, default in zip(AXLES, (650.0, 320.0)):
        coeff = ctx.input(paths.brakes[f"{axle}_torque_N_m_per_MPa"])
        sized = float(_torque_per_pa(ctx, axle))           # NaN without the sizing
        k[axle] = sized if _finite(sized) else (coeff if _finite(coeff) else default) * 1e-6
    hw = BrakeHardware(k[AxleName.FRONT], k[AxleName.REAR], 1.0,
                       ctx.input(paths.brakes.time_constant_s))
    return with_share(vehicle, hw, ctx.input(paths.brakes.front_share))


def _tyre(ctx) -> MagicFormula:
    return MagicFormula(ctx.input(paths.braking.tyre_B), ctx.input(paths.braking.tyre_C),
                        ctx.input(paths.braking.tyre_E),
                        ctx.input(paths.braking.relaxation_length_mm) / 1000)


def _setup(ctx, state):
    v = stop_vehicle(ctx, state)
    return v, stop_hardware(ctx, v), _tyre(ctx), ctx.input(paths.brakes.front_share), \
        stop_conditions(ctx)


def lock_test_at(ctx: Context, state, mu) -> LockTest:
    """The lock test at a load state and friction, once per verification context. From
    the study's speed, or 100 km/h if that is lower (the lock must come before the stop;
    the quasi-static limit does not depend on speed)."""
    def build():
        v, hw, tyre, share, cond = _setup(ctx, state)
        j = float(bb.max_decel_g(share, mu, v.front_fraction, v.cg_height_m, v.wheelbase_m,
                                 cond.grade))
        speed = max(ctx.input(paths.braking.speed_kmh), LOCK_TEST_KMH) * KMH
        return replace(lock_test(v, hw, share, speed, float(mu), j, tyre, conditions=cond),
                       result=None)
    return ctx.memo(("braking.lock", ctx.problem.state(state), float(mu)), build)


def stop_at(ctx: Context, state, fraction=1.0) -> StopResult:
    """The study's stop, the driver asking for ``fraction`` of the predicted limit (its
    tyres' part: the grade's is gravity's), once per verification context."""
    def build():
        v, hw, tyre, share, cond = _setup(ctx, state)
        speed, t_r, t_b, _ = _stop_args(ctx)
        j = float(_max_decel(ctx, state)) * fraction
        p = line_pressure_for_decel(j - math.sin(cond.grade), share, v, hw)
        cmd = BrakeCommand(pressure=p, reaction_time=t_r, build_up_time=t_b,
                           abs=ctx.input(paths.braking.abs) > 0.5)
        return simulate_stop(v, hw, cmd, speed, ctx.input(paths.braking.mu), tyre,
                             conditions=cond)
    return ctx.memo(("braking.stop", ctx.problem.state(state), fraction), build)


# -- verifications ------------------------------------------------------------------------
def _verify_max_decel(ctx, axle, state, z):
    return lock_test_at(ctx, state, ctx.input(paths.braking.mu)).decel_g


def _verify_efficiency(ctx, axle, state, z):
    return _verify_max_decel(ctx, axle, state, z) / \
        float(bb.ideal_decel_g(ctx.input(paths.braking.mu), _grade(ctx)))


def _verify_margin(ctx, axle, state, z):
    lo, hi = ctx.input(paths.braking.mu_min), ctx.input(paths.braking.mu_max)
    out = []
    for s in ([state] if state else list(ctx.problem.states)):
        share, _, ff, h, L, _ = _balance(ctx, s)
        margin = float(bb.front_lock_margin(share, hi, ff, h, L))
        for mu in np.linspace(lo, hi, VERIFY_MU_SAMPLES if hi > lo else 1):
            m_mu = float(bb.front_lock_margin(share, mu, ff, h, L))
            seen = lock_test_at(ctx, s, mu).axle
            if seen != (AxleName.FRONT if m_mu >= 0 else AxleName.REAR):
                margin = -abs(margin) if margin != 0 else -1e-3
                break
        out.append(margin)
    return min(out)


def _verify_distance(ctx, axle, state, z):
    return stop_at(ctx, state).distance


def _verify_mfdd(ctx, axle, state, z):
    r = stop_at(ctx, state)
    return bd.mfdd_from_trace(r.speed / KMH, r.states["s"], ctx.input(paths.braking.speed_kmh))


def _pressure_factor(ctx, state):
    """Simulated / predicted pressure for the same deceleration, from a stop at 80 % of
    the limit (the pressure is commanded; the deceleration is what the simulation gave,
    read where the speed has halved)."""
    r = stop_at(ctx, state, 0.8)
    j_pred = 0.8 * float(_max_decel(ctx, state))
    v0 = ctx.input(paths.braking.speed_kmh) * KMH
    j_sim = float(np.interp(-0.5 * v0, -r.speed, r.decel_g))
    return j_pred / j_sim


def _verify_pressure(axle):
    def f(ctx, _, state, z):
        return float(_line_pressure(ctx, state, axle)) * _pressure_factor(ctx, state)
    return f


def _bore(ctx, state, pressure_bar):
    b = "brakes."
    return bs.master_cylinder_bore(pressure_bar * 1e5, ctx.input(b + "pedal_force_N"),
                                   ctx.input(b + "pedal_ratio"),
                                   ctx.input(b + "booster_gain")) * 1000


def _pedal(ctx, state, pressure_bar):
    b = "brakes."
    return bs.pedal_force(pressure_bar * 1e5, ctx.input(b + "master_cylinder_bore_mm") / 1000,
                          ctx.input(b + "pedal_ratio"), ctx.input(b + "booster_gain"))


def _fluid_ratio(ctx, axle, state, z):
    b = "brakes."
    area = {a: ctx.input(f"{b}{a}_pistons") * ctx.input(f"{b}{a}_piston_area_mm2") * 1e-6
            for a in AXLES}
    dv_p = bs.caliper_volume(ctx.input(b + "caliper_clearance_mm") / 1000, area[AxleName.FRONT],
                             area[AxleName.REAR])
    dv_mc = bs.master_cylinder_volume(ctx.input(b + "master_cylinder_bore_mm") / 1000,
                                      ctx.input(b + "pedal_travel_mm") / 1000,
                                      ctx.input(b + "pedal_ratio"))
    return dv_mc / dv_p


def _rear_ratio(ctx, axle, state, z):
    return _line_pressure(ctx, state, AxleName.REAR) / _line_pressure(ctx, state)


def _verify_rear_ratio(ctx, axle, state, z):
    """The rear pressure ratio the simulated callipers needed for the share: the one set
    (from the sizing) scaled by how far the simulated rear/front force ratio at 80 % of
    the limit is from (1-β)/β (the rear force is proportional to its pressure)."""
    r = stop_at(ctx, state, 0.8)
    share = ctx.input(paths.brakes.front_share)
    v0 = ctx.input(paths.braking.speed_kmh) * KMH
    f1, f2 = (float(np.interp(-0.5 * v0, -r.speed, r.outputs[k])) for k in ("fx_f", "fx_r"))
    hw = stop_hardware(ctx, stop_vehicle(ctx, state))
    return hw.rear_ratio * (1 - share) / share * f1 / f2


def _capsize(ctx, axle, state, z):
    return bb.capsize_decel_g(*_state(ctx, state)[1:], _grade(ctx))


def _as_float(fn):
    """The closed form as its own verification (statics with no simulation to run),
    as a number."""
    return lambda ctx, axle, state, z: float(fn(ctx, axle, state, z))


# -- what each needs ----------------------------------------------------------------------
def _needs_stop(axle, state):
    return [paths.load_state(state).mass_kg, paths.load_state(state).front_fraction,
            paths.load_state(state).cg_height_mm, paths.vehicle.wheelbase_mm,
            paths.brakes.front_share, paths.braking.mu, paths.braking.speed_kmh]


def _sizing(*axles):
    def needs(axle, state):
        out = _needs_stop(axle, state) + [paths.brakes.pad_mu]
        for a in axles:
            out += [paths.brakes[f"{a}_piston_area_mm2"], paths.brakes[f"{a}_effective_radius_mm"]]
        return out
    return needs


def _plus(needs, *paths):
    return lambda axle, state: needs(axle, state) + list(paths)


_SIZED = _sizing(AxleName.FRONT)
_PEDAL = (paths.brakes.pedal_force_N, paths.brakes.pedal_ratio)
_FLUID = (paths.brakes.front_piston_area_mm2, paths.brakes.rear_piston_area_mm2,
          paths.brakes.caliper_clearance_mm, paths.brakes.master_cylinder_bore_mm,
          paths.brakes.pedal_travel_mm, paths.brakes.pedal_ratio)

for _q in (
    Quantity("braking.max_decel_g", "g", "deceleration at braking.mu before the first axle "
             "locks", lambda ctx, axle, state, z: _max_decel(ctx, state),
             verify=_verify_max_decel, needs=_needs_stop),
    Quantity("braking.front_lock_margin", "-", "front share minus the ideal share at the "
             "top of mu_range: >= 0 when the front axle locks first for every μ in the range "
             "(every load state unless one is named)",
             lambda ctx, axle, state, z: _margins(ctx, state), verify=_verify_margin,
             needs=_needs_stop, parts="smallest"),
    Quantity("braking.distance_m", "m", "stopping distance from speed_kmh: reaction, linear "
             "build-up (and lag), then max_decel_g", lambda ctx, axle, state, z:
             _distance(ctx, state), verify=_verify_distance, needs=_needs_stop),
    Quantity("braking.efficiency", "-", "braking efficiency: max_decel over the ideal "
             "μ·cos α + sin α", lambda ctx, axle, state, z:
             bb.braking_efficiency(*_balance(ctx, state)), verify=_verify_efficiency,
             needs=_needs_stop),
    Quantity("braking.mfdd_m_per_s2", "m/s^2", "mean fully developed deceleration, ECE "
             "R13-H Annex 4", lambda ctx, axle, state, z: _mfdd(ctx, state),
             verify=_verify_mfdd, needs=_needs_stop),
    Quantity("braking.line_pressure_bar", "bar", "front line pressure at the predicted "
             "limit", lambda ctx, axle, state, z: _line_pressure(ctx, state),
             verify=_verify_pressure(AxleName.FRONT), needs=_SIZED),
    Quantity("braking.rear_line_pressure_bar", "bar", "rear calliper pressure at the "
             "predicted limit",
             lambda ctx, axle, state, z: _line_pressure(ctx, state, AxleName.REAR),
             verify=_verify_pressure(AxleName.REAR), needs=_sizing(*AXLES)),
    Quantity("braking.rear_pressure_ratio", "-", "rear calliper pressure over the line's "
             "for the front share (a proportioning valve gives <= 1; any deceleration)",
             _rear_ratio, verify=_verify_rear_ratio, needs=_sizing(*AXLES)),
    Quantity("braking.master_cylinder_bore_mm", "mm", "master-cylinder bore giving the "
             "line pressure from the pedal force and leverage",
             lambda ctx, axle, state, z: _bore(ctx, state, _line_pressure(ctx, state)),
             verify=lambda ctx, axle, state, z: float(_bore(
                 ctx, state, _verify_pressure(AxleName.FRONT)(ctx, axle, state, z))),
             needs=_plus(_SIZED, *_PEDAL)),
    Quantity("braking.pedal_force_N", "N", "pedal force for the line pressure with the "
             "given master cylinder", lambda ctx, axle, state, z:
             _pedal(ctx, state, _line_pressure(ctx, state)),
             verify=lambda ctx, axle, state, z: float(_pedal(
                 ctx, state, _verify_pressure(AxleName.FRONT)(ctx, axle, state, z))),
             needs=_plus(_SIZED, paths.brakes.master_cylinder_bore_mm, paths.brakes.pedal_ratio)),
    Quantity("braking.fluid_volume_ratio", "-", "master-cylinder stroke volume over the "
             "callipers' take-up (>= 1 needed)", _fluid_ratio, verify=_as_float(_fluid_ratio),
             independent=False, needs=lambda axle, state: list(_FLUID)),
    Quantity("braking.capsize_decel_g", "g", "deceleration at which the rear wheels lift "
             "off", _capsize, verify=_as_float(_capsize), independent=False,
             needs=lambda axle, state: [paths.load_state(state).front_fraction,
                                        paths.load_state(state).cg_height_mm,
                                        paths.vehicle.wheelbase_mm, paths.braking.grade_pct]),
):
    register(_q)
