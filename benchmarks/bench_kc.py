"""The K&C rig's compliance over 101 wheel-travel stations (-50...+50 mm) of a bushed
corner (the sedan rear five-link and the generic double-wishbone front, a bushing on
every body-side joint, rates chosen here: typical passenger-car values, not a seed's).

suspopt: the linear compliance (the KKT solve of :func:`compliance_function`: 5
responses x 4 rig tests per station) at every station in ONE call of the compiled
function mapped over the 101 rigid poses, which the continuation solver gives (its
sweep timed in the same run: the issue's floor is compliance <= 10x that sweep).

Baseline, in the same run: what a tool without exact derivatives runs, per station, on
the same model: the nonlinear equilibrium of the same compliant corner (minimum of the
bushings' energy minus the loads' work, subject to the same constraints; each evaluated
by the same compiled CasADi functions) by ``scipy.optimize.minimize`` (SLSQP, gradients
and constraint Jacobian by scipy's finite differences) at +-1 kN (+-1 kN m) of each of
the four tests, and the central difference. It runs on a subset of the stations and its
time is scaled to 101 (said in the output). The floor: >= 20x, charging suspopt its
rigid sweep as well.

The two compliances differ by the central difference's truncation at +-1 kN (O(F^2):
shown by repeating the baseline at +-0.1 kN) and, where conical/torsional rates are
wound up by travel, by the preload the linearisation leaves out (docs/kc.md). suspopt's
own nonlinear rig (:class:`~suspopt.kinematics.rig.Rig`, Newton on the exact Lagrangian)
computes the baseline's definition and is compared with it too.

Run: python benchmarks/bench_kc.py
"""

from __future__ import annotations

import time
import warnings
from pathlib import Path

import casadi as ca
import numpy as np
from scipy.optimize import minimize

from timing import best
from suspopt.geometry import load_hardpoints
from suspopt.geometry.bushings import Bushing
from suspopt.kinematics.compiled import compiled, native_enabled
from suspopt.kinematics.compliance import (KN, KN_M, LOADS, RESPONSES, TESTS,
                                           CompliantCorner, compliance_function, joints_of,
                                           rate_values, split_loads, test_loads)
from suspopt.kinematics.rig import Rig
from suspopt.kinematics.solver import CornerSolver

ROOT = Path(__file__).resolve().parents[1]
TRAVEL = np.linspace(-50.0, 50.0, 101)
BASELINE_STATIONS = (0, 50, 100)              # indices into TRAVEL: -50, 0, +50 mm
REPEAT = 30
SLSQP_FTOL = 1e-10                            # N mm: the potential's absolute accuracy
RATIO_FLOOR, SWEEP_FLOOR = 20.0, 10.0
#: column scale: per N -> per kN (force tests), per N mm -> per kN m (aligning)
PER_KN = np.array([KN_M if w == "moment" else KN for w in TESTS.values()])


def bushing(radial, axial, conical=0.0, torsional=0.0) -> Bushing:
    return Bushing(radial_N_per_mm=radial, axial_N_per_mm=axial,
                   conical_N_m_per_deg=conical, torsional_N_m_per_deg=torsional)


#: file -> (label, bushings): link ends and the tie rod translational only (a single-point
#: joint has no rotation to resist); the arm pivots with conical and torsional rates
CORNERS = {
    "sedan_multilink_rear.toml": ("five-link (sedan rear)", {
        "upper_front_inner": bushing(4000.0, 1000.0),
        "upper_rear_inner": bushing(4000.0, 1000.0),
        "lower_front_inner": bushing(5000.0, 1200.0),
        "lower_rear_inner": bushing(6000.0, 1500.0),
        "tierod_inner": bushing(8000.0, 2000.0)}),
    "generic_double_wishbone_front.toml": ("double wishbone (generic front)", {
        "lca_front": bushing(5000.0, 1000.0, 30.0, 3.0),
        "lca_rear": bushing(1500.0, 600.0, 20.0, 3.0),
        "uca_front": bushing(3000.0, 800.0, 15.0, 2.0),
        "uca_rear": bushing(3000.0, 800.0, 15.0, 2.0),
        "tierod_inner": bushing(6000.0, 1500.0)}),
}




class ScipyRig:
    """The per-station finite-difference compliance by scipy on suspopt's compliant
    corner: energy, work, constraints and responses evaluated by compiled CasADi
    functions, no derivatives given (SLSQP differences them itself)."""

    def __init__(self, model, joints, p, rates):
        cc = CompliantCorner(model, joints)
        load = ca.SX.sym("load", len(LOADS))
        potential = cc.energy() - cc.work(*split_loads(load))
        self.potential = compiled(ca.Function("kc_bench_potential",
                                              [cc.x, cc.q0, cc.p, cc.rates, load], [potential]))
        self.constraints = compiled(ca.Function("kc_bench_constraints",
                                                [cc.x, cc.q0, cc.p], [cc.c]))
        self.responses = compiled(ca.Function("kc_bench_responses",
                                              [cc.x, cc.q0, cc.p], [cc.responses]))
        self.n = cc.x.numel()
        self.p, self.rates = ca.DM(p), ca.DM(rates)
        self.loads = test_loads(model.options.side_sign)       # LOADS x TESTS
        self.iterations = 0

    def equilibrium(self, q0, load) -> np.ndarray:
        """The responses of the corner at reference pose q0 under ``load`` (over LOADS)."""
        Q0, L = ca.DM(q0), ca.DM(load)
        x0 = np.concatenate([q0, np.zeros(self.n - 6)])
        sol = minimize(lambda x: float(self.potential(x, Q0, self.p, self.rates, L)), x0,
                       method="SLSQP",
                       constraints=[{"type": "eq", "fun": lambda x: np.asarray(
                           self.constraints(x, Q0, self.p)).ravel()}],
                       options={"ftol": SLSQP_FTOL, "maxiter": 500})
        if not sol.success:
            raise RuntimeError(f"scipy found no equilibrium: {sol.message}")
        self.iterations += sol.nit
        return np.asarray(self.responses(sol.x, Q0, self.p)).ravel()

    def compliance(self, q0, size=KN) -> np.ndarray:
        """Responses x tests per N (N mm), central difference at +-size N (N m)."""
        cols = []
        for k, where in enumerate(TESTS.values()):
            f = size * (1000.0 if where == "moment" else 1.0)
            out = [self.equilibrium(q0, sign * f * self.loads[:, k]) for sign in (1.0, -1.0)]
            cols.append((out[0] - out[1]) / (2 * f))
        return np.column_stack(cols)


def largest(diff: np.ndarray, ref: np.ndarray) -> str:
    """The largest entry of a (responses x tests[, stations]) difference, per kN, with
    suspopt's linear compliance there (``ref``, the same shape)."""
    i = np.unravel_index(np.argmax(diff), diff.shape)
    unit = "deg" if RESPONSES[i[0]] in ("toe", "camber") else "mm"
    per = "kN m" if list(TESTS.values())[i[1]] == "moment" else "kN"
    return (f"{diff[i]:.1e} {unit}/{per} ({RESPONSES[i[0]]}, {list(TESTS)[i[1]]}; "
            f"the compliance there {ref[i]:+.4f})")


def run_corner(file: str, label: str, bushings: dict) -> dict:
    hp = load_hardpoints(ROOT / "hardpoints" / file).replace(bushings=bushings)
    solver = CornerSolver(hp)
    joints = joints_of(hp)
    rates = rate_values(hp, joints)
    n = TRAVEL.size
    t0 = time.perf_counter()
    kernel = compiled(compliance_function(solver.model, joints))
    t_build = time.perf_counter() - t0
    # the hardpoints and rates shared by every station, not repeated (as the metrics map)
    mapped = kernel.map("compliance_travel", "serial", n, [1, 2], [])
    q = solver.solve(TRAVEL).q
    t_sweep = best(lambda: solver.solve(TRAVEL), REPEAT, warm_up=True)
    t_kc = best(lambda: mapped(q, solver.p, rates), REPEAT, warm_up=True)
    C = np.asarray(mapped(q, solver.p, rates)).reshape(len(RESPONSES), n, len(TESTS))
    C = C.transpose(0, 2, 1) * PER_KN[None, :, None]        # responses x tests x stations

    base = ScipyRig(solver.model, joints, solver.p, rates)
    base.equilibrium(q[:, 50], np.zeros(len(LOADS)))                  # warm-up
    base.iterations = 0
    t0 = time.perf_counter()
    C_sp = np.stack([base.compliance(q[:, k]) for k in BASELINE_STATIONS], axis=2)
    t_sp = (time.perf_counter() - t0) / len(BASELINE_STATIONS)
    C_sp *= PER_KN[None, :, None]
    rig = Rig(solver.model, joints, solver.p, rates)
    t0 = time.perf_counter()
    C_rig = np.stack([rig.compliance(q[:, k]) for k in BASELINE_STATIONS], axis=2)
    t_rig = (time.perf_counter() - t0) / len(BASELINE_STATIONS)
    C_rig *= PER_KN[None, :, None]
    # the +-1 kN central difference's truncation: the baseline again at +-0.1 kN, at +50 mm
    # (where a wound-up conical/torsional rate's preload shows as well)
    small = {k: base.compliance(q[:, k], size=0.1 * KN) * PER_KN for k in (100,)}
    sel = list(BASELINE_STATIONS)
    return dict(label=label, t_build=t_build, t_sweep=t_sweep, t_kc=t_kc, t_sp=t_sp,
                t_rig=t_rig, iterations=base.iterations / len(BASELINE_STATIONS),
                diff_lin=np.abs(C_sp - C[:, :, sel]), diff_rig=np.abs(C_sp - C_rig),
                diff_small={k: np.abs(v - C[:, :, k]) for k, v in small.items()},
                C_sel=C[:, :, sel], C_small={k: C[:, :, k] for k in small},
                scale=np.abs(C).max(axis=(0, 2)))


def main() -> None:
    warnings.filterwarnings("ignore", "Values in x were outside bounds")
    n = TRAVEL.size
    ns = len(BASELINE_STATIONS)
    print(f"native code: {'yes' if native_enabled() else 'no (CasADi virtual machine)'}")
    print(f"K&C compliance (5 responses x 4 tests) at {n} travel stations, -50..50 mm; "
          f"bushings on every body-side joint (rates in the script)")
    print(f"baseline: scipy SLSQP (finite-difference gradients) equilibria at +-1 kN, "
          f"central difference, on {ns} of the {n} stations "
          f"({', '.join(f'{TRAVEL[k]:+.0f}' for k in BASELINE_STATIONS)} mm), "
          f"its time scaled x{n}/{ns}")
    print("differences: scipy vs suspopt linear at +-1 kN is the central difference's "
          "O(F^2) truncation (at +-0.1 kN it falls 100x, except the preload of conical/"
          "torsional rates wound up by travel, which the linearisation leaves out); vs "
          "suspopt's nonlinear rig (the same +-1 kN definition) it is the solvers' tolerance")
    ok_all = True
    for file, (label, bushings) in CORNERS.items():
        r = run_corner(file, label, bushings)
        t_total = r["t_sweep"] + r["t_kc"]
        sweep_ratio = r["t_kc"] / r["t_sweep"]
        t_base = r["t_sp"] * n
        ratio, ratio_kc = t_base / t_total, t_base / r["t_kc"]
        ok_sweep, ok_ratio = sweep_ratio <= SWEEP_FLOOR, ratio >= RATIO_FLOOR
        ok_all &= ok_sweep and ok_ratio
        print(f"\n{r['label']} ({file})")
        print(f"  compliance function built, compiled (one-off, cached): "
              f"{r['t_build']:8.2f} s")
        print(f"  rigid sweep, continuation solver ({n} stations):       "
              f"{1e3 * r['t_sweep']:8.2f} ms")
        print(f"  compliance, one mapped compiled call ({n} stations):   "
              f"{1e3 * r['t_kc']:8.2f} ms")
        print(f"    compliance / rigid sweep: {sweep_ratio:6.2f}x   floor <= {SWEEP_FLOOR:.0f}x  "
              f"{'PASS' if ok_sweep else 'FAIL'}")
        print(f"  scipy baseline: {1e3 * r['t_sp']:8.1f} ms per station "
              f"({r['iterations']:.0f} SLSQP iterations per station, 8 equilibria), "
              f"x{n} = {t_base:6.1f} s")
        print(f"    baseline / (sweep + compliance): {ratio:8.0f}x   floor >= "
              f"{RATIO_FLOOR:.0f}x  {'PASS' if ok_ratio else 'FAIL'}   "
              f"(baseline / compliance alone: {ratio_kc:.0f}x)")
        print(f"  suspopt's nonlinear rig (Newton, exact Hessian), same definition: "
              f"{1e3 * r['t_rig']:6.1f} ms per station")
        print("  largest compliance |C| per test (lateral, braking, traction per kN; "
              "aligning per kN m): " + ", ".join(f"{v:.3f}" for v in r["scale"]))
        print(f"  largest difference, scipy +-1 kN vs suspopt linear:      "
              f"{largest(r['diff_lin'], r['C_sel'])}")
        print(f"  largest difference, scipy +-1 kN vs suspopt nonlinear rig: "
              f"{largest(r['diff_rig'], r['C_sel'])}")
        for k, d in r["diff_small"].items():
            print(f"  at {TRAVEL[k]:+4.0f} mm, scipy +-0.1 kN vs suspopt linear:   "
                  f"{largest(d, r['C_small'][k])}")
    print(f"\n{'all floors met' if ok_all else 'a floor was MISSED'}")


if __name__ == "__main__":
    main()
