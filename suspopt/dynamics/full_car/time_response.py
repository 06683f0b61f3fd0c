"""The full car in the time domain: exact discretisation over a bump or a random road."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import casadi as ca
import numpy as np

from ...errors import InputError
from .. import lti, road
from ..comfort import weighted_rms
from ..vehicle import Vehicle
from .model import check, driver_row, matrices, n_dof, per_corner, travel_matrix


@dataclass(frozen=True)
class RideResponse:
    """A time-domain run. Arrays over the time grid ``t_s``:
    ``q`` displacements (N×n, DOF order of the model), ``heave_acc_m_s2``,
    ``pitch_acc_rad_s2``, ``roll_acc_rad_s2``, ``driver_acc_m_s2`` (seat or body point),
    ``travel_m`` (N×4, fl fr rl rr, + = bump), ``tyre_load_N`` (N×4, dynamic part,
    + = more load), ``road_m`` (N×4 road heights under the tyres); and the driver's
    ISO 2631-1 Wk-weighted RMS ``driver_aw_m_s2`` over the run."""
    t_s: np.ndarray
    q: np.ndarray
    heave_acc_m_s2: np.ndarray
    pitch_acc_rad_s2: np.ndarray
    roll_acc_rad_s2: np.ndarray
    driver_acc_m_s2: np.ndarray
    travel_m: np.ndarray
    tyre_load_N: np.ndarray
    road_m: np.ndarray
    driver_aw_m_s2: float

    def peak(self, name: str) -> float:
        """Largest absolute value of an array field."""
        return float(np.max(np.abs(getattr(self, name))))


@lru_cache(maxsize=None)
def _output_function(n: int) -> ca.Function:
    """(M, C, K, Bk, Bc, S, kt, ct, d) → (A, B, Cy, Dy): state space and the outputs
    y = [q'' (n), s (4), tyre load (4), driver acceleration (1)] = Cy x + Dy u,
    x = [q; q'], u = [r; r']."""
    M, C, K = (ca.SX.sym(s, n, n) for s in "MCK")
    Bk, Bc, S = ca.SX.sym("Bk", n, 4), ca.SX.sym("Bc", n, 4), ca.SX.sym("S", 4, n)
    kt, ct, d = ca.SX.sym("kt", 4), ca.SX.sym("ct", 4), ca.SX.sym("d", 1, n)
    A, B = lti.state_space(M, C, K, Bk, Bc)
    Ca, Da = A[n:, :], B[n:, :]
    W = ca.horzcat(ca.DM.zeros(4, 3), ca.DM.eye(4), ca.DM.zeros(4, n - 7))
    Z4 = ca.DM.zeros(4, n)
    Cy = ca.vertcat(Ca, ca.horzcat(S, Z4), ca.horzcat(-ca.diag(kt) @ W, -ca.diag(ct) @ W),
                    d @ Ca)
    Dy = ca.vertcat(Da, ca.DM.zeros(4, 8), ca.horzcat(ca.diag(kt), ca.diag(ct)), d @ Da)
    return ca.Function("ride_ss", [M, C, K, Bk, Bc, S, kt, ct, d], [A, B, Cy, Dy])


def state_space(v: Vehicle):
    """(A, B, Cy, Dy) of the model, x = [q; q'], u = [r (4); r' (4)], outputs
    y = [q'' (n), travel (4), tyre load (4), driver acceleration]; numpy arrays."""
    Ms = matrices(check(v))
    out = _output_function(n_dof(v))(*Ms, travel_matrix(v),
                                      ca.vertcat(*per_corner(v, "tyre_rate_N_per_m")),
                                      ca.vertcat(*per_corner(v, "tyre_damping_N_s_per_m")),
                                      driver_row(v))
    return tuple(np.array(X, dtype=float) for X in out)


def time_grid(speed_m_s: float, wheelbase_m: float, t_end_s: float, dt_max_s: float):
    """(dt, delay steps): the largest step ≤ dt_max with the wheelbase delay L/V an
    integer number of steps, so the rear input is the front input shifted exactly."""
    delay = wheelbase_m / speed_m_s
    steps = max(1, math.ceil(delay / dt_max_s - 1e-9))
    return delay / steps, steps


def road_inputs(left, right, speed_m_s: float, wheelbase_m: float, t_end_s: float,
                dt_max_s: float = 1e-3):
    """Road heights under the four tyres on the time grid: (t, r (N×4), r' (N×4), dt).

    ``left``/``right``: callables x [m] → height [m] (numpy-vectorised) along the left
    and right wheel tracks, the front axle at x = V·t (the rear at V·t − L). The road is
    sampled once on x_k = V·(k·dt) for k ≥ −delay steps; the rear columns are the
    front's samples shifted by the delay, exactly. r' is the centred difference of the
    samples (only a tyre damper uses it)."""
    if not (speed_m_s > 0 and t_end_s > 0 and dt_max_s > 0):
        raise InputError("speed, duration and time step must be positive", key="speed_m_s")
    dt, nd = time_grid(speed_m_s, wheelbase_m, t_end_s, dt_max_s)
    N = int(math.floor(t_end_s / dt + 1e-9)) + 1
    k = np.arange(-nd, N)
    x = speed_m_s * dt * k
    zl, zr = np.asarray(left(x), float), np.asarray(right(x), float)
    r = np.column_stack([zl[nd:], zr[nd:], zl[:N], zr[:N]])
    rd = np.gradient(np.column_stack([zl, zr]), dt, axis=0)
    rdot = np.column_stack([rd[nd:, 0], rd[nd:, 1], rd[:N, 0], rd[:N, 1]])
    return dt * np.arange(N), r, rdot, dt


def ride_response(v: Vehicle, speed_m_s: float, left, right=None, *, t_end_s: float,
                  dt_max_s: float = 1e-3, comfort_skip_s: float = 0.0) -> RideResponse:
    """Time-domain response from rest to the road ``left``/``right`` (callables of the
    distance along the track [m]; ``right`` defaults to ``left``) at speed V [m/s] for
    t_end [s]. Linear model, exact discretisation (matrix exponential, input linear
    between samples) on a grid whose step fits the wheelbase delay an integer number
    of times (:func:`time_grid`)."""
    right = left if right is None else right
    t, r, rdot, dt = road_inputs(left, right, speed_m_s, float(v.wheelbase_m), t_end_s,
                                 dt_max_s)
    A, B, Cy, Dy = state_space(v)
    u = np.hstack([r, rdot])
    x, y = lti.simulate(A, B, Cy, Dy, u, dt)
    n = n_dof(v)
    acc = y[:, :n]
    driver = y[:, n + 8]
    return RideResponse(t, x[:, :n], acc[:, 0], acc[:, 1], acc[:, 2], driver,
                        y[:, n:n + 4], y[:, n + 4:n + 8], r,
                        weighted_rms(driver, dt, "Wk", skip_s=comfort_skip_s))


def bump_response(v: Vehicle, speed_kmh: float = 30.0, bump: road.SpeedBump | None = None,
                  *, t_end_s: float = 10.0, dt_max_s: float = 1e-3) -> RideResponse:
    """The run over a speed bump across the whole road (both tracks), seed 003's
    1.20 m × 70 mm at 30 km/h by default."""
    bump = road.SpeedBump() if bump is None else bump
    return ride_response(v, speed_kmh / 3.6, bump, bump, t_end_s=t_end_s, dt_max_s=dt_max_s)


def random_road_response(v: Vehicle, speed_kmh: float, gd_n0_m3: float, *, seed: int,
                         t_end_s: float, identical_tracks: bool = False,
                         dt_max_s: float = 1e-3, band=road.ISO8608_BAND_CYCLES_PER_M,
                         comfort_skip_s: float = 2.0) -> RideResponse:
    """The run over an ISO 8608 random road; the left and right tracks independent
    realisations (seeds ``seed``, ``seed + 1``) or the same one."""
    left = road.RandomRoad.iso8608(gd_n0_m3, seed=seed, band=band)
    right = left if identical_tracks else road.RandomRoad.iso8608(gd_n0_m3, seed=seed + 1,
                                                                  band=band)
    return ride_response(v, speed_kmh / 3.6, left, right, t_end_s=t_end_s,
                         dt_max_s=dt_max_s, comfort_skip_s=comfort_skip_s)
