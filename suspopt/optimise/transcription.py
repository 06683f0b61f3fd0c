"""Transcription of a :class:`~.problem.Problem` into one CasADi NLP (solved by :mod:`.nlp`).

Decision vector: the scaled moves of the design variables; at every (axle, travel
station) a target needs, the knuckle pose and the pose sensitivities its metrics need
(:mod:`.stations`); one epigraph variable per minimax target. Constraints: kinematic
closure and the sensitivity equations at every station (equalities), the
assembly-branch guards (every station keeps the baseline's branch), and the targets'
rows (each kind's band, :mod:`.targets`). Objective: the targets' terms plus a small
penalty on the moves, so that among equally good designs the one nearest the baseline
is chosen. Exact first and second derivatives: the Hessian by the chain rule through
the stations.

The targets' goals are the NLP's parameters and their bounds its constraint bounds, so
problems that differ only in what they ask (a sweep over a target's goal or bound) share
one transcription and one IPOPT instance.
"""

from __future__ import annotations

import dataclasses
import hashlib
from collections import OrderedDict
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from .problem import Problem
from .stations import NlpContext, derivatives, initial_blocks

MOVE_WEIGHT = 1e-3        # objective weight of the squared scaled moves
PHYSICS_ROWS = ("closure", "sensitivity", "branch")   # never relaxed by the diagnosis


@dataclass
class Transcription:
    x: ca.MX
    f: ca.MX
    g: ca.MX
    lbg: np.ndarray
    ubg: np.ndarray
    lbx: np.ndarray
    ubx: np.ndarray
    x0: np.ndarray
    rows: list[tuple[str, slice]]                 # (target name or a physics row, g rows)
    p: ca.MX                                      # the targets' goals (their parameters)
    p0: np.ndarray                                # ... their values for this problem
    predicted: ca.Function                        # x -> every target's station values
    n_moves: int
    blocks: list[tuple[str, str, list, ca.MX]]    # (axle, "q" or a sensitivity, stations, sym)
    derivatives: dict = field(default_factory=dict)   # grad_f, jac_g, hess_lag (structured)


def goals(problem: Problem) -> np.ndarray:
    """The values of the NLP's parameters: every target's, in order."""
    return np.array([g for t in problem.targets for g in t.parameters()], float)


def transcribe(problem: Problem) -> Transcription:
    nv = len(problem.variables)
    xs = ca.MX.sym("xs", nv)
    p = ca.MX.sym("goals", len(goals(problem)))
    ctx = NlpContext(problem, xs)
    g, lbg, ubg, rows = [], [], [], []
    f = MOVE_WEIGHT * ca.sumsqr(xs) if nv else ca.MX(0)
    epi, epi_targets = [], []
    values = []
    k_goal = 0

    def add(name, expr, lo, hi):
        start = sum(e.numel() for e in g)
        g.append(expr)
        n = expr.numel()
        lbg.extend(np.broadcast_to(lo, n))
        ubg.extend(np.broadcast_to(hi, n))
        rows.append((name, slice(start, start + n)))

    for k, t in enumerate(problem.targets):
        v = ca.vertcat(*(t.ref.evaluate(ctx, z) for z in t.stations))
        values.append(v)
        n_p = len(t.parameters())
        own = [p[k_goal + i] for i in range(n_p)]
        k_goal += n_p

        def epigraph(k=k):
            e = ca.MX.sym(f"epi{len(epi)}")
            epi.append(e)
            epi_targets.append(k)
            return e
        row, term = t.nlp(v, own, epigraph)
        if row is not None:
            add(t.name, row, *t.band())
        if term is not None:
            f += term

    # the stations: poses, sensitivities, closure and branch guards; then the metrics
    stations, holders, vals = ctx.assemble(add)
    if holders:
        out = ca.graph_substitute([f] + g + values, holders, vals)
        f, g, values = out[0], out[1:1 + len(g)], out[1 + len(g):]
    g = ca.vertcat(*g)
    blocks = [b for st in stations for b in st.blocks]
    x = ca.vertcat(xs, *(ca.vec(b[3]) for b in blocks), *epi)
    derivs = derivatives(x, p, f, g, stations)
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
    tr = Transcription(x, f, g, np.array(lbg, float), np.array(ubg, float),
                       lbx, ubx, x0, rows, p, goals(problem), predicted, nv,
                       blocks, derivs)
    if epi:                                       # start each epigraph at its extreme
        at_start = station_values(tr, x0)
        for j, k in enumerate(epi_targets):
            tr.x0[x.numel() - len(epi) + j] = problem.targets[k].epigraph_start(at_start[k])
    return tr


def violation(tr: Transcription, g) -> np.ndarray:
    g = np.asarray(g, float).ravel()
    return np.maximum(np.maximum(tr.lbg - g, g - tr.ubg), 0.0)


def problem_key(problem: Problem) -> str:
    """A digest of everything the NLP is made from, but the targets' goals and bounds
    (its parameters and constraint bounds): equal digests, equal NLPs."""
    parts = [
        [(i.path, i.value) for i in problem.inputs],
        [(v.path, v.baseline, v.lower, v.upper, v.tie) for v in problem.variables],
        [t.structure() for t in problem.targets],
        [(a, repr(am.model.options), am.model.pack(am.hardpoints).tolist())
         for a, am in problem.axles.items()],
        problem.states, problem.max_iterations, problem.tolerance,
        [d.outputs for d in problem.derived],
        sorted((k, repr(v)) for k, v in problem.settings.items())]
    return hashlib.sha256(repr(parts).encode()).hexdigest()


CACHE: OrderedDict = OrderedDict()       # (problem key, what) -> transcription or solver
CACHE_SIZE = 32


def cached(key, build):
    """Built once per problem in this process: multi-start, the elastic diagnosis and
    sweeps solve the same NLP again, and building it costs as much as solving it."""
    if key not in CACHE:
        CACHE[key] = build()
        while len(CACHE) > CACHE_SIZE:
            CACHE.popitem(last=False)
    CACHE.move_to_end(key)
    return CACHE[key]


def transcription(problem: Problem) -> Transcription:
    """The problem's transcription (cached by :func:`problem_key`), with its own goals
    and target bounds."""
    tr = cached((problem_key(problem), "transcription"), lambda: transcribe(problem))
    lbg, ubg = tr.lbg.copy(), tr.ubg.copy()
    spans = dict(tr.rows)
    for t in problem.targets:
        if t.name in spans:
            lbg[spans[t.name]], ubg[spans[t.name]] = t.band()
    return dataclasses.replace(tr, lbg=lbg, ubg=ubg, p0=goals(problem))


def station_values(tr: Transcription, x) -> list[np.ndarray]:
    """Every target's values at its NLP stations, at x."""
    vals = tr.predicted(x)
    return [np.array(v).ravel() for v in (vals if isinstance(vals, (list, tuple)) else [vals])]
