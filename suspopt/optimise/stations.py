"""The NLP's travel stations: where the quantities meet the kinematics.

:class:`NlpContext` answers a quantity's ``metric(axle, name, z, state)`` -- and its
``station(axle, fn, z, state, paths)``, the output of a :class:`StationFunction` of the
station's pose (a force balance at that position, say) -- with a stand-in symbol; once
every target has asked, each axle's stations become one mapped SX function of the
station's decision variables (pose, pose sensitivities, the moves that reach the
model's parameters), and :func:`derivatives` builds the NLP's exact derivatives by the
chain rule through it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import casadi as ca
import numpy as np

from ..kinematics.model import SENSITIVITIES
from ..kinematics.solver import CornerSolver
from .problem import Problem

BRANCH_MARGIN = 0.02      # a branch indicator keeps >= 2 % of its design magnitude
POSE_SCALE = np.array([1.0, 1.0, 1.0, 0.01, 0.01, 0.01])   # mm and Cayley parameters
SENS_SCALE = {"qz": np.array([1.0, 1.0, 1.0, 1e-3, 1e-3, 1e-3]),
              "qzz": np.array([1e-3, 1e-3, 1e-3, 1e-5, 1e-5, 1e-5]),
              "qr": np.array([0.1, 0.1, 0.1, 1e-3, 1e-3, 1e-3])}


@dataclass(frozen=True, eq=False)
class StationFunction:
    """A function of one station's knuckle pose that a quantity evaluates like a metric.

    ``build(model)`` returns a CasADi function ``f(q, z, p, a)`` of the pose q at wheel
    travel z (zero rack and roll), the axle model's parameter vector p at the load
    state, and ``a``: the values of the input paths the quantity passes (in order); its
    output is a column of ``n_out``. The NLP evaluates it on the station's pose
    variables (exact derivatives through it), the numeric context on the continuation
    solver's poses (:mod:`.numeric`)."""

    name: str
    n_out: int
    build: Callable
    _built: dict = field(default_factory=dict, repr=False)

    def function(self, model) -> ca.Function:
        """The function for a kinematic model (built once per model structure)."""
        key = model.options
        if key not in self._built:
            self._built[key] = self.build(model)
        return self._built[key]


class NlpContext:
    """Evaluation context of the quantities inside the NLP (a :class:`~.context.Context`,
    see :mod:`.quantities`).

    A metric asked for at (axle, state, travel) is a stand-in symbol first; once every
    target has asked, :meth:`assemble` evaluates all of an axle's stations in one
    mapped call of the model's station function, so the derivatives of that function
    are generated once, not once per station."""

    def __init__(self, problem: Problem, xs):
        self.problem = problem
        self.xs = xs
        self.expr = {i.path: ca.MX(i.value) for i in problem.inputs}
        for k, v in enumerate(problem.variables):
            delta = v.scale * xs[k]
            self.expr[v.path] = v.baseline + delta
            for t in v.tie:
                self.expr[t] = problem.inputs.get(t).value + delta
        for d in problem.derived:
            self.expr.update(d.apply(self.expr.__getitem__))
        self.requests: dict[tuple[str, str, float, str], ca.MX] = {}
        self.calls: dict[tuple, ca.MX] = {}
        self._p: dict[tuple[str, str], ca.MX] = {}
        self._memo: dict = {}

    def memo(self, key, build):
        """An expression shared by the quantities that read it, built once per NLP."""
        if key not in self._memo:
            self._memo[key] = build()
        return self._memo[key]

    def input(self, path: str):
        return self.expr[path]

    def p(self, axle: str, state: str):
        state = self.problem.state(state)
        if (axle, state) not in self._p:
            paths = self.problem.axles[axle].param_paths(state)
            self._p[axle, state] = ca.vertcat(*(self.expr[p] for p in paths))
        return self._p[axle, state]

    def metric(self, axle: str, name: str, z: float, state: str):
        key = (axle, self.problem.state(state), float(z), name)
        if key not in self.requests:
            self.requests[key] = ca.MX.sym(f"m{len(self.requests)}")
        return self.requests[key]

    def station(self, axle: str, fn: StationFunction, z: float, state: str, paths):
        """The output (n_out column) of station function ``fn`` at travel z, its ``a``
        the inputs at ``paths``."""
        key = (axle, self.problem.state(state), float(z), fn, tuple(paths))
        if key not in self.calls:
            self.calls[key] = ca.MX.sym(f"c{len(self.calls)}", fn.n_out)
        return self.calls[key]

    def assemble(self, add):
        """Every axle's stations (see :class:`Stations`), their constraints through
        ``add``, and the value of every requested metric: (stations, stand-ins,
        values), the values in terms of the stations' output symbols."""
        stations, holders, values = [], [], []
        for axle, am in self.problem.axles.items():
            reqs = {k: v for k, v in self.requests.items() if k[0] == axle}
            calls = {k: v for k, v in self.calls.items() if k[0] == axle}
            st = Stations(self, axle, am, reqs, calls)
            stations.append(st)
            st.constrain(add)
            for k, holder in reqs.items():
                holders.append(holder)
                values.append(st.value(k[1], k[3], k[2]))
            for k, holder in calls.items():
                holders.append(holder)
                values.append(st.call_value(k))
        return stations, holders, values


class Stations:
    """One axle's travel stations as one mapped SX function ``phi = Phi(w, z, pc)``.

    ``w`` holds a station's decision variables: the scaled pose, the scaled pose
    sensitivities the metrics need, and the scaled moves ``xv`` when they reach the
    model's parameters (which are SX functions of them: affine for plain variables and
    ties, nonlinear for derived inputs); ``pc`` the parameters that stay constant.
    ``phi`` stacks the closure residual, the branch indicators, the sensitivity
    residuals, the requested metrics of every load state and the requested station
    functions (their inputs ``a`` join the parameters). Being one small function
    of ``w``, its Hessian is generated once symbolically (:func:`derivatives`), not once
    per station."""

    def __init__(self, ctx: NlpContext, axle: str, am, reqs, calls=None):
        m = am.model
        calls = calls or {}
        self.axle = axle
        self.zs = sorted({0.0} | {k[2] for k in reqs} | {k[2] for k in calls})
        n = self.n = len(self.zs)
        needs = set()
        for k in reqs:
            needs |= set(m.sensitivities_needed(k[3]))
        if "qzz" in needs:                       # its equation involves dq/dz too
            needs.add("qz")
        self.kinds = [k for k in SENSITIVITIES if k in needs]
        self.states = [ctx.problem.state("")] + sorted(
            ({k[1] for k in reqs} | {k[1] for k in calls}) - {ctx.problem.state("")})
        self.names = {s: tuple(sorted({k[3] for k in reqs if k[1] == s})) for s in self.states}
        # station-function calls, grouped by (state, function, input paths)
        self.groups = list(dict.fromkeys(k[1:2] + k[3:5] for k in calls))
        # parameters: the ones the moves reach are decision inputs, the rest constants
        P = ca.vertcat(*(ctx.p(axle, s) for s in self.states),
                       *(ca.vertcat(*(ctx.input(p) for p in g[2])) for g in self.groups))
        moved = [i for i in range(P.numel()) if ca.depends_on(P[i], ctx.xs)] \
            if ctx.xs.numel() else []
        fixed = [i for i in range(P.numel()) if i not in set(moved)]
        pc = ca.Function("pc", [ctx.xs], [P[fixed]])(np.zeros(ctx.xs.numel()))
        # the SX station function
        qs = ca.SX.sym("q", 6)
        ss = {k: ca.SX.sym(k, 6) for k in self.kinds}
        # the moved parameters as SX functions of the moves themselves: affine for plain
        # variables and ties, nonlinear for derived inputs (spring seats from an
        # inclination), so the station inputs stay affine in the decision vector
        xvs = ca.SX.sym("xv", ctx.xs.numel() if moved else 0)
        pcs, zs_ = ca.SX.sym("pc", len(fixed)), ca.SX.sym("z")
        pvs = ca.Function("pv", [ctx.xs], [P[moved]]).expand()(xvs) if moved else ca.SX(0, 1)
        Ps = ca.SX.zeros(P.numel())
        for j, i in enumerate(moved):
            Ps[i] = pvs[j]
        for j, i in enumerate(fixed):
            Ps[i] = pcs[j]
        q = POSE_SCALE * qs
        sens = {k: SENS_SCALE[k] * ss[k] if k in ss else ca.SX.zeros(6) for k in SENSITIVITIES}
        np_ = len(m.layout)
        p0 = Ps[:np_]
        b0 = np.array(m.branch(np.zeros(6), 0.0, m.pack(am.hardpoints))).ravel()
        parts = [("closure", m.closure(q, zs_, 0.0, p0)),
                 ("branch", (np.sign(b0) / np.abs(b0)) * m.branch(q, 0.0, p0))]
        res = m.sensitivity(q, zs_, p0, *(sens[k] for k in SENSITIVITIES))
        parts += [(k, r) for k, r in zip(SENSITIVITIES, res) if k in self.kinds]
        for j, s in enumerate(self.states):
            if self.names[s]:
                f = m.station_metrics(self.names[s])
                parts.append((s, f(q, zs_, Ps[j * np_:(j + 1) * np_],
                                   *(sens[k] for k in SENSITIVITIES))))
        a0 = len(self.states) * np_
        for g in self.groups:
            j, na = self.states.index(g[0]), len(g[2])
            f = g[1].function(m)
            parts.append((g, f(q, zs_, Ps[j * np_:(j + 1) * np_], Ps[a0:a0 + na])))
            a0 += na
        self.rows, r0 = {}, 0
        for name, e in parts:
            self.rows[name] = slice(r0, r0 + e.numel())
            r0 += e.numel()
        self.w = ca.vertcat(qs, *(ss[k] for k in self.kinds), xvs)
        self.sx = (self.w, zs_, pcs, ca.vertcat(*(e for _, e in parts)))
        self.phi_fn = ca.Function("stations", [self.w, zs_, pcs], [self.sx[3]])
        # the NLP's side: decision blocks, the station inputs and the output symbol
        self.blocks = [(axle, "q", self.zs, ca.MX.sym(f"q_{axle}", 6, n))]
        self.blocks += [(axle, k, self.zs, ca.MX.sym(f"{k}_{axle}", 6, n)) for k in self.kinds]
        xv = ctx.xs if moved else ca.MX(0, 1)
        self.W = ca.vertcat(*(b[3] for b in self.blocks), ca.repmat(xv, 1, n))
        self.zrow, self.pc = ca.DM(self.zs).T, pc
        self.PHI = ca.MX.sym(f"phi_{axle}", r0, n)
        self.phi_value = self.phi_fn.map(n)(self.W, self.zrow, self.pc)

    def constrain(self, add):
        add("closure", ca.vec(self.PHI[self.rows["closure"], :]), 0.0, 0.0)
        add("branch", ca.vec(self.PHI[self.rows["branch"], :]), BRANCH_MARGIN, np.inf)
        for k in self.kinds:
            add("sensitivity", ca.vec(self.PHI[self.rows[k], :]), 0.0, 0.0)

    def value(self, state: str, name: str, z: float):
        rows = self.rows[state]
        return self.PHI[rows.start + self.names[state].index(name), self.zs.index(z)]

    def call_value(self, key):
        """A station-function call's output column (key as in :attr:`NlpContext.calls`)."""
        return self.PHI[self.rows[key[1:2] + key[3:5]], self.zs.index(key[2])]


def derivatives(x, p, f, g, stations) -> dict[str, ca.Function]:
    """IPOPT's derivative functions (``grad_f``, ``jac_g``, ``hess_lag``), by the chain
    rule through the stations.

    With phi_j = Phi(w_j) the outputs of station j and w_j = E_j x + c_j affine in x,
    f(x) = f~(x, phi) and g likewise; J = dphi/dx = blockdiag(dPhi/dw) E. The station
    function's own derivatives are generated once symbolically and mapped:

        grad f = f~_x + J' f~_P,       jac g = g~_x + g~_P J,
        H = L~_xx + L~_xP J + J' L~_Px + J' L~_PP J + sum_j E_j' (mu_j . Phi'')(w_j) E_j,

    with L~ = lam_f f~ + lam_g' g~ and mu = dL~/dphi. Checked against CasADi's own
    derivatives of the assembled NLP in the tests."""
    lam_f, lam_g = ca.MX.sym("lam_f"), ca.MX.sym("lam_g", g.numel())
    Lt = lam_f * f + ca.dot(lam_g, g)
    phis = [ca.vec(st.PHI) for st in stations]
    v = ca.vertcat(x, *phis)
    Hv = ca.hessian(Lt, v)[0]
    nx = x.numel()
    H = Hv[:nx, :nx]
    grad = ca.gradient(f, x)
    jac = ca.jacobian(g, x)
    Js, second = [], []
    off = nx
    for st, phi in zip(stations, phis):
        E = ca.Function("E", [x], [ca.jacobian(ca.vec(st.W), x)])(np.zeros(nx))  # constant
        w_s, z_s, pc_s, phi_s = st.sx
        mu_s = ca.SX.sym("mu", phi_s.numel())
        jac_s = ca.Function("stations_jac", [w_s, z_s, pc_s], [ca.jacobian(phi_s, w_s)])
        hes_s = ca.Function("stations_hess", [w_s, z_s, pc_s, mu_s],
                            [ca.hessian(ca.dot(mu_s, phi_s), w_s)[0]])
        nw = w_s.numel()
        cuts = list(range(0, nw * st.n + 1, nw))
        Jw = ca.diagcat(*ca.horzsplit(jac_s.map(st.n)(st.W, st.zrow, st.pc), cuts))
        J = ca.mtimes(Jw, E)
        grad += ca.mtimes(J.T, ca.gradient(f, phi))
        jac += ca.mtimes(ca.jacobian(g, phi), J)
        mu = ca.reshape(ca.gradient(Lt, phi), phi_s.numel(), st.n)
        Hw = ca.diagcat(*ca.horzsplit(hes_s.map(st.n)(st.W, st.zrow, st.pc, mu), cuts))
        second.append(ca.mtimes([E.T, Hw, E]))
        Js.append((off, J))
        off += phi.numel()
    for a, Ja in Js:
        cross = Hv[:nx, a:a + Ja.size1()]
        H += ca.mtimes(cross, Ja) + ca.mtimes(Ja.T, cross.T)
        for b, Jb in Js:
            H += ca.mtimes([Ja.T, Hv[a:a + Ja.size1(), b:b + Jb.size1()], Jb])
    for term in second:
        H += term
    out = [f, grad, g, jac, ca.triu(H)]
    if stations:                       # the station outputs are the mapped function
        out = ca.graph_substitute(out, [st.PHI for st in stations],
                                  [st.phi_value for st in stations])
    return {"grad_f": ca.Function("grad_f", [x, p], out[:2], ["x", "p"], ["f", "grad_f_x"]),
            "jac_g": ca.Function("jac_g", [x, p], out[2:4], ["x", "p"], ["g", "jac_g_x"]),
            "hess_lag": ca.Function("hess_lag", [x, p, lam_f, lam_g], [out[4]],
                                    ["x", "p", "lam_f", "lam_g"], ["triu_hess_gamma_x_x"])}


def initial_blocks(problem: Problem, blocks, values) -> list[np.ndarray]:
    """Scaled initial poses and sensitivities at the stations for the design at
    ``values``, by the continuation solver (so the start satisfies the closure)."""
    out, solved = [], {}
    for axle, kind, zs, _ in blocks:
        if axle not in solved:
            am = problem.axles[axle]
            hp = am.hardpoints_at(values, problem.states[0])
            q = CornerSolver(hp).solve(np.array(zs)).q
            sv = am.model.sensitivity_values.map(len(zs))(q, ca.DM(zs).T, am.model.pack(hp))
            solved[axle] = {"q": q, **{k: np.array(v) for k, v in zip(SENSITIVITIES, sv)}}
        scale = POSE_SCALE if kind == "q" else SENS_SCALE[kind]
        out.append((solved[axle][kind] / scale[:, None]).ravel(order="F"))
    return out
