"""The symbolic corner model and its compiled numeric functions.

One :class:`KinematicModel` per structure (:class:`Options`: type, side, spring carrier,
point set, axle, brakes, spring preload). Its inputs are

* ``q`` (6): knuckle pose (see :mod:`.templates`),
* ``z`` (mm): wheel-centre travel, + bump; ``rack`` (mm): + toward +y (left); ``phi``
  (rad): body roll, + left side up,
* ``p``: the numeric parameters, laid out by :class:`ParamLayout` and addressed by name
  (``"lca_front.z"``, ``"loaded_radius_mm"``, ``"spring_rate_N_per_mm"``, ...).

A coupled type (twist beam) has one more input, ``w`` (mm): the other wheel's travel
minus this one's. The public functions are for both wheels together (``w = 0``; the
optimiser's stations are heave stations), :attr:`~KinematicModel.metrics` sets it from
the body roll (``w = -2 * roll_travel(phi)``: opposite travel), and the solver's
:attr:`~KinematicModel.residual_u` / :attr:`~KinematicModel.step` take it explicitly.

The same SX graph gives the closure residual and metrics both as compiled functions
(for sweeps, vectorised with ``mapaccum``/``map``) and as expressions for the NLP
(:meth:`closure_expr`, :meth:`metrics_expr`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property, lru_cache

import casadi as ca
import numpy as np

from ..geometry import HardpointSet
from .continuation import BatchedCorner
from .metrics import (METRICS, SCALAR_PARAMS, corner_metrics, roll_travel,
                      sensitivity_residuals, sensitivity_solution)
from .templates import Corner
from .types import SuspensionType, suspension_type

NEWTON_ITERATIONS = 2     # per station after the tangent predictor, in the fast path
CSE = {"cse": True}       # common-subexpression elimination: ~20 % fewer operations
AXES = ("x", "y", "z")
SENSITIVITIES = ("qz", "qzz", "qr")    # dq/dz, d2q/dz2, dq/drack (see .metrics)


@dataclass(frozen=True)
class Options:
    """The structure of a corner model: what is chosen when the model is built."""

    type: SuspensionType           # a registered type (:mod:`.types`)
    side_sign: float               # +1 left corner, -1 right
    point_names: tuple[str, ...]
    spring_lower_body: str = "lca"
    axle: str = "front"            # anti-dive/anti-lift (front) or anti-lift/anti-squat (rear)
    brakes: str = "outboard"       # braking force through the CP, or the WC ("inboard")
    spring_preload: bool = False   # wheel rate includes F dMR/dz (free length known)

    @classmethod
    def of(cls, hp: HardpointSet) -> "Options":
        """The structure of ``hp``: its type name turned into its type, here only."""
        return cls(suspension_type(hp.type), hp.side_sign, hp.point_names(), hp.spring_carrier,
                   hp.suspension.axle, hp.vehicle.brakes, hp.spring.free_length_mm is not None)


@dataclass(frozen=True)
class ParamLayout:
    """Names of the entries of ``p``: ``<point>.<x|y|z>`` (ISO 8855 mm), then
    :data:`~.metrics.SCALAR_PARAMS`. No code outside the model packs ``p`` by position."""

    point_names: tuple[str, ...]

    @cached_property
    def names(self) -> tuple[str, ...]:
        return tuple(f"{n}.{a}" for n in self.point_names for a in AXES) + tuple(SCALAR_PARAMS)

    @cached_property
    def _index(self) -> dict[str, int]:
        return {n: i for i, n in enumerate(self.names)}

    def __len__(self) -> int:
        return len(self.names)

    def index(self, name: str) -> int:
        """Position of the named entry (``KeyError`` naming it if the model has none)."""
        try:
            return self._index[name]
        except KeyError:
            raise KeyError(f"the model has no parameter {name!r}") from None

    def unpack(self, p) -> tuple[dict, dict]:
        """(points name -> 3-vector, scalars name -> value) of a symbolic or numeric p."""
        P = {n: p[3 * i:3 * i + 3] for i, n in enumerate(self.point_names)}
        base = 3 * len(self.point_names)
        return P, {n: p[base + i] for i, n in enumerate(SCALAR_PARAMS)}

    def pack(self, hp: HardpointSet) -> np.ndarray:
        """The parameter vector of a hardpoint set (NaN where a value is unknown)."""
        scalars = [getattr(getattr(hp, t), f) for t, f in SCALAR_PARAMS.values()]
        xyz = [hp.points[n] for n in self.point_names]
        return np.concatenate(xyz + [np.array([np.nan if v is None else v for v in scalars],
                                              float)])

    def hardpoints(self, hp: HardpointSet, values: dict[str, float]) -> HardpointSet:
        """``hp`` with every entry of p at ``values`` (by name; NaN: not known)."""
        points = {n: np.array([values[f"{n}.{a}"] for a in AXES]) for n in self.point_names}
        tables: dict[str, dict] = {}
        for name, (t, f) in SCALAR_PARAMS.items():
            v = values[name]
            tables.setdefault(t, {})[f] = None if v != v else v
        return hp.replace(points, **{t: getattr(hp, t).model_copy(update=u)
                                     for t, u in tables.items()})

    def values(self, p) -> dict[str, float]:
        """Every entry of a numeric p by name."""
        return dict(zip(self.names, np.asarray(p, float).ravel().tolist()))


class KinematicModel:
    def __init__(self, options: Options):
        self.options = o = options
        self.type, self.side_sign = o.type, o.side_sign
        self.point_names = o.point_names
        self.layout = ParamLayout(o.point_names)

        q = ca.SX.sym("q", 6)
        z, rack, phi = ca.SX.sym("z"), ca.SX.sym("rack"), ca.SX.sym("phi")
        w = ca.SX.sym("w")         # other wheel's travel - this one's (coupled types)
        p = ca.SX.sym("p", len(self.layout))
        P, V = self.layout.unpack(p)
        corner = Corner(o.type, P, q, rack, o.side_sign, o.spring_lower_body, w)

        def heave(e):              # both wheels together: w = 0
            return ca.substitute(e, w, ca.SX(0))

        res_w = corner.closure(z)
        Jq_w = ca.jacobian(res_w, q)
        res, Jq = heave(res_w), heave(Jq_w)
        self.residual = ca.Function("residual", [q, z, rack, p], [res, Jq],
                                    ["q", "z", "rack", "p"], ["res", "jac"])
        self.closure = ca.Function("closure", [q, z, rack, p], [res], ["q", "z", "rack", "p"],
                                   ["res"])
        self.input_jacobian = ca.Function("input_jacobian", [q, z, rack, p],
                                          [ca.jacobian(res, ca.vertcat(z, rack))])
        # the solver's: inputs u = (z, rack, w)
        u3 = ca.vertcat(z, rack, w)
        self.residual_u = ca.Function("residual_u", [q, u3, p], [res_w, Jq_w])
        self.input_jacobian_u = ca.Function("input_jacobian_u", [q, u3, p],
                                            [ca.jacobian(res_w, u3)])
        self.branch = ca.Function("branch", [q, rack, p], [heave(corner.branch_indicators())])
        sens = {k: ca.SX.sym(k, 6) for k in SENSITIVITIES}
        lifted = corner_metrics(corner, q, z, phi, V, o, sens)
        exact = sensitivity_solution(corner, q, z, sens)
        m = dict(zip(lifted, ca.substitute(list(lifted.values()), [sens[k] for k in sens],
                                           [exact[k] for k in sens])))
        # in roll the other wheel moves the opposite way: w = -2 (this wheel's roll travel)
        w_roll = -2 * roll_travel(phi, P, V["loaded_radius_mm"], o.side_sign)
        m = dict(zip(m, ca.substitute(list(m.values()), [w], [w_roll])))
        lifted = dict(zip(lifted, ca.substitute(list(lifted.values()), [w], [w_roll])))
        exact = {k: heave(v) for k, v in exact.items()}
        self._lifted = (q, z, p, phi, rack, sens, lifted)
        self._station_fns: dict[tuple[str, ...], ca.Function] = {}
        self.sensitivity = ca.Function(
            "sensitivity", [q, z, p] + [sens[k] for k in SENSITIVITIES],
            [ca.substitute(heave(r), rack, ca.SX(0)) for r in
             sensitivity_residuals(corner, q, z, sens).values()])
        self.sensitivity_values = ca.Function(
            "sensitivity_values", [q, z, p],
            [ca.substitute(exact[k], rack, ca.SX(0)) for k in SENSITIVITIES])
        self.metrics = ca.Function("metrics", [q, z, rack, phi, p],
                                   [ca.vertcat(*m.values())],
                                   ["q", "z", "rack", "phi", "p"], ["m"], CSE)
        self.roll_travel = ca.Function("roll_travel", [phi, p],
                                       [roll_travel(phi, P, V["loaded_radius_mm"],
                                                    o.side_sign)])

        # one continuation station: tangent predictor from the previous station, then a
        # fixed number of Newton corrections; state = [q, z_prev, rack_prev(, w_prev)],
        # the inputs (z, rack) and, on a coupled type only, w
        nu = 3 if self.type.coupled else 2
        state = ca.SX.sym("state", 6 + nu)
        u = ca.SX.sym("u", nu)
        full = (lambda v: v) if nu == 3 else (lambda v: ca.vertcat(v, 0))
        q_prev, u_prev = state[0:6], full(state[6:])
        res_p, Jq_p = self.residual_u(q_prev, u_prev, p)
        Ju_p = self.input_jacobian_u(q_prev, u_prev, p)
        qk = q_prev - ca.solve(Jq_p, res_p + Ju_p @ (full(u) - u_prev))
        newton = ca.Function("newton", [q, u3, p], [q - ca.solve(Jq_w, res_w)])
        for _ in range(NEWTON_ITERATIONS):
            qk = newton(qk, full(u), p)
        rk, _ = self.residual_u(qk, full(u), p)
        out = ca.vertcat(qk, ca.norm_inf(rk), self.branch(qk, u[1], p))
        self.step = ca.Function("step", [state, u, p], [ca.vertcat(qk, u), out], CSE)

    @cached_property
    def batched(self) -> BatchedCorner:
        """The compiled numeric functions (continuation paths, metric tables), built on
        first use."""
        return BatchedCorner(self)

    def pack(self, hp: HardpointSet) -> np.ndarray:
        """The parameter vector p of a hardpoint set."""
        return self.layout.pack(hp)

    # -- symbolic use (optimiser) -------------------------------------------------------
    def closure_expr(self, q, z, rack, p):
        """Closure residual (6) as an expression of symbolic or numeric arguments."""
        return self.closure(q, z, rack, p)

    def metrics_expr(self, q, z, rack, phi, p) -> dict:
        """Metric expressions by name (symbolic or numeric arguments)."""
        m = self.metrics(q, z, rack, phi, p)
        return {name: m[i] for i, name in enumerate(METRICS)}

    def station_metrics(self, names: tuple[str, ...]) -> ca.Function:
        """Metrics at zero rack and roll as ``f(q, z, p, qz, qzz, qr)``, the pose
        sensitivities as inputs (see :meth:`sensitivities_needed`); one column per call."""
        key = tuple(names)
        if key not in self._station_fns:
            q, z, p, phi, rack, sens, lifted = self._lifted
            exprs = ca.substitute([lifted[n] for n in names], [phi, rack],
                                  [ca.SX(0), ca.SX(0)])
            self._station_fns[key] = ca.Function(
                "station_metrics", [q, z, p] + [sens[k] for k in SENSITIVITIES],
                [ca.vertcat(*exprs)], CSE)
        return self._station_fns[key]

    def sensitivities_needed(self, name: str) -> tuple[str, ...]:
        """The pose sensitivities (:data:`SENSITIVITIES`) metric ``name`` depends on at
        zero rack and roll; the optimiser holds them by :attr:`sensitivity` constraints
        rather than differentiating through linear solves."""
        q, z, p, phi, rack, sens, lifted = self._lifted
        expr = ca.substitute([lifted[name]], [phi, rack], [ca.SX(0), ca.SX(0)])[0]
        return tuple(k for k in SENSITIVITIES if ca.depends_on(expr, sens[k]))

    def moving_points_expr(self, q, rack, p) -> dict:
        """Positions of the moving points (ISO 8855 mm) at pose q, by name."""
        P, _ = self.layout.unpack(p)
        o = self.options
        return Corner(o.type, P, q, rack, o.side_sign, o.spring_lower_body).moving_points()


@lru_cache(maxsize=32)
def _cached_model(options: Options) -> KinematicModel:
    return KinematicModel(options)


def model_for(hp: HardpointSet) -> KinematicModel:
    """The (cached) model matching a hardpoint set's structure."""
    return _cached_model(Options.of(hp))
