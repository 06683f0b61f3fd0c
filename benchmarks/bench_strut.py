"""Strut side load over 101 wheel-travel points x 5 load cases (seed 003 front strut):
suspopt's mapped CasADi balance against the same balance solved point by point with
numpy, in the same run.

Both start from the same knuckle poses (suspopt's continuation solver, timed apart);
then suspopt evaluates every (case, travel) pair in one mapped call of the compiled
strut function (points, loads, 6x6 solve, side load), and the baseline loops over the
pairs in Python: numpy knuckle transform, contact point, corner loads and a
``numpy.linalg.solve`` of the same six equations. The side loads are compared. Then
the verification's model (``strut_bodies.body_loads``: the separate bodies, 23 joint
reactions by least squares per point) on the same poses, for its cost and agreement.

Run: python benchmarks/bench_strut.py
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from timing import best
from suspopt.dynamics.corner_loads import G
from suspopt.dynamics.strut_bodies import body_loads
from suspopt.dynamics.strut_loads import side_load_table
from suspopt.geometry import load_hardpoints
from suspopt.kinematics.solver import CornerSolver

ROOT = Path(__file__).resolve().parents[1]
CASES = {"static": dict(ax_g=0.0, ay_g=0.0, vertical_factor=1.0),
         "braking": dict(ax_g=-0.8, ay_g=0.0, vertical_factor=1.0),
         "cornering": dict(ax_g=0.0, ay_g=0.7, vertical_factor=1.0),
         "brake_in_turn": dict(ax_g=-0.5, ay_g=0.5, vertical_factor=1.0),
         "bump": dict(ax_g=0.0, ay_g=0.0, vertical_factor=2.0)}
VEHICLE = dict(mass_kg=1849.22, front_fraction=0.55, unsprung_mass_kg=49.5)
TRAVEL = np.linspace(-50.0, 50.0, 101)
REPEAT = 20


def cayley(g):
    S = np.array([[0, -g[2], g[1]], [g[2], 0, -g[0]], [-g[1], g[0], 0]])
    return np.eye(3) + 2.0 / (1.0 + g @ g) * (S + S @ S)


def unit(v):
    return v / np.linalg.norm(v)


def numpy_side_load(hp, q, case):
    """The strut balance at pose q for one load case, numpy (same equations)."""
    P, v = hp.points, hp.vehicle
    c = P["wheel_center"]
    R = cayley(q[3:])
    kn = lambda X: c + q[:3] + R @ (X - c)  # noqa: E731
    wc, sp = kn(P["wheel_center"]), kn(P["spindle"])
    a = unit(sp - wc)
    cp = wc + hp.wheel.loaded_radius_mm * unit(-(np.array([0, 0, 1.0]) - a[2] * a))
    a0 = unit(P["spindle"] - c)
    cp0 = c + hp.wheel.loaded_radius_mm * unit(-(np.array([0, 0, 1.0]) - a0[2] * a0))
    track = 2 * hp.side_sign * cp0[1]
    # loads (left front corner)
    M, ff, h, L, mu = VEHICLE["mass_kg"], VEHICLE["front_fraction"], v.cg_height_mm, \
        v.wheelbase_mm, VEHICLE["unsprung_mass_kg"]
    ax, ay, n = case["ax_g"], case["ay_g"], case["vertical_factor"]
    W = M * G
    Fz = 0.5 * (n * W * ff - W * ax * h / L) - hp.side_sign * ff * W * ay * h / track
    Fy = ay * (Fz - 0.5 * (n - 1) * W * ff)
    Fx = 0.5 * W * ax * (v.brake_front_fraction if ax < 0 else v.drive_front_fraction)
    at_cp = 1.0 if ax < 0 else 0.0
    F_cp = np.array([at_cp * Fx, Fy, Fz])
    F_wc = np.array([(1 - at_cp) * Fx - mu * G * ax, -mu * G * ay, -n * mu * G])
    B, Af, Ar = kn(P["lca_outer"]), P["lca_front"], P["lca_rear"]
    ea = unit(Ar - Af)
    rB = B - Af
    r_hat = unit(rB - (rB @ ea) * ea)
    To, Ti = kn(P["tierod_outer"]), P["tierod_inner"]
    Sl, Su, D, Lo = kn(P["spring_lower"]), P["spring_upper"], P["strut_top"], kn(P["strut_lower"])
    u = unit(D - Lo)
    out = np.array([0, hp.side_sign, 0.0])
    e1 = unit(out - (out @ u) * u)
    e2 = np.cross(u, e1)
    cols = [(ea, B), (r_hat, B), (unit(Ti - To), To), (unit(Sl - Su), Sl), (e1, D), (e2, D)]
    A = np.array([np.concatenate([f, np.cross(x - B, f) / 1000.0]) for f, x in cols]).T
    w = np.concatenate([F_cp + F_wc, (np.cross(cp - B, F_cp) + np.cross(wc - B, F_wc)) / 1000.0])
    x = np.linalg.solve(A, -w)
    return np.hypot(x[4], x[5])




def main():
    hp = load_hardpoints(ROOT / "hardpoints" / "sedan_macpherson_front.toml")
    hp = hp.replace(vehicle=hp.vehicle.model_copy(update={"cg_height_mm": 550.0}))
    side_load_table(hp, CASES, VEHICLE, TRAVEL)            # build/compile once
    solver = CornerSolver(hp)
    q = solver.solve(TRAVEL).q
    t_kin = best(lambda: solver.solve(TRAVEL), REPEAT)
    t_ours = best(lambda: side_load_table(hp, CASES, VEHICLE, TRAVEL,
                                          outputs=("side_load_N",)), REPEAT) - t_kin
    df = side_load_table(hp, CASES, VEHICLE, TRAVEL, outputs=("side_load_N",))
    baseline = lambda: np.array([[numpy_side_load(hp, q[:, k], c)  # noqa: E731
                                  for k in range(TRAVEL.size)] for c in CASES.values()])
    t_np = best(baseline, 3)
    ref = baseline()

    ours = df["side_load_N"].to_numpy().reshape(len(CASES), TRAVEL.size)
    n = ours.size
    print(f"strut side load, {TRAVEL.size} travel points x {len(CASES)} load cases "
          f"({n} balances), seed 003 front strut")
    print(f"  kinematics (continuation solver, shared): {1e3 * t_kin:8.2f} ms (not in either)")
    print(f"  suspopt (mapped CasADi balance):          {1e3 * t_ours:8.2f} ms")
    print(f"  numpy baseline (point by point):          {1e3 * t_np:8.2f} ms")
    print(f"  ratio baseline / suspopt:                 {t_np / t_ours:8.1f}x")
    print(f"  largest difference: {np.abs(ours - ref).max():.2e} N "
          f"(suspopt smooths |F| by sqrt(|F|^2 + 0.1^2))")
    rows = [dict(c, **VEHICLE) for c in CASES.values()]
    t_bodies = best(lambda: body_loads(solver, q, rows), 3)
    bodies = body_loads(solver, q, rows)["side_load_N"]
    print(f"  verification (separate bodies, lstsq):    {1e3 * t_bodies:8.2f} ms, "
          f"largest difference from the numpy baseline {np.abs(bodies - ref).max():.2e} N")


if __name__ == "__main__":
    main()
