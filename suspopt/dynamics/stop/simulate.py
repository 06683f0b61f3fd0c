"""The stop integrated to rest: fixed-step RK4 with the ABS update, compiled and
repeated with ``mapaccum``, the last step cut to v = 0; and the lock test (a slowly
rising pressure until a wheel locks)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache

import casadi as ca
import numpy as np

from ...axles import AXLES, AxleName
from ...kinematics.compiled import compiled
from ..brake_balance import G
from ..tyre_longitudinal import DRY, MagicFormula
from ..vehicle import Vehicle
from .brakes import BrakeCommand, BrakeHardware, line_pressure_for_decel
from .equations import (ABS_MIN_SPEED, DT, LOCK_MIN_SPEED, LOCK_SLIP, N_STATE, P_NAMES,
                        STATE_NAMES, Y_NAMES, StopConditions, params_vector, rhs_function)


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
    P = ca.SX.sym("P", len(P_NAMES))
    return ca.Function("stop_step", [X, P], list(_step(X, P, DT)))


@lru_cache(maxsize=1)
def partial_step_function() -> ca.Function:
    """One step of a given length h <= DT (the last, to the stop): (X, P, h) -> X."""
    X = ca.SX.sym("X", N_STATE + 6)
    P = ca.SX.sym("P", len(P_NAMES))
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


def simulate_stop(vehicle: Vehicle, brakes: BrakeHardware, cmd: BrakeCommand,
                  speed: float, mu: float, tyre: MagicFormula = DRY,
                  t_end: float | None = None, stop_at_lock: bool = False,
                  conditions: StopConditions = StopConditions()) -> StopResult:
    """Simulate a stop from ``speed`` (m/s) on friction ``mu`` to rest; ``t_end``
    defaults to a horizon long enough to stop at a third of the friction.
    ``stop_at_lock``: end the run once a wheel has locked."""
    if t_end is None:
        t_end = cmd.reaction_time + cmd.build_up_time + cmd.hold_time + \
            5 * brakes.time_constant + speed / (max(mu, 0.05) * G / 3) + 0.5
    P = params_vector(vehicle, brakes, tyre, mu, cmd, conditions)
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


def initial_state(vehicle: Vehicle, speed: float, cmd: BrakeCommand) -> np.ndarray:
    x0 = np.zeros(N_STATE + 6)
    x0[1] = speed
    x0[6] = x0[7] = speed / vehicle.wheel_radius_m
    x0[N_STATE + 3] = 1.0 if cmd.abs else 0.0
    x0[N_STATE + 4], x0[N_STATE + 5] = cmd.abs_slip_high, cmd.abs_slip_low
    return x0


def _result(Xs: np.ndarray, Ys: np.ndarray, vehicle: Vehicle,
            stopped: bool) -> StopResult:
    states = {k: Xs[i] for i, k in enumerate(STATE_NAMES)}
    t = Xs[N_STATE + 2]
    outputs = {k: Ys[i] for i, k in enumerate(Y_NAMES)}
    distance = float(states["s"][-1]) if stopped else math.nan
    stop_time = float(t[-1]) if stopped else math.nan
    locks = {}
    for axle in AXLES:
        slip = outputs[f"slip_{axle[0]}"]
        hit = np.nonzero((slip > LOCK_SLIP) & (states["v"] > LOCK_MIN_SPEED))[0]
        if hit.size:
            locks[axle] = float(t[hit[0]])
    return StopResult(t, states, outputs, distance, stop_time, locks, mass=vehicle.mass_kg)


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


def lock_test(vehicle: Vehicle, brakes: BrakeHardware, share: float, speed: float,
              mu: float, expected_decel_g: float, tyre: MagicFormula = DRY,
              start: float = 0.85, rate: float = 0.15,
              conditions: StopConditions = StopConditions()) -> LockTest:
    """Ramp the pressure to ``start`` × the pressure of the expected lock deceleration
    (g, grade included) in 0.3 s, hold 0.4 s (the pitch settles), then raise it by
    ``rate`` × that pressure per second until a wheel locks. The expectation only paces
    the test: the lock is found, not assumed. ``brakes`` should realise ``share``
    (:func:`.brakes.with_share`)."""
    expected_pressure = line_pressure_for_decel(
        expected_decel_g - math.sin(conditions.grade), share, vehicle, brakes)
    cmd = BrakeCommand(pressure=start * expected_pressure, build_up_time=0.3,
                       hold_time=0.4, rate=rate * expected_pressure)
    t_end = 0.7 + (2.0 - start) / rate
    r = simulate_stop(vehicle, brakes, cmd, speed, mu, tyre, t_end=t_end,
                      stop_at_lock=True, conditions=conditions)
    axle = r.first_lock
    if axle is None:
        return LockTest(None, math.nan, math.nan, math.nan, r)
    k_lock = int(np.searchsorted(r.t, r.locks[axle]))
    fx = r.outputs[f"fx_{axle[0]}"][:k_lock + 1]
    k = int(np.argmax(fx))
    part = share if axle == AxleName.FRONT else 1 - share
    slope = math.sin(conditions.grade)            # gravity's share of the deceleration
    return LockTest(axle, float(fx[k] / (part * vehicle.mass_kg * G)) + slope,
                    float(r.decel_g[k]) + slope, float(r.states["p_f"][k]), r)
