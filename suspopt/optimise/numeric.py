"""Numeric evaluation of quantities: the counterpart of the NLP's context.

:class:`NumericContext` implements :class:`~.context.VerifyContext`:
``metric`` and ``station`` answer from the continuation solver run on given hardpoint
sets (for the verification: the optimised files read back), over any array of wheel
travels, so a target over travel is checked at dense stations rather than the NLP's.
"""

from __future__ import annotations

import numpy as np

from ..geometry import HardpointSet
from ..kinematics.batched import evaluate
from ..kinematics.solver import CornerSolver
from .paths import paths
from .problem import Problem


def numeric_context(problem: Problem, values: dict[str, float] | None = None,
                    hardpoints: dict[str, HardpointSet] | None = None) -> "NumericContext":
    """The numeric context of a design, the one way to build one: ``values`` every
    input (default: the problem's own, its variables at their baselines);
    ``hardpoints`` per axle (default: each axle's corner at those values in the design
    state; the verification passes the optimised files as read back)."""
    values = problem.values() if values is None else values
    if hardpoints is None:
        hardpoints = {a: am.hardpoints_at(values, problem.states[0])
                      for a, am in problem.axles.items()}
    return NumericContext(problem, values, hardpoints)


class NumericContext:
    """The numeric :class:`~.context.VerifyContext` (build it with
    :func:`numeric_context`)."""

    def __init__(self, problem: Problem, values: dict[str, float],
                 hardpoints: dict[str, HardpointSet]):
        self.problem = problem
        self.values = values
        self.hardpoints = hardpoints
        self._solvers: dict[tuple[str, str], CornerSolver] = {}
        self._tables: dict[tuple, dict] = {}
        self._poses: dict[tuple, np.ndarray] = {}
        self._memo: dict = {}

    def memo(self, key, build):
        """A verification computation shared by the quantities that read it (a ramp,
        a simulation): built once per context."""
        if key not in self._memo:
            self._memo[key] = build()
        return self._memo[key]

    def input(self, path: str) -> float:
        return self.values[path]

    def solver(self, axle: str, state: str) -> CornerSolver:
        state = self.problem.state(state)
        if (axle, state) not in self._solvers:
            hp = self.hardpoints[axle]
            cg = self.values[paths.load_state(state).cg_height_mm]
            if cg == cg and cg != hp.vehicle.cg_height_mm:     # another load state's CG
                hp = hp.replace(vehicle=hp.vehicle.model_copy(update={"cg_height_mm": cg}))
            self._solvers[axle, state] = CornerSolver(hp)
        return self._solvers[axle, state]

    def metric(self, axle: str, name: str, z, state: str):
        """The metric at travel(s) z: a float for a scalar z, else an array."""
        zs = np.atleast_1d(np.asarray(z, float))
        key = (axle, self.problem.state(state), zs.tobytes())
        if key not in self._tables:
            s = self.solver(axle, state)
            if zs.size == 1 and zs[0] == 0.0:
                self._tables[key] = {k: np.array([v]) for k, v in s.design().items()}
            else:
                table = s.metrics(s.solve(zs))
                self._tables[key] = {c: table[c].to_numpy() for c in table.columns}
        col = self._tables[key][name]
        return float(col[0]) if np.ndim(z) == 0 else col

    def poses(self, axle: str, z, state: str) -> np.ndarray:
        """Knuckle poses (6 x n) at travels z, by the continuation solver."""
        zs = np.atleast_1d(np.asarray(z, float))
        key = (axle, self.problem.state(state), zs.tobytes())
        if key not in self._poses:
            self._poses[key] = self.solver(axle, state).solve(zs).q
        return self._poses[key]

    def station(self, axle: str, fn, z, state: str, paths):
        """A :class:`~.stations.StationFunction`'s output at travel(s) z on the solved
        poses: an n_out vector for a scalar z, else n_out x len(z)."""
        zs = np.atleast_1d(np.asarray(z, float))
        s = self.solver(axle, state)
        n = zs.size
        a = np.array([self.values[p] for p in paths], float)
        out, = evaluate(fn.function(s.model).map(n), self.poses(axle, zs, state), zs, s.p, a)
        return out[:, 0] if np.ndim(z) == 0 else out
