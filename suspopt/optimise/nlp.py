"""The IPOPT solve of a :class:`~.problem.Problem`'s transcription (:mod:`.transcription`),
read back by name; multi-start, and what holds a target at the optimum.

A problem with no feasible point is re-solved elastically (targets relaxed with
slacks, closure and bounds kept) to name the targets in conflict.
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from ..errors import KinematicsError
from .problem import Problem
from .stations import initial_blocks
from .transcription import (PHYSICS_ROWS, Transcription, cached, problem_key,
                            station_values, transcription, violation)

FEASIBLE = 1e-6           # largest scaled violation of a feasible point


@dataclass
class NlpResult:
    """The solve read back by name."""

    status: str                                  # "optimal" | "infeasible" | "failed"
    values: dict[str, float]                     # every input path -> value
    predicted: dict[str, float]                  # target name -> NLP value
    message: str = ""
    iterations: int = 0
    time_s: float = 0.0
    history: list[dict] = field(default_factory=list)
    kkt: dict = field(default_factory=dict)
    conflicts: list[str] = field(default_factory=list)
    objective: float = float("nan")
    starts: int = 1
    #: the IPOPT solution itself (scaled decision vector and multipliers), None when no
    #: IPOPT solve gave the result (an analysis, the convex rate layer)
    x: np.ndarray | None = field(default=None, repr=False)
    lam_g: np.ndarray | None = field(default=None, repr=False)
    lam_x: np.ndarray | None = field(default=None, repr=False)


class _Progress(ca.Callback):
    """IPOPT iteration callback: objective and constraint violation to a reporter."""

    def __init__(self, nx, ng):
        ca.Callback.__init__(self)
        self.nx, self.ng = nx, ng
        self.reset(None, None, None)
        self.construct("progress", {})

    def reset(self, lbg, ubg, report):
        self.lbg, self.ubg, self.report, self.k = lbg, ubg, report, 0

    def get_n_in(self):
        return ca.nlpsol_n_out()

    def get_n_out(self):
        return 1

    def get_name_in(self, i):
        return ca.nlpsol_out(i)

    def get_name_out(self, i):
        return "ret"

    def get_sparsity_in(self, i):
        n = ca.nlpsol_out(i)
        if n == "f":
            return ca.Sparsity.scalar()
        if n in ("x", "lam_x"):
            return ca.Sparsity.dense(self.nx)
        if n in ("g", "lam_g"):
            return ca.Sparsity.dense(self.ng)
        return ca.Sparsity(0, 0)

    def eval(self, arg):
        if self.report is None:
            return [0]
        g = np.array(arg[2]).ravel()
        viol = float(np.max(np.maximum(self.lbg - g, g - self.ubg), initial=0.0))
        self.report(self.k, float(arg[1]), max(viol, 0.0))
        self.k += 1
        return [0]


def _solver(key, x, p, f, g, problem: Problem, derivs=None):
    def build():
        hook = _Progress(x.numel(), g.numel())
        opts = {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes",
                "ipopt.max_iter": problem.max_iterations, "ipopt.tol": problem.tolerance,
                "ipopt.constr_viol_tol": 1e-9, "ipopt.acceptable_iter": 0,
                "iteration_callback": hook}
        if derivs:                     # the structured derivatives: built in milliseconds
            opts.update(derivs)
        if any(t.ref.quantity.costly_hessian for t in problem.targets):
            # second derivatives through hundreds of frequency-response solves cost more
            # than the quasi-Newton iterations they save
            opts.pop("hess_lag", None)
            opts["ipopt.hessian_approximation"] = "limited-memory"
        else:                          # inlined SX: slower to build, ~10x faster to run
            opts["expand"] = True
        return ca.nlpsol("suspopt", "ipopt", {"x": x, "p": p, "f": f, "g": g}, opts), hook
    return cached(key, build)


def _ipopt(tr: Transcription, problem: Problem, x0, progress=None, f=None, g=None,
           x=None, lbx=None, ubx=None, lbg=None, ubg=None):
    own = f is None and x is None and g is None      # the transcription's own NLP
    x = tr.x if x is None else x
    g = tr.g if g is None else g
    lbg = tr.lbg if lbg is None else lbg
    ubg = tr.ubg if ubg is None else ubg
    key = (problem_key(problem), "solver" if own else "elastic")
    solver, hook = _solver(key, x, tr.p, tr.f if f is None else f, g, problem,
                           tr.derivatives if own else None)
    hook.reset(lbg, ubg, progress)
    sol = solver(x0=x0, p=tr.p0, lbx=tr.lbx if lbx is None else lbx,
                 ubx=tr.ubx if ubx is None else ubx, lbg=lbg, ubg=ubg)
    return sol, solver.stats()


def solve(problem: Problem, progress=None, start: dict[str, float] | None = None,
          fixed: dict[str, float] | None = None) -> NlpResult:
    """Transcribe and solve; the best of ``problem.multi_start`` starts is kept.
    ``start``: values for some variables to start from (a warm start) instead of their
    baselines; the poses start from the baseline's. ``fixed``: variables held at a value
    by their bounds for this solve (a sweep's inputs: the transcription and the IPOPT
    instance are the problem's, built once for every value)."""
    t0 = time.perf_counter()
    tr = transcription(problem)
    if fixed:
        lbx, ubx = tr.lbx.copy(), tr.ubx.copy()
        for k, v in enumerate(problem.variables):
            if v.path in fixed:
                lbx[k] = ubx[k] = (fixed[v.path] - v.baseline) / v.scale
        tr = dataclasses.replace(tr, lbx=lbx, ubx=ubx, x0=np.clip(tr.x0, lbx, ubx))
    if tr.n_moves == 0:                           # nothing free: an analysis
        return NlpResult("optimal", problem.values(), _predicted(problem, tr, tr.x0),
                         message="no free variables: analysis", time_s=0.0)
    first = tr.x0
    if start:
        first = tr.x0.copy()
        for k, v in enumerate(problem.variables):
            if v.path in start and not (fixed and v.path in fixed):
                first[k] = (start[v.path] - v.baseline) / v.scale
    starts = [first] + _scattered_starts(problem, tr)
    best = None
    iterations = 0
    for x0 in starts:
        sol, stats = _ipopt(tr, problem, x0, progress if x0 is first else None)
        iterations += stats["iter_count"]
        xopt = np.array(sol["x"]).ravel()
        viol = violation(tr, sol["g"]).max(initial=0.0)
        ok = stats["success"] and viol <= FEASIBLE
        cand = (not ok, float(sol["f"]), xopt, sol, stats, viol)
        if best is None or cand[:2] < best[:2]:
            best = cand
    failed, fval, xopt, sol, stats, viol = best
    hist = stats.get("iterations") or {"obj": [], "inf_pr": [], "inf_du": []}
    result = NlpResult(
        "optimal" if not failed else "failed", _values(problem, xopt),
        _predicted(problem, tr, xopt), message=stats["return_status"],
        iterations=iterations, objective=fval, starts=len(starts),
        history=[{"iteration": k, "objective": o, "inf_pr": p, "inf_du": d}
                 for k, (o, p, d) in enumerate(zip(hist["obj"], hist["inf_pr"],
                                                     hist["inf_du"]))],
        kkt={"return_status": stats["return_status"],
             "primal_infeasibility": float(viol),
             "dual_infeasibility": float(hist["inf_du"][-1]) if hist["inf_du"] else None,
             "objective": fval})
    _keep(result, sol, xopt)
    if failed:
        _diagnose(problem, tr, result, xopt)
    result.time_s = time.perf_counter() - t0
    return result


def _keep(result: NlpResult, sol, x) -> None:
    result.x = np.asarray(x, float).ravel()
    result.lam_g = np.array(sol["lam_g"]).ravel()
    result.lam_x = np.array(sol["lam_x"]).ravel()


def _values(problem: Problem, xopt) -> dict[str, float]:
    moved = {v.path: v.baseline + v.scale * float(xopt[k])
             for k, v in enumerate(problem.variables)}
    return problem.values(moved)


def _predicted(problem: Problem, tr: Transcription, x) -> dict[str, float]:
    return {t.name: t.reduce(v, t.stations)
            for t, v in zip(problem.targets, station_values(tr, x))}

def _scattered_starts(problem: Problem, tr: Transcription) -> list[np.ndarray]:
    """Multi-start points: moves scattered over half the bounds (seeded), poses by the
    continuation solver at each scattered design; starts it cannot assemble are skipped."""
    rng = np.random.default_rng(problem.seed)
    out = []
    nv = tr.n_moves
    for _ in range(problem.multi_start - 1):
        xs = 0.5 * rng.uniform(tr.lbx[:nv], tr.ubx[:nv])
        xs = np.where(tr.lbx[:nv] == tr.ubx[:nv], tr.lbx[:nv], xs)   # fixed stay put
        try:
            blocks = initial_blocks(problem, tr.blocks, _values(problem, xs))
        except KinematicsError:
            continue
        x0 = tr.x0.copy()
        x0[:nv] = xs
        x0[nv:nv + sum(b.size for b in blocks)] = np.concatenate(blocks)
        out.append(x0)
    return out


def _diagnose(problem: Problem, tr: Transcription, result: NlpResult, xopt) -> None:
    """Elastic re-solve: every target row gets slacks; what needs slack is in conflict,
    with the satisfied targets that hold it back (largest multipliers).

    The L1 slacks of one elastic solve may spread a violation over targets that only
    ease it (a gain relaxed so a toe band that no move can meet misses by less), so each
    target needing slack is also solved alone (the other targets' rows free): one that
    needs slack alone cannot be met by any design within the bounds, and is named by
    itself; the rest are diagnosed again without it."""
    target_rows = [(n, sl) for n, sl in tr.rows if n not in PHYSICS_ROWS]
    idx = np.concatenate([np.arange(sl.start, sl.stop) for _, sl in target_rows]) \
        if target_rows else np.array([], int)
    m = len(idx)
    sp, sn = ca.MX.sym("sp", m), ca.MX.sym("sn", m)
    select = ca.DM(ca.Sparsity.triplet(tr.g.numel(), m, [int(i) for i in idx],
                                       list(range(m))), 1.0)
    relax = ca.mtimes(select, sn - sp)
    x = ca.vertcat(tr.x, sp, sn)
    f = ca.sum1(sp) + ca.sum1(sn) + 1e-6 * ca.sumsqr(tr.x[:tr.n_moves])
    g_of = ca.Function("g", [tr.x, tr.p], [tr.g])
    lbx = np.concatenate([tr.lbx, np.zeros(2 * m)])
    ubx = np.concatenate([tr.ubx, np.full(2 * m, np.inf)])

    def elastic(free=(), start=None):
        """The elastic solve with the rows of the targets ``free`` unbounded: (x, per
        target (name, largest slack, largest multiplier), physics kept, success)."""
        lbg, ubg = tr.lbg.copy(), tr.ubg.copy()
        for n, sl in target_rows:
            if n in free:
                lbg[sl], ubg[sl] = -np.inf, np.inf
        x_start = xopt if start is None else start
        viol0 = np.maximum(np.maximum(lbg - np.array(g_of(x_start, tr.p0)).ravel(), 0.0),
                           np.array(g_of(x_start, tr.p0)).ravel() - ubg)
        viol0 = np.maximum(viol0, 0.0)
        x0 = np.concatenate([x_start, viol0[idx], viol0[idx]])
        sol, stats = _ipopt(tr, problem, x0, f=f, g=tr.g + relax, x=x, lbx=lbx, ubx=ubx,
                            lbg=lbg, ubg=ubg)
        xs = np.array(sol["x"]).ravel()
        slack = xs[tr.x.numel():tr.x.numel() + m] + xs[tr.x.numel() + m:]
        lam = np.abs(np.array(sol["lam_g"]).ravel())
        phys = violation(tr, np.array(sol["g"]).ravel())
        closure_ok = all(phys[sl].max(initial=0) <= 1e-6 for n, sl in tr.rows
                         if n in PHYSICS_ROWS)
        per, pos = [], 0
        for name, sl in target_rows:
            n = sl.stop - sl.start
            per.append((name, slack[pos:pos + n].max(initial=0.0),
                        lam[sl].max(initial=0.0)))
            pos += n
        return xs[:tr.x.numel()], per, closure_ok, stats

    def split(per, free=()):
        violated = [(s, n) for n, s, _ in per if s > FEASIBLE and n not in free]
        holding = [(la, n) for n, s, la in per
                   if s <= FEASIBLE and la > 1e-6 and n not in free]
        return sorted(violated, reverse=True), holding

    xe, per, closure_ok, stats = elastic()
    violated, holding = split(per)
    spec = {t.name: t for t in problem.targets}
    if violated and closure_ok and stats["success"]:
        result.status = "infeasible"
        result.values = _values(problem, xe)
        result.predicted = _predicted(problem, tr, xe)
        others = {n for n, _ in target_rows}
        alone = []
        for _, name in violated:                 # which of them no design can meet
            _, per1, ok1, st1 = elastic(free=others - {name}, start=xe)
            s1 = dict((n, s) for n, s, _ in per1)[name]
            if ok1 and st1["success"] and s1 > FEASIBLE:
                alone.append((s1, name))
        if alone:
            names_alone = {n for _, n in alone}
            _, per2, ok2, st2 = elastic(free=names_alone, start=xe)
            missed, holding = split(per2, names_alone) if ok2 and st2["success"] else ([], [])
        else:
            missed = violated
        held = [n for _, n in sorted(holding, reverse=True)[:3]]   # largest multipliers
        result.conflicts = [n for _, n in sorted(alone, reverse=True)] + \
            [n for _, n in missed] + (held if missed else [])
        parts = []
        if alone:
            parts.append("cannot meet " + ", ".join(
                f"{n} (no design within the variables' bounds reaches it: misses by "
                f"{s * spec[n].scale:.3g} {spec[n].unit})"
                for s, n in sorted(alone, reverse=True)))
        if missed:
            worst = ", ".join(f"{n} (misses by {s * spec[n].scale:.3g} {spec[n].unit})"
                              for s, n in missed)
            parts.append(("cannot also meet " if alone else "cannot meet ") + worst + (
                f"; in conflict with {', '.join(held)}" if held else ""))
        result.message = "; ".join(parts)
    elif not violated and closure_ok and stats["success"]:
        # the targets can all be met: the first solve stalled; restart from here
        sol2, stats2 = _ipopt(tr, problem, xe)
        x2 = np.array(sol2["x"]).ravel()
        if stats2["success"] and violation(tr, sol2["g"]).max(initial=0) <= FEASIBLE:
            result.status = "optimal"
            result.values = _values(problem, x2)
            result.predicted = _predicted(problem, tr, x2)
            result.message = stats2["return_status"] + " (after an elastic restart)"
            result.iterations += stats["iter_count"] + stats2["iter_count"]
            _keep(result, sol2, x2)
    else:
        result.message = f"IPOPT: {result.message}; no consistent design found"


ACTIVE = 1e-5             # a scaled row or move this near its bound is active
LIMIT_SHARE = 0.05        # a limit named carries at least 5 % of what holds the target


def limited_by(problem: Problem, result: NlpResult, name: str) -> list[dict]:
    """What holds target ``name`` (a soft target: its pull is a term of the objective)
    where it is at the converged solution: the active variable bounds and target bands
    whose gradients carry its objective term's gradient.

    In the tangent space of the physics rows (closure and sensitivities, always
    active), the gradient of the target's term is split over the active constraints'
    gradients (least squares); each constraint that pushes against its bound is named
    with its share of what holds the target (at least LIMIT_SHARE), largest first."""
    from scipy.linalg import null_space

    if result.x is None or result.lam_g is None:
        return []
    tr = transcription(problem)
    k, t = next((k, t) for k, t in enumerate(problem.targets) if t.name == name)
    x = result.x
    xs = ca.MX.sym("x", tr.x.numel())
    vals = tr.predicted(xs)
    v = (vals if isinstance(vals, (list, tuple)) else [vals])[k]
    term = t.pull(v)
    grad = np.array(ca.Function("grad", [xs], [ca.gradient(term, xs)])(x)).ravel()
    g, jac = tr.derivatives["jac_g"](x, tr.p0)
    g, jac = np.array(g).ravel(), np.array(ca.densify(jac))
    phys = np.concatenate([np.arange(sl.start, sl.stop) for n, sl in tr.rows
                           if n in ("closure", "sensitivity")] or [np.array([], int)])
    Z = null_space(jac[phys]) if phys.size else np.eye(x.size)
    cols, labels = [], []
    for n, sl in tr.rows:
        if n in ("closure", "sensitivity") or n == name:
            continue
        for i in range(sl.start, sl.stop):
            for side, bound, sign in (("lower", tr.lbg[i], -1.0), ("upper", tr.ubg[i], 1.0)):
                if np.isfinite(bound) and abs(g[i] - bound) <= ACTIVE * max(1.0, abs(bound)):
                    cols.append(jac[i])
                    labels.append((n, "assembly-branch guard" if n == "branch" else "target",
                                   side, sign))
    for j, var in enumerate(problem.variables):
        for side, bound, sign in (("lower", tr.lbx[j], -1.0), ("upper", tr.ubx[j], 1.0)):
            if abs(x[j] - bound) <= ACTIVE * max(1.0, abs(bound)):
                e = np.zeros(x.size)
                e[j] = 1.0
                cols.append(e)
                labels.append((var.path, "variable bound", side, sign))
    r = Z.T @ grad
    if not cols or np.linalg.norm(r) == 0:
        return []
    A = Z.T @ np.array(cols).T                     # reduced gradients of the active limits
    c = np.linalg.lstsq(A, -r, rcond=None)[0]     # r + A c = 0, c >= 0 pushing outwards
    push = {}
    for cj, aj, (n, kind, side, sign) in zip(c, A.T, labels):
        p = float(sign * cj * np.linalg.norm(aj))       # > 0: it holds the target back
        if p > 0:
            key = (n, kind, side)
            push[key] = push.get(key, 0.0) + p         # a band's rows over travel: summed
    total = sum(push.values())
    out = {k: p / total for k, p in push.items() if p >= LIMIT_SHARE * total}
    return [{"name": n, "kind": kind, "bound": side, "share": round(sh, 3)}
            for (n, kind, side), sh in sorted(out.items(), key=lambda kv: -kv[1])]
