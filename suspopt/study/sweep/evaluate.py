"""Evaluating sweep points in batches: the vectorised analysis and the warm-started solves.

:class:`Analyser` turns every quantity of a study into ONE CasADi function of the swept
inputs and the knuckle poses at the travel stations the quantities read, built from the
same quantity expressions as the NLP (:class:`~suspopt.optimise.stations.NlpContext`):
the pose sensitivities are the model's exact ones at the given poses, so no physics is
written twice. A batch of designs is then a handful of mapped calls: the parameter
vectors, the compiled continuation path (tangent predictor and Newton per station,
``mapaccum``) over every design at once, the quantities, the curve metrics. A design
whose path fails the closure or assembly-branch check, or that a batched screen finds
may break the checks ``suspopt run`` applies to a corner (the hardpoint file's
plausibility rules, a singular or non-finite closure Jacobian or a dead point at the
design position), is built and solved alone by the careful continuation, which either
succeeds or says why the design is impossible (the point's recorded error): such a
point is ``failed``, never ``ok`` with numbers of a linkage that cannot exist. A
quantity of several values (one per load case or state) is reported as the one value
the verification reports: its largest or smallest part (:func:`reduction`).

:class:`Optimiser` solves one NLP per point, warm-started from the previous point of its
batch (its neighbour in the plan's order). Swept study inputs become decision
variables held fixed by their bounds, and swept target goals and bounds are the NLP's
parameters and constraint bounds, so every point reuses one transcription and one
IPOPT instance (:mod:`suspopt.optimise.transcription` caches it by the problem's
digest).
"""

from __future__ import annotations

import dataclasses
import math

import casadi as ca
import numpy as np

from ...errors import InputError, KinematicsError
from ...geometry import names as N
from ...geometry.layouts import COINCIDENT_MM
from ...kinematics.batched import evaluate
from ...kinematics.compiled import compiled
from ...kinematics.solver import SINGULAR_COND, CornerSolver
from ...kinematics.metrics import METRICS
from ...optimise.nlp import solve
from ...optimise.problem import DesignVariable, Problem
from ...optimise.quantities import resolve
from ...optimise.stations import POSE_SCALE, SENS_SCALE, NlpContext
from ...kinematics.model import SENSITIVITIES
from ..loader import Study
from .points import Plan, goal_target, point_study

HEAVY_NODES = 150       # MX nodes above which a quantity is compiled as an MX graph, not
                        # expanded to SX: the full-car spectral ride model (300-400 nodes,
                        # a mapped solve per frequency: millions of SX operations expanded)
OK = "ok"
#: optimise mode's columns after the quantities: the solve, and the variables' moves
#: from their study values (RMS and largest, in the variables' units)
SOLVER_COLUMNS = ("solver.objective", "solver.iterations", "moves.rms", "moves.max_abs")
FAILED = "failed"          # the geometry cannot reach a position, or a model is undefined

def reduce_parts(ref, v):
    """``v`` (every part of ``ref``; CasADi or numbers) as its one reported value."""
    parts = ref.quantity.parts            # as the verification reduces it
    size = v.numel() if isinstance(v, (ca.MX, ca.SX, ca.DM)) else np.asarray(v).size
    if size <= 1:
        return v
    if parts is None:
        raise InputError(f"{ref.name!r} has {size} values and no declared reduction "
                         "(largest or smallest): it cannot be one sweep column",
                         key="sweep.quantities")
    if isinstance(v, (ca.MX, ca.SX, ca.DM)):
        return ca.mmax(v) if parts == "largest" else ca.mmin(v)
    v = np.asarray(v, float)
    return np.max(v, axis=0) if parts == "largest" else np.min(v, axis=0)


def analysis_study(study: Study) -> Study:
    """The study as an analysis (its variables at their study values)."""
    info = study.spec.study.model_copy(update={"mode": "analyse"})
    return dataclasses.replace(study, spec=study.spec.model_copy(update={"study": info}),
                               choices=[])


@dataclasses.dataclass
class Batch:
    """A batch's results: one entry (row) per point."""

    ids: list[int]
    status: list[str]
    error: list[str]
    outputs: np.ndarray               # n x len(output names)
    curves: np.ndarray | None = None  # n x len(curves) x stations


class Analyser:
    """Every quantity (and the curves) of many designs at once (module docstring)."""

    def __init__(self, study: Study, plan: Plan, paths=None):
        base = analysis_study(study)
        problem = base.problem()
        self.paths = tuple(paths if paths is not None else plan.paths)
        self.x0 = np.array([problem.inputs.get(p).value for p in self.paths], float)
        self.problem = dataclasses.replace(problem, variables=[
            DesignVariable(p, v, v - 1.0, v + 1.0, problem.inputs.get(p).unit)
            for p, v in zip(self.paths, self.x0)])            # scale 1: xs = value - v
        self.names = plan.quantities
        self.curve_names = plan.curves
        self.travel = plan.travel()
        self._build()

    # -- building -------------------------------------------------------------------------
    def _build(self):
        prob = self.problem
        xs = ca.MX.sym("xs", len(self.paths))
        ctx = NlpContext(prob, xs)
        axles, states = tuple(prob.axles), prob.states
        vals = []
        for name in self.names:
            ref = resolve(name, axles, states)
            v = ref.evaluate(ctx, 0.0)
            v = v if isinstance(v, ca.MX) else ca.MX(v)
            vals.append(reduce_parts(ref, v))
        # a quantity whose graph is large (the full-car spectral ride model) is compiled
        # as an MX graph (its per-frequency solve a loop in C); the rest is expanded to SX
        # and compiled
        sizes = [ca.Function("size", ca.symvar(v), [v]).n_nodes() if ca.symvar(v) else 0
                 for v in vals]
        self.heavy = np.array([n > HEAVY_NODES for n in sizes], bool)
        groups = [ca.vertcat(*[v for v, h in zip(vals, self.heavy) if not h]),
                  ca.vertcat(*[v for v, h in zip(vals, self.heavy) if h])]
        stations, holders, values = ctx.assemble(lambda *a: None)
        if holders:
            groups = ca.graph_substitute(groups, holders, values)
        if stations:
            groups = ca.graph_substitute(groups, [st.PHI for st in stations],
                                         [st.phi_value for st in stations])
        self.stations = {}                    # axle -> the travels the quantities read
        inputs, syms, exprs = [xs], [], []
        for st in stations:
            m = prob.axles[st.axle].model
            n = st.n
            Q = ca.MX.sym(f"Q_{st.axle}", 6, n)
            inputs.append(Q)
            self.stations[st.axle] = np.array(st.zs, float)
            p0 = ctx.p(st.axle, "")
            sv = m.sensitivity_values.map(n)(Q, ca.DM(st.zs).T, ca.repmat(p0, 1, n))
            sv = dict(zip(SENSITIVITIES, sv))
            for _, kind, _, sym in st.blocks:
                scale = POSE_SCALE if kind == "q" else SENS_SCALE[kind]
                val = Q if kind == "q" else sv[kind]
                syms.append(sym)
                exprs.append(ca.mtimes(ca.DM(np.diag(1.0 / scale)), val))
        if syms:
            groups = ca.graph_substitute(groups, syms, exprs)
        light = ca.Function("sweep_quantities", inputs, [groups[0]])
        try:                              # SX, compiled: ~100x faster than the MX VM
            self.F = compiled(light.expand())
        except RuntimeError:              # a part SX cannot hold: the MX graph compiled
            self.F = _compiled_graph(light)
        self.F_heavy = None
        if self.heavy.any():
            # the spectral model's quantities of one load state share its frequency
            # responses, but the two wheel tracks' are built as two identical solves:
            # common subexpressions merged, each frequency is solved once
            self.F_heavy = _compiled_graph(ca.Function(
                "sweep_quantities_heavy", inputs, [ca.cse(groups[1])]))
        self.axle_order = [st.axle for st in stations]
        # each axle's design-state parameter vector, as a function of the swept values
        self.curve_axles = sorted({c.split(".")[0] for c in self.curve_names},
                                  key=list(prob.axles).index)
        # every axle: the swept inputs may move any corner's points, and each design's
        # geometry is checked as `suspopt run` checks it
        self.p_axles = list(dict.fromkeys(self.axle_order + self.curve_axles
                                          + list(prob.axles)))
        self.P = ca.Function("sweep_p", [xs], [ctx.p(a, "") for a in self.p_axles])
        try:
            self.P = self.P.expand()
        except RuntimeError:
            pass
        self._curve_fns = {a: self._curve_function(a) for a in self.curve_axles}
        self._jacobians = {a: self._design_jacobian(a) for a in self.p_axles}
        # the study's own corners (checked when it was loaded): a design equal to one
        # needs no screening
        self._p_study = dict(zip(self.p_axles, (np.asarray(v, float).ravel() for v in
                                                evaluate(self.P, np.zeros(len(self.paths))))))
        self._maps = {}

    def _curve_function(self, axle: str) -> ca.Function:
        """The curve metrics of ``axle`` at (q, z, p), zero rack and roll, compiled: the
        model's station metrics with its exact pose sensitivities, only the ones kept."""
        m = self.problem.axles[axle].model
        names = tuple(c.partition(".")[2] for c in self.curve_names
                      if c.partition(".")[0] == axle)
        q, z, p = ca.SX.sym("q", 6), ca.SX.sym("z"), ca.SX.sym("p", len(m.layout))
        sens = m.sensitivity_values(q, z, p)
        f = ca.Function("sweep_curves", [q, z, p], [m.station_metrics(names)(q, z, p, *sens)])
        return compiled(f)

    def _design_jacobian(self, axle: str) -> ca.Function:
        """The closure's Jacobian at the design position (q = 0), dense, of p."""
        m = self.problem.axles[axle].model
        p = ca.SX.sym("p", len(m.layout))
        J = m.residual(ca.SX.zeros(6), 0.0, 0.0, p)[1]
        return ca.Function("sweep_design_jacobian", [p], [ca.densify(J)])

    def _map(self, f: ca.Function, n: int) -> ca.Function:
        key = (f.name(), id(f), n)
        if key not in self._maps:
            self._maps[key] = f.map(n)
        return self._maps[key]

    # -- evaluating -----------------------------------------------------------------------
    def values(self, X) -> dict:
        """Every input's value at one point (derived inputs follow)."""
        return self.problem.values(dict(zip(self.paths, (float(v) for v in X))))

    def run(self, ids, X) -> Batch:
        X = np.atleast_2d(np.asarray(X, float))
        B = len(X)
        D = (X - self.x0).T
        status, error = [OK] * B, [""] * B
        P = dict(zip(self.p_axles, evaluate(self._map(self.P, B), D)))
        poses = {}
        for a in self.p_axles:
            zs = np.unique(np.concatenate([self.stations.get(a, np.zeros(0)),
                                           self.travel if a in self.curve_axles else []]))
            Q, bad = self._poses(a, P[a], zs)
            bad |= self._suspect(a, P[a])
            # a suspect design is built and solved alone, the way `suspopt run` reads
            # it: the hardpoint checks, the design-position checks, the careful
            # continuation; each either passes or names what is wrong
            for j in np.nonzero(bad)[0]:
                if status[j] != OK:
                    continue
                try:
                    hp = self.problem.axles[a].hardpoints_at(self.values(X[j]),
                                                             self.problem.states[0])
                    solver = CornerSolver(hp)
                    if np.any(zs != 0):
                        Q[:, :, j] = solver.solve(zs).q
                except (KinematicsError, InputError) as err:
                    status[j], error[j] = FAILED, f"{a}: {_reason(err)}"
                    continue
                if not np.all(np.isfinite(Q[:, :, j])):
                    status[j], error[j] = FAILED, f"{a}: the poses are not finite"
            poses[a] = (zs, Q)
        args = [D]
        for a in self.axle_order:
            zs, Q = poses[a]
            idx = np.searchsorted(zs, self.stations[a])
            args.append(Q[:, idx, :].transpose(0, 2, 1).reshape(6, -1))
        out = np.zeros((B, len(self.names)))
        if (~self.heavy).any():
            out[:, ~self.heavy] = evaluate(self._map(self.F, B), *args)[0].T
        if self.F_heavy is not None:
            out[:, self.heavy] = evaluate(self._map(self.F_heavy, B), *args)[0].T
        curves = None
        if self.curve_names:
            curves = np.full((B, len(self.curve_names), len(self.travel)), np.nan)
            n = len(self.travel)
            for a in self.curve_axles:
                zs, Q = poses[a]
                idx = np.searchsorted(zs, self.travel)
                Qc = Q[:, idx, :].transpose(0, 2, 1).reshape(6, -1)   # design-major
                Z = np.tile(self.travel, B)[None, :]
                M, = evaluate(self._map(self._curve_fns[a], n * B), Qc, Z,
                              np.repeat(P[a], n, axis=1))
                rows = [c for c, name in enumerate(self.curve_names)
                        if name.partition(".")[0] == a]
                for r, c in enumerate(rows):
                    curves[:, c, :] = M[r].reshape(B, n)
        failed = np.array([s != OK for s in status])
        out[failed] = np.nan
        if curves is not None:
            curves[failed] = np.nan
        return Batch(list(ids), status, error, out, curves)

    def _suspect(self, axle: str, P: np.ndarray) -> np.ndarray:
        """Designs that may fail the checks `suspopt run` applies to a corner, screened
        at once: the hardpoint file's plausibility rules (geometry.hardpoints) on every
        design's points, a singular or non-finite closure Jacobian at the design position.
        The screen only selects; each selected design is then checked by those rules
        themselves (a false alarm costs one design's careful solve, never a verdict)."""
        p0 = self._p_study[axle][:, None]
        moved = ~np.all((P == p0) | (np.isnan(P) & np.isnan(p0)), axis=0)
        bad = np.zeros(P.shape[1], bool)
        if moved.any():
            bad[moved] = self._screen(axle, P[:, moved])
        return bad

    def _screen(self, axle: str, P: np.ndarray) -> np.ndarray:
        hp = self.problem.axles[axle].hardpoints
        m = self.problem.axles[axle].model
        lay, B = hp.layout, P.shape[1]
        pts = {n: P[3 * i:3 * i + 3].T for i, n in enumerate(m.point_names)}   # B x 3
        bad = ~np.all(np.isfinite(P[:3 * len(m.point_names)]), axis=0)  # (NaN: unknown
                                                                         # scalars are fine)
        dist = lambda a, b: np.linalg.norm(pts[a] - pts[b], axis=1)  # noqa: E731
        req = np.array([pts[n] for n in lay.required if n in pts])
        bad |= np.linalg.norm(req.max(axis=0) - req.min(axis=0), axis=1) < N.MIN_SPAN_MM
        for a, b in lay.distinct:
            if a in pts and b in pts:
                bad |= dist(a, b) < COINCIDENT_MM
        wc = pts["wheel_center"]
        for n in lay.knuckle:
            bad |= dist(n, "wheel_center") > N.UPRIGHT_REACH_MM
        for upper, lower, _ in lay.above:
            bad |= pts[upper][:, 2] <= pts[lower][:, 2]
        if lay.ground_above:
            radius = P[m.layout.names.index("loaded_radius_mm")]
            bad |= wc[:, 2] - radius >= pts[lay.ground_above][:, 2]
        for n in ("spindle",) + tuple(lay.body):
            bad |= -hp.side_sign * (pts[n][:, 1] - wc[:, 1]) <= 0
        if lay.checks:                      # the type's own rules, one design at a time
            for j in np.nonzero(~bad)[0]:
                try:
                    for check in lay.checks:
                        check({n: v[j] for n, v in pts.items()}, hp.side_sign)
                except InputError:
                    bad[j] = True
        J = evaluate(self._map(self._jacobians[axle], B), P)[0]
        J = J.reshape(J.shape[0], B, -1).transpose(1, 0, 2)
        fin = np.all(np.isfinite(J), axis=(1, 2))
        bad |= ~fin
        if fin.any():
            bad[fin] |= _cond_1(J[fin]) > SINGULAR_COND / J.shape[1]
        return bad

    def _poses(self, axle: str, P: np.ndarray, zs: np.ndarray):
        """Poses (6 x len(zs) x B) of every design by the compiled continuation from the
        design position (q = 0 at z = 0 by construction), and which designs failed it
        (a dead point at the design position, no closure, a branch jump, not finite)."""
        B = P.shape[1]
        corner = self.problem.axles[axle].model.batched
        Q = np.zeros((6, len(zs), B))
        b0 = corner.branch_signs(P)
        bad = np.any(b0 == 0, axis=0) | ~np.all(np.isfinite(b0), axis=0)
        if not np.any(zs != 0):
            return Q, bad
        nu = corner.n_inputs
        for sel in (np.nonzero(zs > 0)[0], np.nonzero(zs < 0)[0][::-1]):
            if len(sel) == 0:
                continue
            U = np.zeros((nu, len(sel)))
            U[0] = zs[sel]
            Q[:, sel, :], _, ok = corner.paths(np.zeros((6 + nu, B)), U, P, b0)
            bad |= ~ok
        return Q, bad


METRICS_INDEX = {name: k for k, name in enumerate(METRICS)}


def _compiled_graph(fn: ca.Function) -> ca.Function:
    """An MX function compiled (its mapped calls loops in C), or itself if a node of it
    has no C code."""
    try:
        return compiled(fn)
    except RuntimeError:
        return fn


def _cond_1(J: np.ndarray) -> np.ndarray:
    """1-norm condition numbers of a stack of square matrices (inf where singular): a
    cheap bound on the 2-norm one (cond_2 <= n cond_1), half the cost of the SVD."""
    try:
        Ji = np.linalg.inv(J)
    except np.linalg.LinAlgError:
        return np.array([_cond_1(j[None])[0] for j in J]) if len(J) > 1 else np.array([np.inf])
    return np.abs(J).sum(axis=1).max(axis=1) * np.abs(Ji).sum(axis=1).max(axis=1)


def _reason(err) -> str:
    """An error's reason with its key (``hardpoints.uca_outer: must be above ...``)."""
    return f"{err.key}: {err.reason}" if err.key else err.reason


def single_point(study: Study, plan: Plan, values) -> tuple[dict, dict]:
    """One design analysed alone, the plain way: the point's own study and problem, the
    continuation solver on its corners and each quantity evaluated numerically -- what a
    loop over points would do (the reference the batched sweep must reproduce, and the
    benchmark's baseline). Returns ({quantity: value}, {curve: values over travel})."""
    from ...optimise.numeric import numeric_context
    pst = analysis_study(point_study(study, plan.paths, values))
    problem = pst.problem()
    ctx = numeric_context(problem)
    axles = tuple(problem.axles)
    out = {}
    for name in plan.quantities:
        ref = resolve(name, axles, problem.states)
        v = ref.quantity.fn(ctx, ref.axle, ref.state, 0.0, *ref._extra)
        out[name] = float(np.asarray(reduce_parts(ref, np.asarray(v, float)), float).ravel()[0])
    curves = {}
    if plan.curves:
        z = plan.travel()
        for c in plan.curves:
            a, _, metric = c.partition(".")
            curves[c] = np.asarray(ctx.metric(a, metric, z, ""), float)
    return out, curves


class Optimiser:
    """One warm-started IPOPT solve per point (module docstring)."""

    def __init__(self, study: Study, plan: Plan):
        self.study, self.plan = study, plan
        self.goal_paths = [p for p in plan.paths if goal_target(study, p) is not None]
        self.input_paths = [p for p in plan.paths if p not in self.goal_paths]
        base = study.problem()
        self.var_paths = [v.path for v in base.variables]
        # every input the variables move: their own paths and the paths tied to them
        self.moved = list(dict.fromkeys(self.var_paths + [t for v in base.variables
                                                          for t in v.tie]))
        cols = {p: plan.points[:, k] for k, p in enumerate(plan.paths)}
        self.fixed = [DesignVariable(p, base.inputs.get(p).value,
                                     float(cols[p].min()), float(cols[p].max()),
                                     base.inputs.get(p).unit) for p in self.input_paths]
        self.problem = self._with_fixed(base)
        self.analyser = Analyser(study, plan, paths=self.input_paths + self.moved)
        self.target_names = [t.name for t in self.problem.targets]
        self.baselines = np.array([v.baseline for v in base.variables], float)
        self.extra = (list(SOLVER_COLUMNS)
                      + [f"optimised.{p}" for p in self.var_paths]
                      + [f"predicted.{t}" for t in self.target_names])

    def _with_fixed(self, problem: Problem) -> Problem:
        return dataclasses.replace(problem, variables=list(problem.variables) + self.fixed)

    def run(self, ids, X) -> Batch:
        X = np.atleast_2d(np.asarray(X, float))
        status, error, rows = [], [], []
        start = None
        design = []
        for x in X:
            over = dict(zip(self.plan.paths, x))
            if self.goal_paths:
                pst = point_study(self.study, self.goal_paths, [over[p] for p in self.goal_paths])
                problem = self._with_fixed(pst.problem())
            else:
                problem = self.problem
            fixed = {p: over[p] for p in self.input_paths}
            try:
                r = solve(problem, start=start, fixed=fixed)
            except KinematicsError as err:
                status.append(FAILED)
                error.append(err.reason)
                rows.append([math.nan] * len(self.extra))
                design.append(None)
                continue
            status.append(r.status if r.status != "optimal" else OK)
            error.append("" if r.status == "optimal" else r.message)
            if r.status == "optimal":
                start = {p: r.values[p] for p in self.var_paths}
            moves = np.array([r.values[p] for p in self.var_paths]) - self.baselines
            rms = float(np.sqrt(np.mean(moves ** 2))) if moves.size else 0.0
            rows.append([r.objective, r.iterations, rms, float(np.abs(moves).max(initial=0.0))]
                        + [r.values[p] for p in self.var_paths]
                        + [r.predicted.get(t, math.nan) for t in self.target_names])
            design.append([r.values[p] for p in self.input_paths + self.moved])
        # every quantity at each optimum, by the batched analysis
        good = [k for k, d in enumerate(design) if d is not None]
        q = np.full((len(X), len(self.analyser.names)), np.nan)
        if good:
            res = self.analyser.run(good, np.array([design[k] for k in good]))
            q[good] = res.outputs
            for k, s, e in zip(good, res.status, res.error):
                if s != OK and status[k] == OK:
                    status[k], error[k] = FAILED, e
        return Batch(list(ids), status, error, np.hstack([q, np.array(rows, float)]))


def evaluator(study: Study, plan: Plan):
    return Analyser(study, plan) if plan.mode == "analyse" else Optimiser(study, plan)


def output_names(study: Study, plan: Plan) -> list[str]:
    """The store's output columns: the quantities, then (optimise) the solver's."""
    if plan.mode == "analyse":
        return list(plan.quantities)
    base = study.problem()
    return list(plan.quantities) + list(SOLVER_COLUMNS) + \
        [f"optimised.{v.path}" for v in base.variables] + \
        [f"predicted.{t.name}" for t in base.targets]
