"""101-point bump sweep (-50...+50 mm), every suspension type (shipped files); the twist
beam also in roll (opposite travel: the coupled closure).

suspopt: one compiled continuation call per direction (tangent predictor + Newton per
station) plus one vectorised metrics call. Baseline, in the same run: scipy ``fsolve``
per point on the same closure constraints and their exact Jacobian, warm-started
from the previous point.

Floors (issue 2): the sweep in <= 2 ms and >= 50x faster than the baseline.
Run: python benchmarks/bench_kinematics.py
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import warnings

from scipy.optimize import fsolve

from timing import best
from suspopt.geometry import load_hardpoints
from suspopt.kinematics.compiled import native_enabled
from suspopt.kinematics.solver import CornerSolver

ROOT = Path(__file__).resolve().parents[1]
CASES = {"double wishbone (minicar)": "minicar_front.toml",
         "MacPherson (sedan)": "sedan_macpherson_front.toml",
         "five-link (generic rear)": "generic_multilink_rear.toml",
         "semi-trailing arm (generic)": "generic_semi_trailing_rear.toml",
         "twist beam (generic)": "generic_twist_beam_rear.toml"}
ROLL_CASES = {"twist beam in roll (+-5 deg)": "generic_twist_beam_rear.toml"}
ROLL = np.linspace(-5.0, 5.0, 101)
TRAVEL = np.linspace(-50.0, 50.0, 101)




def baseline_sweep(solver: CornerSolver, z_all=TRAVEL, w_all=None) -> np.ndarray:
    """The naive way: fsolve point by point from the design position outward (wheel
    travel z_all; w_all the other wheel's travel minus this one's, for a coupled type)."""
    residual = solver.model.residual_u
    p = solver.p
    w_all = np.zeros_like(z_all) if w_all is None else w_all
    out = np.zeros((6, len(z_all)))
    order = np.argsort(np.abs(z_all), kind="stable")
    last = {1: np.zeros(6), -1: np.zeros(6)}
    for k in order:
        z, u = z_all[k], np.array([z_all[k], 0.0, w_all[k]])
        side = 1 if z >= 0 else -1
        q = fsolve(lambda q: np.array(residual(q, u, p)[0]).ravel(), last[side],
                   fprime=lambda q: np.array(residual(q, u, p)[1]), xtol=1e-13,
                   diag=np.ones(6))
        out[:, k] = q
        if z != 0:          # MINPACK stalls from the round-off-sized z = 0 solution
            last[side] = q
    return out


def main() -> None:
    # MINPACK's "not making good progress" near z = 0 is the baseline's own trouble
    warnings.filterwarnings("ignore", "The iteration is not making good progress")
    print(f"native code: {'yes' if native_enabled() else 'no (CasADi virtual machine)'}")
    print(f"{'case':28s} {'poses':>9s} {'+metrics':>9s} {'fsolve':>9s} {'ratio':>7s} "
          f"{'ratio+m':>7s}  floor (<=2 ms, >=50x)")
    for label, file in CASES.items():
        s = CornerSolver(load_hardpoints(ROOT / "hardpoints" / file))
        t_pose = best(lambda: s.solve(TRAVEL), 50, warm_up=True)
        t_full = best(lambda: s.metrics(s.solve(TRAVEL)), 50, warm_up=True)
        t_base = best(lambda: baseline_sweep(s), 3, warm_up=True)
        q_ref = baseline_sweep(s)
        err = np.abs(s.solve(TRAVEL).q - q_ref).max()
        ok = t_full <= 2e-3 and t_base / t_full >= 50
        print(f"{label:28s} {t_pose * 1e3:7.3f}ms {t_full * 1e3:7.3f}ms {t_base * 1e3:7.1f}ms "
              f"{t_base / t_pose:6.0f}x {t_base / t_full:6.0f}x  {'met' if ok else 'MISSED'}"
              f"  (max pose difference {err:.1e})")
    for label, file in ROLL_CASES.items():
        s = CornerSolver(load_hardpoints(ROOT / "hardpoints" / file))
        sol = s.solve(0.0, 0.0, ROLL)
        zt = sol.wheel_travel_mm
        t_pose = best(lambda: s.solve(0.0, 0.0, ROLL), 50, warm_up=True)
        t_full = best(lambda: s.metrics(s.solve(0.0, 0.0, ROLL)), 50, warm_up=True)
        t_base = best(lambda: baseline_sweep(s, zt, -2 * zt), 3, warm_up=True)
        err = np.abs(sol.q - baseline_sweep(s, zt, -2 * zt)).max()
        ok = t_full <= 2e-3 and t_base / t_full >= 50
        print(f"{label:28s} {t_pose * 1e3:7.3f}ms {t_full * 1e3:7.3f}ms {t_base * 1e3:7.1f}ms "
              f"{t_base / t_pose:6.0f}x {t_base / t_full:6.0f}x  {'met' if ok else 'MISSED'}"
              f"  (max pose difference {err:.1e})")


if __name__ == "__main__":
    main()
