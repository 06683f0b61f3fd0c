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
from suspopt.dynamics import stop_simulation as sim
from suspopt.dynamics.tyre_longitudinal import DRY

REPEATS = 20


def setup():
    veh = sim.StopVehicle(mass=700.0, front_fraction=0.5, cg_height=0.35, wheelbase=2.35,
                          pitch_inertia=750.0, ride_rate_front=2 * 12.61e3,
                          ride_rate_rear=2 * 16.99e3, damping_front=2 * 820.0,
                          damping_rear=2 * 1080.0, anti_dive_slope=0.0779,
                          wheel_radius=0.343, wheel_inertia=1.0)
    share = 0.659
    hw = sim.with_share(veh, sim.BrakeHardware(time_constant=0.06), share)
    j = float(bb.max_decel_g(share, 1.0, 0.5, 0.35, 2.35))
    cmd = sim.BrakeCommand(sim.line_pressure_for_decel(j, share, veh, hw), 0.0, 0.2)
    return veh, hw, cmd


def suspopt_stop(veh, hw, cmd):
    return sim.simulate_stop(veh, hw, cmd, 100 / 3.6, 1.0)


def scipy_stop(veh, hw, cmd, method):
    f = sim.rhs_function()
    P = sim.params_vector(veh, hw, DRY, 1.0, cmd)
    x0 = sim.initial_state(veh, 100 / 3.6, cmd)[:sim.N_STATE]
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
