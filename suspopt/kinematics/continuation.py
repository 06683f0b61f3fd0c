"""The compiled continuation of a corner model, for one design or a batch of designs.

One :class:`BatchedCorner` per model (:attr:`~.model.KinematicModel.batched`) holds the
compiled numeric functions: the continuation path (tangent predictor and Newton per
station, one ``mapaccum`` call for a whole path), the metrics and roll-travel tables
and the moving points. :meth:`BatchedCorner.paths` runs the path of B designs at once
(the parameter vectors as columns) and says, per design, whether every station closed
on the design's assembly branch; the corner solver (:mod:`.solver`) calls it with one
design and re-solves a failed path carefully, the sweep evaluator with a batch.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from .batched import BySize, evaluate
from .compiled import compiled

TOL_MM = 1e-10            # closure residual accepted (link-length error, mm)


class BatchedCorner:
    """The compiled numeric functions of a :class:`~.model.KinematicModel` ``m``."""

    def __init__(self, m):
        step = compiled(m.step)
        metrics = compiled(m.metrics)
        q, r = ca.SX.sym("q", 6), ca.SX.sym("r")
        p = ca.SX.sym("p", len(m.layout))
        moving = m.moving_points_expr(q, r, p)
        #: the continuation inputs per station: travel, rack and, on a coupled type, w
        self.n_inputs = 3 if m.type.coupled else 2
        self.accumulator = BySize(lambda n: step.mapaccum("path", n, [0], [0]))
        # the parameters (the last input) shared by every station, not repeated
        self.metrics = BySize(lambda n: metrics.map("metrics", "serial", n, [4], []))
        self.roll_travel = BySize(lambda n: m.roll_travel.map("roll_travel", "serial", n,
                                                               [1], []))
        self.points = ca.Function("points", [q, r, p], [ca.vertcat(*moving.values())])
        self.point_names = tuple(moving)
        self._branch = BySize(m.branch.map)
        self._paths: dict[tuple[int, int], ca.Function] = {}

    def branch_signs(self, P: np.ndarray) -> np.ndarray:
        """Signs of the assembly-branch indicators at the design position of each design
        (a column of ``P`` each): (indicators x B)."""
        B = P.shape[1]
        return np.sign(evaluate(self._branch(B), np.zeros((6, B)), 0.0, P)[0])

    def paths(self, start: np.ndarray, U: np.ndarray, P: np.ndarray, branch0: np.ndarray):
        """The continuation of B designs through the same n stations.

        ``start``: the solved state of each design, pose then inputs ((6 + n_inputs) x B,
        or one column for one design); ``U``: the stations' inputs (n_inputs x n);
        ``P``: the designs' parameter vectors (one per column); ``branch0``: their
        assembly-branch signs (:meth:`branch_signs`). Returns the poses
        (6 x n x B), each design's largest closure residual (B) and whether every one of
        its stations closed (within :data:`TOL_MM`, finite) on its branch (B, bool)."""
        P = np.asarray(P, float).reshape(len(P), -1)
        B, n = P.shape[1], U.shape[1]
        if B == 1:                            # one design: the path itself, unmapped
            _, Y = evaluate(self.accumulator(n), start, U, P)
            Y = Y.reshape(-1, 1, n)
        else:
            key = (n, B)
            if key not in self._paths:
                self._paths[key] = self.accumulator(n).map(B)
            _, Y = evaluate(self._paths[key], start, np.tile(U, B), np.repeat(P, n, axis=1))
            Y = Y.reshape(-1, B, n)
        res = Y[6]
        signs = np.sign(Y[7:])
        branch0 = np.asarray(branch0).reshape(len(signs), B)
        ok = np.all(np.isfinite(Y), axis=(0, 2)) & ~(res.max(axis=1) > TOL_MM) & \
            ~np.any(signs != branch0[:, :, None], axis=(0, 2))
        return Y[:6].transpose(0, 2, 1), res.max(axis=1), ok
