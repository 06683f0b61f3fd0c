"""Transcription of a :class:`~.problem.Problem` into one CasADi NLP, and its IPOPT solve.

Decision vector: the scaled moves of the design variables, the knuckle pose at every
(axle, travel station) a target needs, and one epigraph variable per minimax target.
Constraints: kinematic closure at every station (equalities, mm), the assembly-branch
guards (every station keeps the baseline's branch), and the targets (bands scaled by
their tolerance or their unit's nominal size). Objective: the targets' goal terms plus a
small penalty on the moves, so that among equally good designs the one nearest the
baseline is chosen. Exact first and second derivatives come from CasADi.

A problem with no feasible point is re-solved elastically (targets relaxed with
slacks, closure and bounds kept) to name the targets in conflict.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from ..errors import KinematicsError
from ..kinematics.model import SENSITIVITIES
from ..kinematics.solver import CornerSolver
from .problem import Problem, TargetSpec

MOVE_WEIGHT = 1e-3        # objective weight of the squared scaled moves
BRANCH_MARGIN = 0.02      # a branch indicator keeps >= 2 % of its design magnitude
FEASIBLE = 1e-6           # largest scaled violation of a feasible point
PHYSICS_ROWS = ("closure", "sensitivity", "branch")   # never relaxed by the diagnosis
POSE_SCALE = np.array([1.0, 1.0, 1.0, 0.01, 0.01, 0.01])   # mm and Cayley parameters
SENS_SCALE = {"qz": np.array([1.0, 1.0, 1.0, 1e-3, 1e-3, 1e-3]),
              "qzz": np.array([1e-3, 1e-3, 1e-3, 1e-5, 1e-5, 1e-5]),
              "qr": np.array([0.1, 0.1, 0.1, 1e-3, 1e-3, 1e-3])}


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


class NlpContext:
    """Evaluation context of the quantities inside the NLP (see :mod:`.quantities`)."""

    def __init__(self, problem: Problem, xs):
        self.problem = problem
        self.expr = {i.path: ca.MX(i.value) for i in problem.inputs}
        for k, v in enumerate(problem.variables):
            delta = v.scale * xs[k]
            self.expr[v.path] = v.baseline + delta
            for t in v.tie:
                self.expr[t] = problem.inputs.get(t).value + delta
        self.poses: dict[tuple[str, float], ca.MX] = {}      # scaled pose symbols
        self.sens: dict[tuple[str, float, str], ca.MX] = {}  # scaled sensitivity symbols
        self._p: dict[tuple[str, str], ca.MX] = {}

    def input(self, path: str):
        return self.expr[path]

    def p(self, axle: str, state: str):
        state = self.problem.state(state)
        if (axle, state) not in self._p:
            paths = self.problem.axles[axle].param_paths(state)
            self._p[axle, state] = ca.vertcat(*(self.expr[p] for p in paths))
        return self._p[axle, state]

    def pose(self, axle: str, z: float):
        """The knuckle pose at travel z: exactly zero at the design position, else a
        decision variable held by the closure constraints."""
        z = float(z)
        if z == 0.0:
            return ca.MX.zeros(6)
        if (axle, z) not in self.poses:
            self.poses[axle, z] = ca.MX.sym(f"q_{axle}_{z:g}", 6)
        return self.poses[axle, z] * POSE_SCALE

    def sensitivity(self, axle: str, z: float, kind: str):
        """A pose sensitivity at travel z (see :data:`SENSITIVITIES`): a decision
        variable held by the model's sensitivity equations."""
        key = (axle, float(z), kind)
        if key not in self.sens:
            self.sens[key] = ca.MX.sym(f"{kind}_{axle}_{z:g}", 6)
        return self.sens[key] * SENS_SCALE[kind]

    def metric(self, axle: str, name: str, z: float, state: str):
        f, needs = self.problem.axles[axle].model.lifted_metric(name)
        if "qzz" in needs:                       # its equation involves dq/dz too
            self.sensitivity(axle, z, "qz")
        sens = [self.sensitivity(axle, z, k) for k in needs]
        return f(self.pose(axle, z), float(z), self.p(axle, state), *sens)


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
    rows: list[tuple[str, slice]]                 # (target name or "closure"/"branch", g rows)
    predicted: ca.Function                        # x -> every target's station values
    n_moves: int
    pose_keys: list[tuple[str, float]]            # (axle, travel) of each pose block
    sens_keys: list[tuple[str, float, str]]       # (axle, travel, kind) of each sensitivity


def transcribe(problem: Problem) -> _Transcription:
    nv = len(problem.variables)
    xs = ca.MX.sym("xs", nv)
    ctx = NlpContext(problem, xs)
    g, lbg, ubg, rows = [], [], [], []
    f = MOVE_WEIGHT * ca.sumsqr(xs) if nv else ca.MX(0)
    epi, epi0 = [], []
    values = []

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
            add(t.name, (v - t.goal) / s, -1.0, 1.0)
            f += ca.sumsqr((v - t.goal) / s) / n
        elif t.kind == "bounds":
            add(t.name, v / s, -np.inf if t.lower is None else t.lower / s,
                np.inf if t.upper is None else t.upper / s)
        elif t.kind == "curve":
            f += ca.sumsqr((v - t.curve_at(t.stations)) / s) / n
        else:
            sign = 1.0 if t.kind == "minimise" else -1.0
            if n == 1:
                f += sign * t.weight * v / s
            else:                                  # minimax: an epigraph variable
                e = ca.MX.sym(f"epi{len(epi)}")
                epi.append(e)
                epi0.append(np.nan)                # filled from the initial poses
                add(t.name, sign * v / s - e, -np.inf, 0.0)
                f += t.weight * e

    # closure and branch guards at every station any target uses, design included
    for axle_name, am in problem.axles.items():
        p = ctx.p(axle_name, "")
        zs = sorted({z for (a, z) in ctx.poses if a == axle_name})
        b0 = np.array(am.model.branch(np.zeros(6), 0.0, am.model.pack(am.hardpoints))).ravel()
        for z in [0.0] + zs:
            q = ctx.pose(axle_name, z)
            if z != 0.0:
                add("closure", am.model.closure_expr(q, z, 0.0, p), 0.0, 0.0)
            add("branch", np.sign(b0) * am.model.branch(q, 0.0, p) / np.abs(b0),
                BRANCH_MARGIN, np.inf)
        for z in sorted({z for (a, z, _) in ctx.sens if a == axle_name}):
            have = {k: ctx.sensitivity(axle_name, z, k) if (axle_name, z, k) in ctx.sens
                    else ca.MX.zeros(6) for k in SENSITIVITIES}
            res = am.model.sensitivity(ctx.pose(axle_name, z), z, p,
                                       *(have[k] for k in SENSITIVITIES))
            for k, r in zip(SENSITIVITIES, res):
                if (axle_name, z, k) in ctx.sens:
                    add("sensitivity", r, 0.0, 0.0)

    pose_keys = list(ctx.poses)
    sens_keys = list(ctx.sens)
    x = ca.vertcat(xs, *(ctx.poses[k] for k in pose_keys), *(ctx.sens[k] for k in sens_keys),
                   *epi)
    blocks = initial_blocks(problem, pose_keys, sens_keys, problem.values())
    x0 = np.concatenate([np.zeros(nv)] + blocks + [np.zeros(len(epi))])
    lbx = np.concatenate([[(v.lower - v.baseline) / v.scale for v in problem.variables],
                          np.full(x.numel() - nv, -np.inf)])
    ubx = np.concatenate([[(v.upper - v.baseline) / v.scale for v in problem.variables],
                          np.full(x.numel() - nv, np.inf)])
    predicted = ca.Function("predicted", [x], values or [ca.MX(0)])
    tr = _Transcription(x, f, ca.vertcat(*g), np.array(lbg, float), np.array(ubg, float),
                        lbx, ubx, x0, rows, predicted, nv, pose_keys, sens_keys)
    if epi:                                       # start each epigraph at its extreme
        vals = predicted(x0)
        vals = vals if isinstance(vals, (list, tuple)) else [vals]
        k = 0
        for t, val in zip(problem.targets, vals):
            if t.kind in ("minimise", "maximise") and len(t.stations) > 1:
                sign = 1.0 if t.kind == "minimise" else -1.0
                tr.x0[x.numel() - len(epi) + k] = np.max(sign * np.array(val).ravel() / t.scale)
                k += 1
    return tr


def initial_blocks(problem: Problem, pose_keys, sens_keys, values) -> list[np.ndarray]:
    """Scaled initial poses and sensitivities at the stations for the design at
    ``values``, by the continuation solver (so the start satisfies the closure)."""
    q0 = {}
    for axle in {a for a, _ in pose_keys} | {a for a, _, _ in sens_keys}:
        am = problem.axles[axle]
        zs = sorted({z for a, z in pose_keys if a == axle} |
                    {z for a, z, _ in sens_keys if a == axle})
        hp = am.hardpoints_at(values, problem.states[0])
        sol = CornerSolver(hp).solve(np.array(zs))
        p = am.model.pack(hp)
        for j, z in enumerate(zs):
            q0[axle, z] = sol.q[:, j]
            sv = am.model.sensitivity_values(sol.q[:, j], z, p)
            for k, v in zip(SENSITIVITIES, sv):
                q0[axle, z, k] = np.array(v).ravel()
    return [q0[k] / POSE_SCALE for k in pose_keys] + \
        [q0[k] / SENS_SCALE[k[2]] for k in sens_keys]


class _Progress(ca.Callback):
    """IPOPT iteration callback: objective and constraint violation to a reporter."""

    def __init__(self, nx, ng, lbg, ubg, report):
        ca.Callback.__init__(self)
        self.nx, self.ng, self.lbg, self.ubg, self.report = nx, ng, lbg, ubg, report
        self.k = 0
        self.construct("progress", {})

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
        g = np.array(arg[2]).ravel()
        viol = float(np.max(np.maximum(self.lbg - g, g - self.ubg), initial=0.0))
        self.report(self.k, float(arg[1]), max(viol, 0.0))
        self.k += 1
        return [0]


def _violation(tr: _Transcription, g) -> np.ndarray:
    g = np.asarray(g, float).ravel()
    return np.maximum(np.maximum(tr.lbg - g, g - tr.ubg), 0.0)


def _ipopt(tr: _Transcription, problem: Problem, x0, progress=None, f=None, g=None,
           x=None, lbx=None, ubx=None, lbg=None, ubg=None):
    opts = {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes",
            "ipopt.max_iter": problem.max_iterations, "ipopt.tol": problem.tolerance,
            "ipopt.constr_viol_tol": 1e-9, "ipopt.acceptable_iter": 0,
            # inline the per-station functions: the SX Hessian evaluates ~10x faster
            "expand": True}
    x = tr.x if x is None else x
    g = tr.g if g is None else g
    lbg = tr.lbg if lbg is None else lbg
    ubg = tr.ubg if ubg is None else ubg
    if progress is not None:
        cb = _Progress(x.numel(), g.numel(), lbg, ubg, progress)
        opts["iteration_callback"] = cb
    solver = ca.nlpsol("suspopt", "ipopt", {"x": x, "f": tr.f if f is None else f, "g": g},
                       opts)
    sol = solver(x0=x0, lbx=tr.lbx if lbx is None else lbx, ubx=tr.ubx if ubx is None else ubx,
                 lbg=lbg, ubg=ubg)
    return sol, solver.stats()


def solve(problem: Problem, progress=None) -> NlpResult:
    """Transcribe and solve; the best of ``problem.multi_start`` starts is kept."""
    t0 = time.perf_counter()
    tr = transcribe(problem)
    if tr.n_moves == 0:                           # nothing free: an analysis
        return NlpResult("optimal", problem.values(), _predicted(problem, tr, tr.x0),
                         message="no free variables: analysis", time_s=0.0)
    starts = [tr.x0] + _scattered_starts(problem, tr)
    best = None
    iterations = 0
    for x0 in starts:
        sol, stats = _ipopt(tr, problem, x0, progress if x0 is tr.x0 else None)
        iterations += stats["iter_count"]
        xopt = np.array(sol["x"]).ravel()
        viol = _violation(tr, sol["g"]).max(initial=0.0)
        ok = stats["success"] and viol <= FEASIBLE
        cand = (not ok, float(sol["f"]), xopt, sol, stats, viol)
        if best is None or cand[:2] < best[:2]:
            best = cand
    failed, fval, xopt, sol, stats, viol = best
    hist = stats["iterations"]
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
    if failed:
        _diagnose(problem, tr, result, xopt)
    result.time_s = time.perf_counter() - t0
    return result


def _values(problem: Problem, xopt) -> dict[str, float]:
    moved = {v.path: v.baseline + v.scale * float(xopt[k])
             for k, v in enumerate(problem.variables)}
    return problem.values(moved)


def _predicted(problem: Problem, tr: _Transcription, x) -> dict[str, float]:
    vals = tr.predicted(x)
    vals = vals if isinstance(vals, (list, tuple)) else [vals]
    return {t.name: t.reduce(np.array(v).ravel()) for t, v in zip(problem.targets, vals)}


def _scattered_starts(problem: Problem, tr: _Transcription) -> list[np.ndarray]:
    """Multi-start points: moves scattered over half the bounds (seeded), poses by the
    continuation solver at each scattered design; starts it cannot assemble are skipped."""
    rng = np.random.default_rng(problem.seed)
    out = []
    nv = tr.n_moves
    for _ in range(problem.multi_start - 1):
        xs = 0.5 * rng.uniform(tr.lbx[:nv], tr.ubx[:nv])
        try:
            blocks = initial_blocks(problem, tr.pose_keys, tr.sens_keys,
                                    _values(problem, xs))
        except KinematicsError:
            continue
        x0 = tr.x0.copy()
        x0[:nv] = xs
        n = 6 * (len(tr.pose_keys) + len(tr.sens_keys))
        x0[nv:nv + n] = np.concatenate(blocks) if blocks else []
        out.append(x0)
    return out


def _diagnose(problem: Problem, tr: _Transcription, result: NlpResult, xopt) -> None:
    """Elastic re-solve: every target row gets slacks; what needs slack is in conflict,
    with the satisfied targets that hold it back (largest multipliers)."""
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
    viol0 = _violation(tr, ca.Function("g", [tr.x], [tr.g])(xopt))
    s0 = np.zeros(m)
    x0 = np.concatenate([xopt, s0 + viol0[idx], s0 + viol0[idx]])
    lbx = np.concatenate([tr.lbx, np.zeros(2 * m)])
    ubx = np.concatenate([tr.ubx, np.full(2 * m, np.inf)])
    sol, stats = _ipopt(tr, problem, x0, f=f, g=tr.g + relax, x=x, lbx=lbx, ubx=ubx)
    xs = np.array(sol["x"]).ravel()
    slack = xs[tr.x.numel():tr.x.numel() + m] + xs[tr.x.numel() + m:]
    lam = np.abs(np.array(sol["lam_g"]).ravel())
    g_el = np.array(sol["g"]).ravel()
    phys = _violation(tr, g_el)
    closure_ok = all(phys[sl].max(initial=0) <= 1e-6 for n, sl in tr.rows
                     if n in PHYSICS_ROWS)
    violated, holding = [], []
    pos = 0
    for name, sl in target_rows:
        n = sl.stop - sl.start
        s = slack[pos:pos + n].max(initial=0.0)
        if s > FEASIBLE:
            violated.append((s, name))
        elif lam[sl].max(initial=0.0) > 1e-6:
            holding.append((lam[sl].max(), name))
        pos += n
    xe = xs[:tr.x.numel()]
    if violated and closure_ok and stats["success"]:
        result.status = "infeasible"
        result.values = _values(problem, xe)
        result.predicted = _predicted(problem, tr, xe)
        result.conflicts = [n for _, n in sorted(violated, reverse=True)] + \
            [n for _, n in sorted(holding, reverse=True)[:3] if n not in
             {v for _, v in violated}]
        spec = {t.name: t for t in problem.targets}
        worst = ", ".join(f"{n} (misses by {s * spec[n].scale:.3g} {spec[n].unit})"
                          for s, n in sorted(violated, reverse=True))
        result.message = (f"cannot meet {worst}"
                          + (f"; in conflict with {', '.join(n for _, n in sorted(holding, reverse=True)[:3])}"
                             if holding else ""))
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
    else:
        result.message = f"IPOPT: {result.message}; no consistent design found"
