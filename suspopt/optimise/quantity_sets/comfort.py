"""Ride comfort on a road (``[ride]``): ISO 2631-1 weighted acceleration at the driver,
suspension travel and dynamic tyre load RMS on an ISO 8608 road at a speed, per load
state; the full vehicle's modes and its run over the speed bump.

In the NLP the RMS values are the 7-DOF (8 with a seat) model's spectral integrals
(:func:`suspopt.dynamics.full_car.frequency_response.spectral_rms`, CasADi
expressions of the rates, masses and kinematics); the verification runs the same
vehicle in the time domain over a seeded random realisation of the road (statistical:
the two agree to a few per cent for the default minute of road), and the bump run and
the modes are analysis outputs.
"""

from __future__ import annotations

import numpy as np

from ...axles import AXLES, AxleName
from ...dynamics import vehicle
from ...dynamics.full_car.frequency_response import spectral_rms
from ...dynamics.full_car.modal import mode_of_kind, modes
from ...dynamics.full_car.time_response import bump_response, random_road_response
from ...dynamics.road import SpeedBump
from ...dynamics.vehicle import AxleData, Seat, Vehicle
from ...errors import InputError
from ..context import Context
from ..paths import paths
from ..quantities import Quantity, register
from . import ride

SKIP_S = 2.0           # the random-road run's start-up, left out of its statistics
#: the random-road run's sampling spread against the spectral value: a minute of road
#: keeps RMS estimates within about 5 % (tests: 0.3-4.7 % over seeds)
STATISTICAL = 0.05
CORNER = dict(zip(AXLES, (0, 2)))                # the left corner of each axle


def _frequencies(ctx) -> int:
    return ctx.problem.settings.get("ride", {}).get("frequencies", 240)


def _inertias(ctx, s, track_mm):
    """Given, or seed 001's empirical formulas (whole vehicle) from the roof height and
    the overall length."""
    pre = paths.load_state(s)
    m = ctx.input(pre.mass_kg)
    for name, needs in (("roll", paths.vehicle.roof_height_mm),
                        ("pitch", paths.vehicle.overall_length_mm)):
        inertia = pre[f"{name}_inertia_kg_m2"]
        if not (ride._given(ctx, inertia) or ride._given(ctx, needs)):
            raise InputError(f"the ride model needs {inertia} or {needs} "
                             "(seed 001's empirical inertia)", key=inertia)
    if ride._given(ctx, pre.roll_inertia_kg_m2):
        ixx = ctx.input(pre.roll_inertia_kg_m2)
    else:
        ixx = vehicle.roll_inertia_kg_m2(m, ctx.input(paths.vehicle.roof_height_mm),
                                         ctx.input(pre.cg_height_mm), track_mm)
    if ride._given(ctx, pre.pitch_inertia_kg_m2):
        iyy = ctx.input(pre.pitch_inertia_kg_m2)
    else:
        iyy = vehicle.pitch_inertia_kg_m2(m, ctx.input(paths.vehicle.wheelbase_mm),
                                          ctx.input(paths.vehicle.overall_length_mm))
    return ixx, iyy


def vehicle_of(ctx: Context, state) -> Vehicle:
    """The study's vehicle at a load state, the ride model's record: masses, CG,
    inertias and per-axle rates, tracks, bars (and HIS) and roll centres from the
    kinematics, the driver's place and seat."""
    s = ctx.problem.state(state)

    def axle(a):
        return AxleData.from_study_units(
            track_mm=ride._track(ctx, a),
            unsprung_mass_kg=ctx.input(paths.axle(a).unsprung_mass_kg),
            wheel_rate_N_per_mm=ride.wheel_rate(ctx, a, state),
            tyre_rate_N_per_mm=ctx.input(paths.axle(a).tyre_rate_N_per_mm),
            damping_N_s_per_m=ctx.input(paths.axle(a).damping_N_s_per_m),
            bar_N_m_per_deg=ride.bar_stiffness(ctx, a) + ride._his_rates(ctx, a)[1],
            rc_height_mm=ctx.metric(a, "rc_height_mm", 0.0, ""),
            loaded_radius_mm=ctx.input(paths.axle(a).loaded_radius_mm))
    front, rear = (axle(a) for a in AXLES)
    ixx, iyy = _inertias(ctx, s, ride._track(ctx, AxleName.FRONT))
    x, y = ctx.input(paths.ride.driver_x_mm) / 1000, ctx.input(paths.ride.driver_y_mm) / 1000
    seat = None
    if ride._given(ctx, paths.ride.seat.mass_kg):
        seat = Seat(ctx.input(paths.ride.seat.mass_kg),
                    ctx.input(paths.ride.seat.stiffness_N_per_m),
                    ctx.input(paths.ride.seat.damping_N_s_per_m), x, y)
    return Vehicle.from_study_units(
        mass_kg=ctx.input(paths.load_state(s).mass_kg),
        front_fraction=ctx.input(paths.load_state(s).front_fraction),
        cg_height_mm=ctx.input(paths.load_state(s).cg_height_mm),
        wheelbase_mm=ctx.input(paths.vehicle.wheelbase_mm), front=front, rear=rear,
        roll_inertia_kg_m2=ixx, pitch_inertia_kg_m2=iyy, seat=seat, driver_x_m=x,
        driver_y_m=y)


def _spectral(ctx, state):
    s = ctx.problem.state(state)
    return ctx.memo(("ride_spectral", s), lambda: spectral_rms(
        vehicle_of(ctx, state), ctx.input(paths.ride.speed_kmh) / 3.6,
        ctx.input(paths.ride.road_gd_n0_m3), np.geomspace(0.3, 40.0, _frequencies(ctx))))


def _random_run(ctx, state):
    s = ctx.problem.state(state)
    return ctx.memo(("ride_random_road", s), lambda: random_road_response(
        vehicle_of(ctx, state), ctx.input(paths.ride.speed_kmh),
        ctx.input(paths.ride.road_gd_n0_m3), seed=int(_seed(ctx)),
        t_end_s=ctx.input(paths.ride.duration_s), comfort_skip_s=SKIP_S))


def _seed(ctx) -> int:
    return ctx.problem.settings.get("ride", {}).get("seed", 0)


def _run_std(run, column, k):
    keep = run.t_s >= SKIP_S
    return float(np.std(getattr(run, column)[keep, k]))


def _bump_run(ctx, state):
    s = ctx.problem.state(state)
    bump = SpeedBump(length_m=ctx.input(paths.ride.bump.length_mm) / 1000,
                     height_m=ctx.input(paths.ride.bump.height_mm) / 1000)
    speed = ctx.input(paths.ride.bump.speed_kmh)
    t_end = max(4.0, (ctx.input(paths.vehicle.wheelbase_mm) / 1000 + bump.length_m) / (
        speed / 3.6) + 3.0)
    return ctx.memo(("ride_bump", s), lambda: bump_response(
        vehicle_of(ctx, state), speed, bump, t_end_s=t_end))


def _mode(ctx, state, kind):
    s = ctx.problem.state(state)
    ms = ctx.memo(("ride_modes", s), lambda: modes(vehicle_of(ctx, state)))
    return mode_of_kind(ms, kind).natural_frequency_hz


_VEHICLE = ("unsprung_mass_kg", "spring_rate_N_per_mm", "tyre_rate_N_per_mm",
            "damping_N_s_per_m")


def _needs(axle, state):
    out = [paths.axle(a)[k] for a in AXLES for k in _VEHICLE]
    out += [paths.load_state(state).mass_kg, paths.vehicle.wheelbase_mm, paths.ride.speed_kmh]
    return out


register(Quantity(
    "ride.weighted_rms_m_s2", "m/s2",
    "ISO 2631-1 Wk-weighted RMS vertical acceleration at the driver on the [ride] road "
    "(full-car spectral integral; verified by the time-domain run on a random road)",
    lambda ctx, axle, state, z: _spectral(ctx, state)["driver_aw"],
    verify=lambda ctx, axle, state, z: _random_run(ctx, state).driver_aw_m_s2,
    needs=_needs, verify_rel_tol=STATISTICAL,
    costly_hessian=True))
register(Quantity(
    "{axle}.suspension_travel_rms_mm", "mm",
    "RMS suspension travel of a corner on the [ride] road (verified in the time domain)",
    lambda ctx, axle, state, z: 1000 * _spectral(ctx, state)["travel"][CORNER[axle]],
    verify=lambda ctx, axle, state, z: 1000 * _run_std(_random_run(ctx, state), "travel_m",
                                                      CORNER[axle]),
    needs=_needs, verify_rel_tol=STATISTICAL,
    costly_hessian=True))
register(Quantity(
    "{axle}.tyre_load_rms_N", "N",
    "RMS dynamic tyre load of a corner on the [ride] road (verified in the time domain)",
    lambda ctx, axle, state, z: _spectral(ctx, state)["tyre_load"][CORNER[axle]],
    verify=lambda ctx, axle, state, z: _run_std(_random_run(ctx, state), "tyre_load_N",
                                                CORNER[axle]),
    needs=_needs, verify_rel_tol=STATISTICAL,
    costly_hessian=True))
register(Quantity(
    "ride.bump_peak_accel_m_s2", "m/s2",
    "largest driver vertical acceleration over the [ride.bump] speed bump (7-DOF time "
    "domain)", lambda ctx, axle, state, z: _bump_run(ctx, state).peak("driver_acc_m_s2"),
    target=False, needs=_needs))
for _kind in ("heave", "pitch", "roll"):
    register(Quantity(
        f"ride.{_kind}_frequency_hz", "Hz", f"the full vehicle's {_kind} mode (7-DOF modal "
        "analysis)", lambda ctx, axle, state, z, k=_kind: _mode(ctx, state, k),
        target=False, needs=_needs))
