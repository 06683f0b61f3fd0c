"""The symbolic corner model and its compiled numeric functions.

One :class:`KinematicModel` per (type, side, spring carrier, point set). Its inputs are

* ``q`` (6): knuckle pose (see :mod:`.templates`),
* ``z`` (mm): wheel-centre travel, + bump; ``rack`` (mm): + toward +y (left); ``phi``
  (rad): body roll, + left side up,
* ``p``: hardpoint coordinates (ISO 8855, mm, in :attr:`point_names` order) then the
  loaded radius (mm),
* ``veh``: vehicle data (:data:`.metrics.VEHICLE_PARAMS`).

The same SX graph gives the closure residual and metrics both as compiled functions
(for sweeps, vectorised with ``mapaccum``/``map``) and as expressions for the NLP
(:meth:`closure_expr`, :meth:`metrics_expr`).
"""

from __future__ import annotations

from functools import lru_cache

import casadi as ca
import numpy as np

from ..geometry import HardpointSet
from .metrics import METRICS, VEHICLE_PARAMS, corner_metrics, roll_travel
from .templates import Corner

NEWTON_ITERATIONS = 2     # per station after the tangent predictor, in the fast path
CSE = {"cse": True}       # common-subexpression elimination: ~20 % fewer operations


class KinematicModel:
    def __init__(self, kind: str, side_sign: float, point_names: tuple[str, ...],
                 spring_lower_body: str = "lca"):
        self.kind = kind
        self.side_sign = side_sign
        self.point_names = tuple(point_names)
        self.spring_lower_body = spring_lower_body
        self.n_p = 3 * len(self.point_names) + 1

        q = ca.SX.sym("q", 6)
        z, rack, phi = ca.SX.sym("z"), ca.SX.sym("rack"), ca.SX.sym("phi")
        p = ca.SX.sym("p", self.n_p)
        veh = ca.SX.sym("veh", len(VEHICLE_PARAMS))
        P, radius = self._unpack(p)
        corner = Corner(kind, P, q, rack, side_sign, spring_lower_body)
        res = corner.closure(z)
        Jq = ca.jacobian(res, q)
        self.residual = ca.Function("residual", [q, z, rack, p], [res, Jq],
                                    ["q", "z", "rack", "p"], ["res", "jac"])
        self.input_jacobian = ca.Function("input_jacobian", [q, z, rack, p],
                                          [ca.jacobian(res, ca.vertcat(z, rack))])
        self.branch = ca.Function("branch", [q, rack, p], [corner.branch_indicators()])
        m = corner_metrics(corner, q, z, phi, radius, veh)
        self.metrics = ca.Function("metrics", [q, z, rack, phi, p, veh],
                                   [ca.vertcat(*m.values())],
                                   ["q", "z", "rack", "phi", "p", "veh"], ["m"], CSE)
        self.roll_travel = ca.Function("roll_travel", [phi, p],
                                       [roll_travel(phi, P, radius, side_sign)])

        # one continuation station: tangent predictor from the previous station, then a
        # fixed number of Newton corrections; state = [q, z_prev, rack_prev]
        state = ca.SX.sym("state", 8)
        u = ca.SX.sym("u", 2)
        q_prev, z_prev, r_prev = state[0:6], state[6], state[7]
        res_p, Jq_p = self.residual(q_prev, z_prev, r_prev, p)
        Ju_p = self.input_jacobian(q_prev, z_prev, r_prev, p)
        qk = q_prev - ca.solve(Jq_p, res_p + Ju_p @ (u - ca.vertcat(z_prev, r_prev)))
        newton = ca.Function("newton", [q, z, rack, p], [q - ca.solve(Jq, res)])
        for _ in range(NEWTON_ITERATIONS):
            qk = newton(qk, u[0], u[1], p)
        rk, _ = self.residual(qk, u[0], u[1], p)
        out = ca.vertcat(qk, ca.norm_inf(rk), self.branch(qk, u[1], p))
        self.step = ca.Function("step", [state, u, p], [ca.vertcat(qk, u), out], CSE)

    # -- parameters ---------------------------------------------------------------------
    def _unpack(self, p):
        P = {n: p[3 * i:3 * i + 3] for i, n in enumerate(self.point_names)}
        return P, p[-1]

    def pack(self, hp: HardpointSet) -> np.ndarray:
        """The parameter vector p of a hardpoint set."""
        xyz = [hp.points[n] for n in self.point_names]
        return np.concatenate(xyz + [np.array([hp.wheel.loaded_radius_mm])])

    @staticmethod
    def vehicle_vector(hp: HardpointSet) -> np.ndarray:
        v, s = hp.vehicle, hp.spring
        nan = float("nan")
        known = s.free_length_mm is not None
        vals = {
            "wheelbase_mm": v.wheelbase_mm or nan,
            "cg_height_mm": v.cg_height_mm or nan,
            "brake_front_fraction": v.brake_front_fraction,
            "drive_front_fraction": v.drive_front_fraction,
            "brakes_inboard": 1.0 if v.brakes == "inboard" else 0.0,
            "axle_front": 1.0 if hp.suspension.axle == "front" else 0.0,
            "c_factor_mm_per_rev": v.c_factor_mm_per_rev or nan,
            "spring_rate_N_per_mm": s.rate_N_per_mm or nan,
            "spring_free_length_mm": s.free_length_mm if known else 0.0,
            "spring_free_length_known": 1.0 if known else 0.0,
        }
        return np.array([vals[k] for k in VEHICLE_PARAMS])

    # -- symbolic use (optimiser) -------------------------------------------------------
    def closure_expr(self, q, z, rack, p):
        """Closure residual (6) as an expression of symbolic or numeric arguments."""
        return self.residual(q, z, rack, p)[0]

    def metrics_expr(self, q, z, rack, phi, p, veh) -> dict:
        """Metric expressions by name (symbolic or numeric arguments)."""
        m = self.metrics(q, z, rack, phi, p, veh)
        return {name: m[i] for i, name in enumerate(METRICS)}


@lru_cache(maxsize=32)
def _cached_model(kind, side_sign, point_names, spring_lower_body):
    return KinematicModel(kind, side_sign, point_names, spring_lower_body)


def model_for(hp: HardpointSet) -> KinematicModel:
    """The (cached) model matching a hardpoint set's type, side and point set."""
    body = hp.suspension.spring_lower_body if hp.type == "double_wishbone" else "knuckle"
    return _cached_model(hp.type, hp.side_sign, hp.point_names(), body)
