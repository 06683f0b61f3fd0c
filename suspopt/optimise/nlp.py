"""Transcription of a :class:`~.problem.Problem` into one CasADi NLP, and its IPOPT solve.

Decision vector: the scaled moves of the design variables; at every (axle, travel
station) a target needs, the knuckle pose and the pose sensitivities its metrics need
(:mod:`.stations`); one epigraph variable per minimax target. Constraints: kinematic
closure and the sensitivity equations at every station (equalities), the
assembly-branch guards (every station keeps the baseline's branch), and the targets
(bands scaled by their tolerance or their unit's nominal size). Objective: the targets'
goal terms plus a small penalty on the moves, so that among equally good designs the one
nearest the baseline is chosen. Exact first and second derivatives: the Hessian by the
chain rule through the stations.

The targets' goals are the NLP's parameters and their bounds its constraint bounds, so
problems that differ only in what they ask (a sweep over a target's goal or bound) share
one transcription and one IPOPT instance.

A problem with no feasible point is re-solved elastically (targets relaxed with
slacks, closure and bounds kept) to name the targets in conflict.
"""

from __future__ import annotations

import dataclasses
import hashlib
import time
from collections import OrderedDict
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from ..errors import KinematicsError
from .problem import Problem
from .stations import NlpContext, derivatives, initial_blocks

MOVE_WEIGHT = 1e-3        # objective weight of the squared scaled moves
FEASIBLE = 1e-6           # largest scaled violation of a feasible point
PHYSICS_ROWS = ("closure", "sensitivity", "branch")   # never relaxed by the diagnosis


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


@dataclass
class _Transcription:
    x: ca.MX
    f: ca.MX
    g: ca.MX
    lbg: np.ndarray
    ubg: np.ndarray
    lbx: np.ndarray
    ubx: np.ndarray
    x0: np.ndarray
    rows: list[tuple[str, slice]]                 # (target name or a physics row, g rows)
    p: ca.MX                                      # the equal targets' goals
    p0: np.ndarray                                # ... their values for this problem
    predicted: ca.Function                        # x -> every target's station values
    n_moves: int
    blocks: list[tuple[str, str, list, ca.MX]]    # (axle, "q" or a sensitivity, stations, sym)
    derivatives: dict = field(default_factory=dict)   # grad_f, jac_g, hess_lag (structured)


def _band(t) -> tuple[float, float]:
    """The bounds of a target's scaled constraint rows."""
    s, m = t.scale, t.nlp_margin
    if t.kind == "equal":
        band = 1.0 - m / s
        return -band, band
    if t.kind == "bounds":
        return (-np.inf if t.lower is None else (t.lower + m) / s,
                np.inf if t.upper is None else (t.upper - m) / s)
    return -np.inf, 0.0                            # a minimax epigraph


def _goals(problem: Problem) -> np.ndarray:
    return np.array([t.goal for t in problem.targets if t.kind == "equal"], float)


def transcribe(problem: Problem) -> _Transcription:
    nv = len(problem.variables)
    xs = ca.MX.sym("xs", nv)
    goals = ca.MX.sym("goals", len(_goals(problem)))
    ctx = NlpContext(problem, xs)
    g, lbg, ubg, rows = [], [], [], []
    f = MOVE_WEIGHT * ca.sumsqr(xs) if nv else ca.MX(0)
    epi = []
    values = []
    k_goal = 0

    def add(name, expr, lo, hi):
        start = sum(e.numel() for e in g)
        g.append(expr)
        n = expr.numel()
        lbg.extend(np.broadcast_to(lo, n))
        ubg.extend(np.broadcast_to(hi, n))
        rows.append((name, slice(start, start + n)))

    for t in problem.targets:
        v = ca.vertcat(*(t.ref.evaluate(ctx, z) for z in t.stations))
        values.append(v)
        s = t.scale
        n = v.numel()
        if t.kind == "equal":
            goal = goals[k_goal]
            k_goal += 1
            add(t.name, (v - goal) / s, *_band(t))
            f += ca.sumsqr((v - goal) / s) / n
        elif t.kind == "bounds":
            add(t.name, v / s, *_band(t))
        elif t.kind == "curve":
            f += ca.sumsqr((v - t.curve_at(t.stations)) / s) / n
        else:
            sign = 1.0 if t.kind == "minimise" else -1.0
            if n == 1:
                f += sign * t.weight * v / s
            else:                                  # minimax: an epigraph variable
                e = ca.MX.sym(f"epi{len(epi)}")
                epi.append(e)
                add(t.name, sign * v / s - e, *_band(t))
                f += t.weight * e

    # the stations: poses, sensitivities, closure and branch guards; then the metrics
    stations, holders, vals = ctx.assemble(add)
    if holders:
        out = ca.graph_substitute([f] + g + values, holders, vals)
        f, g, values = out[0], out[1:1 + len(g)], out[1 + len(g):]
    g = ca.vertcat(*g)
    blocks = [b for st in stations for b in st.blocks]
    x = ca.vertcat(xs, *(ca.vec(b[3]) for b in blocks), *epi)
    derivs = derivatives(x, goals, f, g, stations)
    # f, g and the values in x alone: the station outputs are the mapped function
    phis, phi_values = [st.PHI for st in stations], [st.phi_value for st in stations]
    out = ca.graph_substitute([f, g] + values, phis, phi_values) if phis else [f, g] + values
    f, g, values = out[0], out[1], out[2:]
    x0 = np.concatenate([np.zeros(nv)] + initial_blocks(problem, blocks, problem.values())
                        + [np.zeros(len(epi))])
    lbx = np.concatenate([[(v.lower - v.baseline) / v.scale for v in problem.variables],
                          np.full(x.numel() - nv, -np.inf)])
    ubx = np.concatenate([[(v.upper - v.baseline) / v.scale for v in problem.variables],
                          np.full(x.numel() - nv, np.inf)])
    predicted = ca.Function("predicted", [x], values or [ca.MX(0)])
    tr = _Transcription(x, f, g, np.array(lbg, float), np.array(ubg, float),
                        lbx, ubx, x0, rows, goals, _goals(problem), predicted, nv,
                        blocks, derivs)
    if epi:                                       # start each epigraph at its extreme
        k = 0
        for t, val in zip(problem.targets, _station_values(tr, x0)):
            if t.kind in ("minimise", "maximise") and len(t.stations) > 1:
                sign = 1.0 if t.kind == "minimise" else -1.0
                tr.x0[x.numel() - len(epi) + k] = np.max(sign * val / t.scale)
                k += 1
    return tr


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


def _violation(tr: _Transcription, g) -> np.ndarray:
    g = np.asarray(g, float).ravel()
    return np.maximum(np.maximum(tr.lbg - g, g - tr.ubg), 0.0)


def problem_key(problem: Problem) -> str:
    """A digest of everything the NLP is made from, but the targets' goals and bounds
    (its parameters and constraint bounds): equal digests, equal NLPs."""
    parts = [
        [(i.path, i.value) for i in problem.inputs],
        [(v.path, v.baseline, v.lower, v.upper, v.tie) for v in problem.variables],
        [(t.name, t.ref.name, t.kind, t.stations.tolist(), t.tolerance, t.lower is None,
          t.upper is None, t.margin, t.weight,
          None if t.curve is None else [c.tolist() for c in t.curve])
         for t in problem.targets],
        [(a, repr(am.model.options), am.model.pack(am.hardpoints).tolist())
         for a, am in problem.axles.items()],
        problem.states, problem.max_iterations, problem.tolerance,
        [d.outputs for d in problem.derived],
        sorted((k, repr(v)) for k, v in problem.settings.items())]
    return hashlib.sha256(repr(parts).encode()).hexdigest()


_CACHE: OrderedDict = OrderedDict()       # (problem key, what) -> transcription or solver
CACHE_SIZE = 32


def _cached(key, build):
    """Built once per problem in this process: multi-start, the elastic diagnosis and
    sweeps solve the same NLP again, and building it costs as much as solving it."""
    if key not in _CACHE:
        _CACHE[key] = build()
        while len(_CACHE) > CACHE_SIZE:
            _CACHE.popitem(last=False)
    _CACHE.move_to_end(key)
    return _CACHE[key]


def transcription(problem: Problem) -> _Transcription:
    """The problem's transcription (cached by :func:`problem_key`), with its own goals
    and target bounds."""
    tr = _cached((problem_key(problem), "transcription"), lambda: transcribe(problem))
    lbg, ubg = tr.lbg.copy(), tr.ubg.copy()
    spans = dict(tr.rows)
    for t in problem.targets:
        if t.name in spans:
            lbg[spans[t.name]], ubg[spans[t.name]] = _band(t)
    return dataclasses.replace(tr, lbg=lbg, ubg=ubg, p0=_goals(problem))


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
    return _cached(key, build)


def _ipopt(tr: _Transcription, problem: Problem, x0, progress=None, f=None, g=None,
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
        viol = _violation(tr, sol["g"]).max(initial=0.0)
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


def _predicted(problem: Problem, tr: _Transcription, x) -> dict[str, float]:
    return {t.name: t.reduce(v, t.stations)
            for t, v in zip(problem.targets, _station_values(tr, x))}


def _station_values(tr: _Transcription, x) -> list[np.ndarray]:
    """Every target's values at its NLP stations, at x."""
    vals = tr.predicted(x)
    return [np.array(v).ravel() for v in (vals if isinstance(vals, (list, tuple)) else [vals])]


def _scattered_starts(problem: Problem, tr: _Transcription) -> list[np.ndarray]:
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


def _diagnose(problem: Problem, tr: _Transcription, result: NlpResult, xopt) -> None:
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
        phys = _violation(tr, np.array(sol["g"]).ravel())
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
        if stats2["success"] and _violation(tr, sol2["g"]).max(initial=0) <= FEASIBLE:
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
    """What holds target ``name`` (an equal or curve target: a term of the objective)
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
    goal = t.curve_at(t.stations) if t.kind == "curve" else t.goal
    term = ca.sumsqr((v - goal) / t.scale) / v.numel()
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
