"""Constraint models per suspension type, the continuation solver and the metrics.

Typical use::

    from suspopt.geometry import load_hardpoints
    from suspopt.kinematics import CornerSolver
    from suspopt.kinematics.axle import Axle

    solver = CornerSolver(load_hardpoints("hardpoints/minicar_front.toml"))
    solver.design()["camber_gain_deg_per_mm"]
    table = Axle(solver).sweep(travel_mm=np.arange(-50, 51, 5)).table   # a DataFrame

For the optimiser, :func:`model_for` gives the symbolic model whose
:meth:`~KinematicModel.closure_expr` and :meth:`~KinematicModel.metrics_expr` accept
CasADi symbols for the hardpoint parameters.
"""

from .metrics import METRICS, SCALAR_PARAMS, ackermann
from .model import KinematicModel, model_for
from .solver import CornerSolver, Solution

__all__ = ["METRICS", "SCALAR_PARAMS", "ackermann", "KinematicModel", "model_for",
           "CornerSolver", "Solution"]
