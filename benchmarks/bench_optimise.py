"""Each example study's solve: suspopt (one CasADi NLP, IPOPT, exact derivatives) against
scipy SLSQP on the same problem in the same run.

Baselines: the same scaled variables, objective and constraints (targets as inequality
bands at the same travel stations), every gradient by finite differences, and every
evaluation re-solving the kinematics numerically at the stations:

* "SLSQP + fsolve": scipy ``fsolve`` per station on the same closure equations with
  their exact Jacobian, warm-started along the travel (the black-box loop an engineer
  builds without suspopt; the baseline of the issue's floor);
* "SLSQP + suspopt solver": suspopt's own compiled continuation solver inside the loop
  (the strongest baseline, shown for transparency).

suspopt's time is the whole solve: transcription and IPOPT's iterations, with the IPOPT
solver (its symbolic Hessian) built anew ("cold", a fresh process) or reused from an
earlier solve of the same structure ("warm", as multi-start and sweeps do); study
loading is excluded from all.

Floors (issue 5): each study <= 1 s of solve and >= 20x faster than the baseline.

The full-vehicle study (issue 12: <= 10 s of solve) mixes kinematics with rates, brakes,
the strut balance and the adjuster: its baseline is SLSQP on the same objective (the
minimised/maximised terms too) and constraint rows, each evaluation the NLP's own
formulas numerically on freshly solved kinematics (suspopt's continuation solver: a
per-station fsolve has no strut, ride or braking model), gradients by finite
differences, stopped after BASELINE_BUDGET_S (then the ratio is a lower bound).
Run: python benchmarks/bench_optimise.py
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
from scipy.optimize import fsolve, minimize

from suspopt.errors import KinematicsError
from suspopt.kinematics.metrics import METRICS
from suspopt.kinematics.compiled import native_enabled
from suspopt.optimise import transcription
from suspopt.optimise.nlp import solve
from suspopt.optimise.transcription import MOVE_WEIGHT
from suspopt.optimise.numeric import numeric_context
from suspopt.study.loader import load_study

ROOT = Path(__file__).resolve().parents[1]
STUDIES = ["minicar_front_kinematics.toml", "sedan_macpherson_kinematics.toml"]
FULL_VEHICLE = "full_vehicle.toml"
BASELINE_BUDGET_S = 120.0


class _OutOfTime(Exception):
    pass


def full_baseline(problem):
    """SLSQP + finite differences on the full problem (see the module docstring)."""
    import casadi as ca

    vs = problem.variables
    cache = {}
    t_end = [np.inf]

    def evaluate(xs):
        key = xs.tobytes()
        if key not in cache:
            if time.perf_counter() > t_end[0]:
                raise _OutOfTime
            ctx = suspopt_context(problem, problem.values(
                {v.path: v.baseline + v.scale * x for v, x in zip(vs, xs)}))
            try:
                cache[key] = [np.concatenate([np.array(ca.DM(t.ref.evaluate(ctx, z)),
                                                       float).ravel() for z in t.stations])
                              for t in problem.targets]
            except (KinematicsError, RuntimeError):
                cache[key] = None
        return cache[key]

    def objective(xs):
        vals = evaluate(xs)
        if vals is None:
            return 1e6
        f = MOVE_WEIGHT * float(xs @ xs)
        for t, v in zip(problem.targets, vals):
            if t.kind == "equal":
                f += float(np.mean(((v - t.goal) / t.scale) ** 2))
            elif t.kind in ("minimise", "maximise"):
                sign = 1.0 if t.kind == "minimise" else -1.0
                f += t.weight * float(np.max(sign * v / t.scale))
        return f

    def constraints(xs):
        vals = evaluate(xs)
        out = []
        for t, v in zip(problem.targets, vals or [None] * len(problem.targets)):
            if t.kind not in ("equal", "bounds"):
                continue
            if v is None:
                out += [-1.0]
                continue
            s = t.scale
            if t.kind == "equal":
                band = 1.0 - t.margin / s
                out += list(band - (v - t.goal) / s) + list(band + (v - t.goal) / s)
            else:
                if t.lower is not None:
                    out += list((v - t.lower - t.margin) / s)
                if t.upper is not None:
                    out += list((t.upper - t.margin - v) / s)
        return np.array(out)

    bounds = [((v.lower - v.baseline) / v.scale, (v.upper - v.baseline) / v.scale) for v in vs]
    t0 = time.perf_counter()
    t_end[0] = t0 + BASELINE_BUDGET_S
    try:
        res = minimize(objective, np.zeros(len(vs)), method="SLSQP", bounds=bounds,
                       constraints=[{"type": "ineq", "fun": constraints}],
                       options={"maxiter": 300, "ftol": 1e-9})
        done, nit, fun = True, res.nit, res.fun
        worst = float(constraints(res.x).min())
        ok = bool(res.success and worst >= -1e-6)
        why = "" if ok else f"{res.message}; worst scaled constraint {worst:.2g}"
    except _OutOfTime:
        done, nit, fun, ok, why = False, -1, float("nan"), False, ""
    return time.perf_counter() - t0, nit, fun, ok, len(cache), done, why


class FsolveContext:
    """Quantities by per-station scipy fsolve (exact Jacobian, warm-started outward from
    the design position) and the model's metric function."""

    def __init__(self, problem, values):
        self.problem, self.values, self.poses = problem, values, {}

    def metric(self, axle, name, z, state):
        zs = np.atleast_1d(np.asarray(z, float))
        am = self.problem.axles[axle]
        hp = am.hardpoints_at(self.values, self.problem.states[0])
        m, p = am.model, am.model.pack(hp)
        out = []
        for zi in zs:
            if (axle, zi) not in self.poses:
                q = np.zeros(6)
                path = np.arange(0.0, zi, np.sign(zi) * 5.0)[1:] if zi else []
                for zk in list(path) + [zi]:
                    fun = lambda q, zk=zk: np.array(m.residual(q, zk, 0.0, p)[0]).ravel()
                    jac = lambda q, zk=zk: np.array(m.residual(q, zk, 0.0, p)[1])
                    q, info, ok, _ = fsolve(fun, q, fprime=jac, full_output=True, xtol=1e-12)
                    if np.max(np.abs(info["fvec"])) > 1e-8:    # "ok" flags mere stalls
                        raise KinematicsError("fsolve did not converge")
                self.poses[axle, zi] = q
            vals = np.array(m.metrics(self.poses[axle, zi], zi, 0.0, 0.0, p)).ravel()
            out.append(vals[list(METRICS).index(name)])
        return float(out[0]) if np.ndim(z) == 0 else np.array(out)


def suspopt_context(problem, values):
    return numeric_context(problem, values)


def baseline(problem, make_context):
    """SLSQP with finite differences; the kinematics re-solved in every evaluation."""
    vs = problem.variables
    cache = {}

    def evaluate(xs):
        key = xs.tobytes()
        if key not in cache:
            values = problem.values({v.path: v.baseline + v.scale * x for v, x in zip(vs, xs)})
            ctx = make_context(problem, values)
            try:
                vals = [np.atleast_1d(t.ref.verify(ctx, t.stations if len(t.stations) > 1
                                                   else 0.0)) for t in problem.targets]
            except KinematicsError:          # a trial point the linkage cannot assemble
                vals = None
            cache[key] = vals
        return cache[key]

    def objective(xs):
        vals = evaluate(xs)
        f = MOVE_WEIGHT * float(xs @ xs)
        if vals is None:
            return 1e6
        for t, v in zip(problem.targets, vals):
            if t.kind == "equal":
                f += float(np.mean(((v - t.goal) / t.scale) ** 2))
        return f

    n_rows = sum(2 * len(t.stations) for t in problem.targets if t.kind in ("equal", "bounds"))

    def constraints(xs):                     # >= 0 when met
        vals = evaluate(xs)
        if vals is None:                     # a trial point that cannot assemble
            return -np.ones(n_rows)
        out = []
        for t, v in zip(problem.targets, vals):
            s = t.scale
            if t.kind == "equal":
                out += list(1 - (v - t.goal) / s) + list(1 + (v - t.goal) / s)
            elif t.kind == "bounds":
                lo = -np.inf if t.lower is None else t.lower
                hi = np.inf if t.upper is None else t.upper
                out += list(np.where(np.isfinite(lo), (v - lo) / s, 1.0))
                out += list(np.where(np.isfinite(hi), (hi - v) / s, 1.0))
        return np.array(out)

    bounds = [((v.lower - v.baseline) / v.scale, (v.upper - v.baseline) / v.scale) for v in vs]
    t0 = time.perf_counter()
    res = minimize(objective, np.zeros(len(vs)), method="SLSQP", bounds=bounds,
                   constraints=[{"type": "ineq", "fun": constraints}],
                   options={"maxiter": 300, "ftol": 1e-9})
    elapsed = time.perf_counter() - t0
    feasible = constraints(res.x).min() >= -1e-6
    return elapsed, res.nit, res.fun, bool(res.success and feasible), res.nfev


def timed(problem, cold: bool):
    """Best of three solves; cold: the IPOPT solver (its symbolic Hessian) built anew
    each time, as in a fresh process; warm: reused, as in multi-start and sweeps."""
    best, res = np.inf, None
    for _ in range(3):
        if cold:
            transcription.CACHE.clear()
        t = time.perf_counter()
        res = solve(problem)
        best = min(best, time.perf_counter() - t)
    return best, res


def main():
    print(f"{'study':28s} {'cold s':>7s} {'warm s':>7s} {'iter':>4s} {'objective':>10s} | "
          f"{'baseline':22s} {'s':>6s} {'iter':>4s} {'evals':>5s} {'objective':>10s} "
          f"{'cold':>7s} {'warm':>7s}")
    for name in STUDIES:
        study = load_study(ROOT / "studies" / name)
        problem = study.problem()
        solve(problem)                                    # load the compiled kinematics
        cold, res = timed(problem, cold=True)
        warm, _ = timed(problem, cold=False)
        flag = "" if res.status == "optimal" else f"  suspopt: {res.status}"
        for label, ctx in (("SLSQP + fsolve", FsolveContext),
                           ("SLSQP + suspopt solver", suspopt_context)):
            t_base, it_base, f_base, ok_base, nfev = baseline(problem, ctx)
            print(f"{study.name:28s} {cold:7.3f} {warm:7.3f} {res.iterations:4d} "
                  f"{res.objective:10.4g} | {label:22s} {t_base:6.2f} {it_base:4d} "
                  f"{nfev:5d} {f_base:10.4g} {t_base / cold:6.1f}x {t_base / warm:6.1f}x"
                  + flag + ("" if ok_base else "  (SLSQP: no feasible optimum)"))
    study = load_study(ROOT / "studies" / FULL_VEHICLE)
    problem = study.problem()
    solve(problem)
    cold, res = timed(problem, cold=True)
    warm, _ = timed(problem, cold=False)
    t_base, it_base, f_base, ok_base, nfev, done, why = full_baseline(problem)
    flag = "" if res.status == "optimal" else f"  suspopt: {res.status}"
    print(f"{study.name:28s} {cold:7.3f} {warm:7.3f} {res.iterations:4d} "
          f"{res.objective:10.4g} | {'SLSQP + suspopt solver':22s} {t_base:6.1f} "
          f"{it_base:4d} {nfev:5d} {f_base:10.4g} {'>' if not done else ' '}"
          f"{t_base / cold:5.1f}x {t_base / warm:6.1f}x" + flag
          + ("" if done else f"  (SLSQP stopped after {BASELINE_BUDGET_S:g} s)")
          + ("" if ok_base or not done else f"  (SLSQP: {why})"))
    print(f"native code: {'yes' if native_enabled() else 'no (CasADi virtual machine)'}; "
          "ratios: baseline time / suspopt time")


if __name__ == "__main__":
    main()
