"""Full-vehicle ride: modal analysis and a 10 s run over seed 003's speed bump
(1.20 m × 70 mm half sine at 30 km/h), suspopt against plain scipy on the same model in
the same run.

* Modal analysis: suspopt's ``modes`` (CasADi matrices, the state matrix's eigenvalues,
  classification) against scipy's ``eig`` of the same state matrix assembled in numpy
  (the bare eigenvalue problem, no classification): shown for scale, no floor.
* Time domain: ``bump_response`` (the whole call: matrices, exact discretisation,
  delayed road on the grid, the recursion, the outputs and the Wk-weighted driver RMS)
  against ``solve_ivp`` (RK45, rtol 1e-6, atol 1e-9, max_step 5 ms so it cannot step
  over the 0.144 s bump) of x' = A x + B u(t) with the road evaluated at t and t − L/V,
  outputs at the same 1 ms grid. Both are checked against a tight solve (DOP853,
  rtol 1e-11) for their accuracy.

Floor (issue 7): the time-domain run ≥ 10× faster than the solve_ivp baseline.
Run: python benchmarks/bench_ride.py
"""

from __future__ import annotations

import time

import numpy as np
from scipy.integrate import solve_ivp
from scipy.linalg import eig

from suspopt.dynamics import road
from suspopt.dynamics.full_car import model
from suspopt.dynamics.full_car.modal import modes
from suspopt.dynamics.full_car.time_response import bump_response, state_space, time_grid
from suspopt.dynamics.vehicle import AxleData, Seat, Vehicle


def sedan(seat=None):
    """A 1400 kg body (less the seat) with a = 1.2 m, b = 1.5 m: the whole vehicle's
    mass and front share from it and the unsprung corners."""
    front = AxleData(track_m=1.55, unsprung_mass_kg=40.0, wheel_rate_N_per_m=25e3,
                     tyre_rate_N_per_m=220e3, damping_N_s_per_m=2200.0, bar_N_m_per_rad=30e3)
    rear = AxleData(track_m=1.53, unsprung_mass_kg=35.0, wheel_rate_N_per_m=28e3,
                    tyre_rate_N_per_m=230e3, damping_N_s_per_m=2000.0, bar_N_m_per_rad=10e3)
    sprung = 1400.0 + (0.0 if seat is None else seat.mass_kg)
    mass = sprung + 2 * (40.0 + 35.0)
    return Vehicle(mass, (sprung * 1.5 / 2.7 + 80.0) / mass, 0.5, 2.7, front, rear,
                   roll_inertia_kg_m2=500.0, pitch_inertia_kg_m2=2100.0, seat=seat,
                   driver_x_m=0.25, driver_y_m=0.37)


PARAMS = {"7-DOF sedan": sedan(),
          "8-DOF sedan + seat": sedan(Seat(mass_kg=80.0, stiffness_N_per_m=60e3,
                                           damping_N_s_per_m=800.0, x_m=0.25, y_m=0.37))}

SPEED_KMH, T_END, DT = 30.0, 10.0, 1e-3


def best_of(fn, repeats=5):
    best, out = np.inf, None
    for _ in range(repeats):
        t = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t)
    return best, out


def baseline_modes(p):
    M, C, K, _, _ = (np.array(X, dtype=float) for X in model.matrices(p))
    n = M.shape[0]
    A = np.block([[np.zeros((n, n)), np.eye(n)],
                  [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    lam = eig(A, right=False)
    lam = lam[lam.imag > 0]
    return np.sort(np.abs(lam)) / (2 * np.pi)


def ivp_run(p, bump, rtol, atol, max_step, method):
    """solve_ivp of the same linear model; outputs on the same grid."""
    A, B, Cy, Dy = state_space(p)
    V = SPEED_KMH / 3.6
    L = float(p.wheelbase_m)
    eps = 1e-6

    def u(t):
        x = np.array([V * t, V * t, V * t - L, V * t - L])
        r = bump(x)
        rd = (bump(x + eps) - bump(x - eps)) / (2 * eps) * V
        return np.concatenate([r, rd])

    res = time_grid(V, L, T_END, DT)
    grid = res[0] * np.arange(int(np.floor(T_END / res[0] + 1e-9)) + 1)
    sol = solve_ivp(lambda t, x: A @ x + B @ u(t), (0.0, grid[-1]), np.zeros(A.shape[0]),
                    t_eval=grid, rtol=rtol, atol=atol, max_step=max_step, method=method)
    U = np.array([u(t) for t in grid])
    return sol.y.T @ Cy.T + U @ Dy.T, sol.nfev


def main():
    bump = road.SpeedBump()
    print(f"bump {bump.length_m} m x {bump.height_m * 1e3:.0f} mm {bump.shape}, "
          f"{SPEED_KMH} km/h, {T_END} s, dt <= {DT * 1e3:g} ms")
    print(f"{'model':20s} {'modes ms':>9s} {'eig ms':>7s} {'ratio':>6s} | "
          f"{'suspopt ms':>10s} {'solve_ivp ms':>12s} {'evals':>6s} {'ratio':>7s} | "
          f"{'err suspopt':>11s} {'err ivp':>8s}")
    worst = np.inf
    for name, p in PARAMS.items():
        bump_response(p, SPEED_KMH, bump, t_end_s=T_END, dt_max_s=DT)   # warm caches
        t_modes, ms = best_of(lambda: modes(p))
        t_eig, ref_f = best_of(lambda: baseline_modes(p))
        assert np.allclose(sorted(m.natural_frequency_hz for m in ms), ref_f, rtol=1e-9)
        t_ours, run = best_of(lambda: bump_response(p, SPEED_KMH, bump, t_end_s=T_END,
                                                       dt_max_s=DT))
        t_ivp, (y_ivp, nfev) = best_of(lambda: ivp_run(p, bump, 1e-6, 1e-9, 5e-3, "RK45"),
                                       repeats=2)
        y_ref, _ = ivp_run(p, bump, 1e-11, 1e-13, 1e-3, "DOP853")
        n = model.n_dof(p)
        ours = np.column_stack([run.heave_acc_m_s2, run.travel_m, run.tyre_load_N])
        cols = [0] + list(range(n, n + 8))
        scale = np.abs(y_ref[:, cols]).max(axis=0)
        err = lambda y: float(np.max(np.abs(y - y_ref[:, cols]) / scale))
        ratio = t_ivp / t_ours
        worst = min(worst, ratio)
        print(f"{name:20s} {t_modes * 1e3:9.2f} {t_eig * 1e3:7.2f} {t_eig / t_modes:6.2f} | "
              f"{t_ours * 1e3:10.1f} {t_ivp * 1e3:12.1f} {nfev:6d} {ratio:6.1f}x | "
              f"{err(ours):11.2e} {err(y_ivp[:, cols]):8.2e}")
        print(f"{'':20s} modes: " + ", ".join(f"{m.kind} {m.natural_frequency_hz:.2f} Hz"
                                             for m in ms))
    print("ratios: baseline time / suspopt time; errors: max |y − y_ref| / max |y_ref| "
          "over heave acceleration, travels, tyre loads")
    print(f"time-domain floor 10x: {'met' if worst >= 10 else 'MISSED'} (worst {worst:.1f}x)")


if __name__ == "__main__":
    main()
