"""Events at constant speed: step steer (ISO 7401), ramp steer (ISO 4138-style, steer
vs lateral acceleration) and the ISO 3888-2 double lane change with the preview driver."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ...errors import InputError
from ..springs import G
from .params import HandlingVehicle
from .simulate import Driver, Path, Run, simulate


# -- step steer -------------------------------------------------------------------------
NO_PEAK = 0.005        # an overshoot below this is a monotone response: no peak time
@dataclass(frozen=True)
class StepResponse:
    """ISO 7401 measures of one signal: the steady state (the mean over the last 0.5 s),
    the response time (first reaching 90 % of the steady state, from the instant the
    steering reached 50 % of its step), the peak response time (the peak of the same
    sign, from that instant; NaN when the overshoot is below :data:`NO_PEAK`: a response
    that creeps up to its steady state has no peak), the overshoot (peak −
    steady)/steady (fraction)."""

    steady: float
    response_time_s: float
    peak_response_time_s: float
    overshoot: float


def step_measures(t: np.ndarray, s: np.ndarray, t50: float, tail_s: float = 0.5) -> StepResponse:
    """The :class:`StepResponse` of ``s`` over ``t``; the 90 % crossing interpolated
    linearly between samples."""
    steady = float(np.mean(s[t >= t[-1] - tail_s]))
    sign = math.copysign(1.0, steady)
    z = sign * s / abs(steady)
    after = np.nonzero((z >= 0.9) & (t >= t50 - 1e-12))[0] if steady else np.array([], int)
    if after.size == 0:
        return StepResponse(steady, math.nan, math.nan, math.nan)
    k = after[0]
    if k > 0 and z[k - 1] < 0.9:
        t90 = t[k - 1] + (0.9 - z[k - 1]) / (z[k] - z[k - 1]) * (t[k] - t[k - 1])
    else:
        t90 = t[k]
    kp = int(np.argmax(z))
    over = float(z[kp] - 1.0)
    # a response that only creeps up to its steady state has no peak to time
    peak = float(t[kp] - t50) if over >= NO_PEAK else math.nan
    return StepResponse(steady, float(t90 - t50), peak, over)


@dataclass(frozen=True)
class StepSteer:
    """A step steer's results: measures of yaw rate, lateral acceleration and roll;
    steady gains per rad of steering-wheel angle: yaw rate (1/s), lateral acceleration
    (m/s² per rad); the run."""

    yaw_rate: StepResponse
    lateral_acceleration: StepResponse
    roll: StepResponse
    yaw_rate_gain_per_s: float
    lateral_acceleration_gain: float
    run: Run


def step_steer(vehicle: HandlingVehicle, speed_m_s: float, steer_sw_rad: float,
               rate_rad_s: float = math.radians(200.0), start_s: float = 0.5,
               duration_s: float = 4.0) -> StepSteer:
    """ISO 7401 step steer: the steering wheel ramped at ``rate`` (seed 001: 200 deg/s)
    from ``start_s`` to ``steer_sw_rad`` and held for ``duration_s`` after the start."""
    ramp = abs(steer_sw_rad) / rate_rad_s

    def steer(t):
        return steer_sw_rad * np.clip((t - start_s) / ramp, 0.0, 1.0)
    run = simulate(vehicle, speed_m_s, start_s + duration_s, steer=steer)
    t50 = start_s + ramp / 2
    yaw = step_measures(run.t, run["r"], t50)
    ay = step_measures(run.t, run["ay"], t50)
    roll = step_measures(run.t, run["phi"], t50)
    return StepSteer(yaw, ay, roll, yaw.steady / steer_sw_rad, ay.steady / steer_sw_rad, run)


# -- ramp steer -------------------------------------------------------------------------
@dataclass(frozen=True)
class RampSteer:
    """Steer vs lateral acceleration: the front road-wheel angle from the steering
    (the two front wheels' mean through the rack, roll and compliance steer apart)
    beyond the Ackermann angle L·r/U, fitted linearly against a_y over the
    fit range: the understeer gradient (rad per m/s², and deg/g); over the same range
    the gradients of the body sideslip at the CG, atan(v_y/U) (positive = velocity
    left of the heading), and of the roll angle (rad per m/s²); the run."""

    understeer_rad_per_m_s2: float
    sideslip_rad_per_m_s2: float
    roll_rad_per_m_s2: float
    fit_range_m_s2: tuple[float, float]
    run: Run

    @property
    def understeer_deg_per_g(self) -> float:
        return math.degrees(self.understeer_rad_per_m_s2) * G


RAMP_AY_RATE = 0.075   # m/s² per s: the ramp's rise in a_y (reaches 0.3 m/s² in 4 s)
RAMP_PROBE_S = 3.0     # the probe run that measures the car's steer gain


def ramp_steer(vehicle: HandlingVehicle, speed_m_s: float,
               fit_range_m_s2: tuple[float, float] = (0.3, 1.2)) -> RampSteer:
    """Constant-speed ramp steer from straight running; each gradient is the linear
    term of c0 + k1·a_y + k3·a_y³ fitted where a_y lies in ``fit_range``. The constant
    takes the ramp's lag (steer = a_y/gain + rate·τ once the start's transient has
    decayed: it shifts the line, not its slope), the cubic the tyres' and the loads'
    curvature. The start's transient must have decayed in the fit range: a car near its
    critical speed has a slow yaw mode (seed 001's minicar at 80 km/h: ~1 s). So a
    probe (1 deg/s of steering wheel for RAMP_PROBE_S) measures the car's lateral
    acceleration per steering-wheel angle, and the ramp's rate is set from it for a_y to
    rise at RAMP_AY_RATE: the range's start is reached after a few seconds."""
    lo, hi = fit_range_m_s2
    probe = simulate(vehicle, speed_m_s, RAMP_PROBE_S, steer=lambda t: math.radians(1.0) * t)
    gain = probe["ay"][-1] / probe["delta_sw"][-1]
    if not gain > 0:
        raise InputError("the ramp steer's probe turned the car the wrong way (unstable)",
                         key="handling.speed_kmh")
    rate = RAMP_AY_RATE / gain
    run = simulate(vehicle, speed_m_s, 1.15 * hi / RAMP_AY_RATE, steer=lambda t: rate * t)
    ay = run["ay"]
    top = np.nonzero(ay >= hi)[0]
    end = top[0] if top.size else ay.size
    sel = (ay >= lo) & (np.arange(ay.size) < end)
    if sel.sum() < 10 or ay.max() < 0.5 * (lo + hi):
        raise InputError("the ramp does not reach the fit range of lateral acceleration",
                         key="fit_range_m_s2")
    excess = run["steer_f"] - vehicle.wheelbase_m * run["r"] / speed_m_s
    A = np.column_stack([np.ones(sel.sum()), ay[sel], ay[sel] ** 3])

    def slope(y):
        return float(np.linalg.lstsq(A, y[sel], rcond=None)[0][1])
    return RampSteer(slope(excess), slope(run["beta"]), slope(run["phi"]), fit_range_m_s2, run)


# -- ISO 3888-2 -------------------------------------------------------------------------
@dataclass(frozen=True)
class Lane:
    """A section of the course: x from ``x0`` to ``x1``, between ``y_right`` and
    ``y_left`` (m; y positive left); lanes without cones (the free sections) are not
    listed."""

    x0: float
    x1: float
    y_right: float
    y_left: float


def iso3888_2_lanes(width_m: float) -> tuple[Lane, Lane, Lane]:
    """ISO 3888-2 (the notes' standards.md): entry 12 m wide 1.1·w + 0.25, 13.5 m free,
    avoidance lane 11 m wide w + 1 whose right edge is 1 m left of the entry lane's left
    edge, 12.5 m free, exit 12 m wide 1.3·w + 0.25 but at least 3 m. The exit's right
    edge is on the entry's (the usual drawing of the standard; unverified), y = 0 on
    the entry lane's centre line."""
    w1 = 1.1 * width_m + 0.25
    w3 = width_m + 1.0
    w5 = max(1.3 * width_m + 0.25, 3.0)
    return (Lane(0.0, 12.0, -w1 / 2, w1 / 2),
            Lane(25.5, 36.5, w1 / 2 + 1.0, w1 / 2 + 1.0 + w3),
            Lane(49.0, 61.0, -w1 / 2, -w1 / 2 + w5))


def cones(lanes, spacing_m: float = 3.0) -> np.ndarray:
    """Cone positions (N×2): both edges of each lane, from its start to its end at
    most ``spacing_m`` apart (the standard fixes the lanes, not every cone; an
    assumption)."""
    out = []
    for ln in lanes:
        n = max(2, math.ceil((ln.x1 - ln.x0) / spacing_m) + 1)
        for x in np.linspace(ln.x0, ln.x1, n):
            out += [(x, ln.y_right), (x, ln.y_left)]
    return np.array(out)


def iso3888_2_path(width_m: float) -> Path:
    """The driver's reference through the ISO 3888-2 lanes: two least-curvature
    S-curves (:func:`.simulate.path_y`) placed so that the car's centre line keeps
    0.1 m inside the entry lane's right edge, 0.2 m inside the avoidance lane's right
    edge and 0.8 m inside the exit lane's right edge (half the width in from each), the
    first from 5.2 m before the entry lane's end to 3.3 m into the avoidance lane, the
    second from 2.5 m before the avoidance lane's end to 5 m into the exit lane. Chosen
    by hand for the least lateral acceleration that clears the cones with a 3.2 m car;
    not optimised."""
    entry, avoid, exit_ = iso3888_2_lanes(width_m)
    y1 = entry.y_right + width_m / 2 + 0.1
    y3 = avoid.y_right + width_m / 2 + 0.2
    y5 = exit_.y_right + width_m / 2 + 0.8
    return Path(y1, ((entry.x1 - 5.2, avoid.x0 + 3.3, y3 - y1),
                     (avoid.x1 - 2.5, exit_.x0 + 5.0, y5 - y3)))


def body_hits(run: Run, cone_xy: np.ndarray, width_m: float, length_m: float,
              front_overhang_m: float, a_m: float) -> np.ndarray:
    """Which cones the body's plan rectangle (``width`` × ``length``, its front
    ``front_overhang`` ahead of the front axle, the CG ``a`` behind that) covers at any
    sample of the run; a boolean per cone."""
    X, Y, psi = run["X"], run["Y"], run["psi"]
    front = a_m + front_overhang_m
    rear = length_m - front
    c, s = np.cos(psi)[:, None], np.sin(psi)[:, None]
    dx = cone_xy[None, :, 0] - X[:, None]
    dy = cone_xy[None, :, 1] - Y[:, None]
    lon = c * dx + s * dy
    lat = -s * dx + c * dy
    inside = (lon <= front) & (lon >= -rear) & (np.abs(lat) <= width_m / 2)
    return inside.any(axis=0)


#: the drivers a lane change tries, in order, until one clears the cones: the
#: standard's test is passed by a valid run, and a test driver adapts preview and gain
#: to the car (a car that cannot pass gets all of them, the best reported)
DRIVERS = tuple(Driver(preview_time_s=t, gain=g) for t, g in (
    (0.35, 1.0), (0.30, 0.8), (0.30, 1.0), (0.40, 1.0), (0.35, 0.8), (0.35, 1.2),
    (0.30, 1.2), (0.40, 0.8), (0.25, 0.8)))


@dataclass(frozen=True)
class LaneChange:
    """The lane change: how many cones the body touched (and which), the peaks of yaw
    rate (rad/s) and lateral acceleration (m/s²), the lanes, cones and the run (its
    path: run["X"], run["Y"]); the driver of that run and how many were tried."""

    cones_hit: int
    hit: np.ndarray
    peak_yaw_rate: float
    peak_lateral_acceleration: float
    lanes: tuple[Lane, ...]
    cones: np.ndarray
    run: Run
    driver: Driver = Driver()
    attempts: int = 1


def lane_change(vehicle: HandlingVehicle, speed_m_s: float, width_m: float,
                length_m: float, front_overhang_m: float,
                drivers: tuple[Driver, ...] = DRIVERS, run_in_m: float = 30.0,
                duration_s: float = 10.0) -> LaneChange:
    """The ISO 3888-2 double lane change at constant speed, the car starting ``run_in``
    before the entry lane on its reference line, heading straight, a driver
    (:class:`.simulate.Driver`) following :func:`iso3888_2_path`: the first of
    ``drivers`` whose run clears the cones, or the run with the fewest hits (then the
    lowest peak lateral acceleration) when none does."""
    lanes = iso3888_2_lanes(width_m)
    path = iso3888_2_path(width_m)
    x0 = np.zeros(11)
    x0[8], x0[9] = -run_in_m, path.y0
    cone_xy = cones(lanes)
    best = None
    for k, driver in enumerate(drivers, start=1):
        run = simulate(vehicle, speed_m_s, duration_s, driver=driver, path=path, x0=x0)
        hit = body_hits(run, cone_xy, width_m, length_m, front_overhang_m, vehicle.a)
        out = LaneChange(int(hit.sum()), hit, float(np.max(np.abs(run["r"]))),
                         float(np.max(np.abs(run["ay"]))), lanes, cone_xy, run, driver, k)
        if best is None or (out.cones_hit, out.peak_lateral_acceleration) < (
                best.cones_hit, best.peak_lateral_acceleration):
            best = out
        if out.cones_hit == 0:
            break
    return replace(best, attempts=k)
