"""One full straight-line stop: suspopt's compiled fixed-step RK4 (the right-hand side
written once in CasADi, stepped by ``mapaccum`` in native code) against plain scipy
``solve_ivp`` on the same equations (the same CasADi right-hand side called from
Python at every evaluation, adaptive RK45 and LSODA), in the same run.

The stop: seed 001 minicar laden (700 kg, a = b = 1175 mm, h = 350 mm), front share
0.659, from 100 km/h on μ = 1 at the front-lock limit (0.98 g), 0.2 s build-up, 0.06 s
brake lag, no ABS (the scipy baselines cannot carry its discrete modes). Both run to
rest (an event at v = 0); the distances are printed to show they solve the same problem.

Run: python benchmarks/bench_braking.py
"""

from __future__ import annotations

import time

import numpy as np
from scipy.integrate import solve_ivp

from suspopt.dynamics import brake_balance as bb
from suspopt.dynamics.stop.brakes import (BrakeCommand, BrakeHardware, line_pressure_for_decel,
                                          with_share)
from suspopt.dynamics.stop.equations import N_STATE, params_vector, rhs_function
from suspopt.dynamics.stop.simulate import initial_state, simulate_stop
from suspopt.dynamics.vehicle import AxleData, Vehicle
from suspopt.dynamics.tyre_longitudinal import DRY

REPEATS = 20


def setup():
    veh = Vehicle(700.0, 0.5, 0.35, 2.35, pitch_inertia_kg_m2=750.0,
                  front=AxleData(wheel_rate_N_per_m=12.61e3, damping_N_s_per_m=820.0,
                                 anti_slope=0.0779),
                  rear=AxleData(wheel_rate_N_per_m=16.99e3, damping_N_s_per_m=1080.0),
                  wheel_radius_m=0.343, wheel_inertia_kg_m2=1.0)
    share = 0.659
    hw = with_share(veh, BrakeHardware(time_constant=0.06), share)
    j = float(bb.max_decel_g(share, 1.0, 0.5, 0.35, 2.35))
    cmd = BrakeCommand(line_pressure_for_decel(j, share, veh, hw), 0.0, 0.2)
    return veh, hw, cmd


def suspopt_stop(veh, hw, cmd):
    return simulate_stop(veh, hw, cmd, 100 / 3.6, 1.0)


def scipy_stop(veh, hw, cmd, method):
    f = rhs_function()
    P = params_vector(veh, hw, DRY, 1.0, cmd)
    x0 = initial_state(veh, 100 / 3.6, cmd)[:N_STATE]
    mode = np.zeros(2)

    def rhs(t, x):
        return np.array(f(t, x, mode, P)[0]).ravel()

    def stopped(t, x):
        return x[1]
    stopped.terminal = True
    sol = solve_ivp(rhs, (0.0, 20.0), x0, method=method, rtol=1e-6, atol=1e-6,
                    events=stopped)
    return sol.y_events[0][0][0], sol.nfev


def timed(fn, repeats):
    fn()                                    # warm: compiled library loaded, caches filled
    t0 = time.perf_counter()
    for _ in range(repeats):
        out = fn()
    return (time.perf_counter() - t0) / repeats, out


def main():
    veh, hw, cmd = setup()
    t_ours, r = timed(lambda: suspopt_stop(veh, hw, cmd), REPEATS)
    s_ours = r.distance
    print(f"suspopt RK4 (compiled mapaccum): {t_ours * 1e3:8.2f} ms  "
          f"distance to rest {s_ours:.3f} m  ({len(r.t)} steps)")
    for method in ("RK45", "LSODA"):
        t_ref, (s_ref, nfev) = timed(lambda: scipy_stop(veh, hw, cmd, method), 3)
        print(f"scipy solve_ivp {method:5s}:           {t_ref * 1e3:8.2f} ms  "
              f"distance to rest {s_ref:.3f} m  ({nfev} evaluations)  "
              f"ratio {t_ref / t_ours:6.1f}x")


if __name__ == "__main__":
    main()
