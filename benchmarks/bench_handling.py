"""The 10 s ISO 3888-2 double lane change with the preview driver at 60 km/h: suspopt's
compiled fixed-step RK4 (the right-hand side written once in CasADi, stepped by
``mapaccum`` in native code) against scipy ``solve_ivp`` on the same equations (the same
CasADi right-hand side and driver called from Python at every evaluation, adaptive
RK45 and LSODA at rtol 1e-6 and 1e-8), in the same run; prints both times, the ratio and the
largest difference in the path (lateral position Y at the same instants).

The car: seed 001-sized (tests/dynamics/test_handling_sim.py ``minicar``): 700 kg,
a = b = 1.175 m, 1.3 m tracks, tyres 300/350 N/deg with load sensitivity 0.7.

Run: python benchmarks/bench_handling.py
"""

from __future__ import annotations

import casadi as ca
import numpy as np
from scipy.integrate import solve_ivp

from suspopt.dynamics.handling_sim.equations import N_STATE, rhs_function
from suspopt.dynamics.handling_sim.events import iso3888_2_path, lane_change
from suspopt.dynamics.handling_sim.params import AxleHandling, HandlingVehicle, params_vector
from suspopt.dynamics.handling_sim.simulate import D_NAMES, N_TRANS, Driver, driver_steer

from timing import best

U, T_END, WIDTH, LENGTH, OVERHANG, RUN_IN = 60 / 3.6, 10.0, 1.5, 3.2, 0.6, 30.0


def minicar() -> HandlingVehicle:
    def axle(cs, k, hrc):
        return AxleHandling.from_practical_units(
            cornering_stiffness_N_per_deg=cs, peak_mu=1.0, shape_factor=1.3,
            relaxation_length_mm=300.0, track_mm=1300.0, roll_stiffness_N_m_per_deg=k,
            roll_centre_height_mm=hrc, load_sensitivity_per_kN=0.175, unsprung_mass_kg=72.0,
            unsprung_cg_height_mm=300.0, roll_damping_N_m_s_per_deg=40.0)
    return HandlingVehicle(700.0, 0.5, 2.35, 556.0, 0.38, 1 / 16,
                           axle(300.0, 600.0, 100.0), axle(350.0, 500.0, 120.0))


def closed_loop_rhs() -> ca.Function:
    x, P = ca.SX.sym("x", N_STATE), ca.SX.sym("P", params_vector(minicar(), U).size)
    D, path = ca.SX.sym("D", len(D_NAMES)), ca.SX.sym("path", 1 + 3 * N_TRANS)
    xd, _ = rhs_function()(x, driver_steer(x, D, path, P), P)
    return ca.Function("closed_rhs", [x, P, D, path], [xd])


def scipy_lane_change(v, method, rtol):
    f = closed_loop_rhs()
    drv = Driver()
    P = params_vector(v, U)
    D = np.array([1.0, drv.preview_time_s * U, drv.gain, drv.max_sw_rad])
    path = iso3888_2_path(WIDTH)
    pv = path.vector()
    x0 = np.zeros(N_STATE)
    x0[8], x0[9] = -RUN_IN, path.y0

    def rhs(t, x):
        return np.array(f(x, P, D, pv)).ravel()
    return solve_ivp(rhs, (0.0, T_END), x0, method=method, rtol=rtol, atol=rtol * 1e-2,
                     dense_output=True)


def main():
    v = minicar()

    def ours():
        return lane_change(v, U, WIDTH, LENGTH, OVERHANG, run_in_m=RUN_IN, duration_s=T_END)
    t_ours = best(ours, 10, warm_up=True)
    lc = ours()
    print(f"suspopt RK4 (compiled mapaccum): {t_ours * 1e3:8.1f} ms  cones hit {lc.cones_hit}  "
          f"peak a_y {lc.peak_lateral_acceleration / 9.80665:.3f} g  ({len(lc.run.t)} samples)")
    for method, rtol in (("RK45", 1e-6), ("RK45", 1e-8), ("LSODA", 1e-6), ("LSODA", 1e-8)):
        sol = None

        def theirs():
            nonlocal sol
            sol = scipy_lane_change(v, method, rtol)
        t_ref = best(theirs, 1)
        Y = sol.sol(lc.run.t)[9]
        dy = np.max(np.abs(Y - lc.run["Y"]))
        print(f"scipy solve_ivp {method:5s} rtol {rtol:.0e}: {t_ref * 1e3:8.1f} ms  "
              f"({sol.nfev} evaluations)  ratio {t_ref / t_ours:6.1f}x  "
              f"largest path difference |ΔY| {dy * 1e3:.2e} mm")


if __name__ == "__main__":
    main()
