"""The evaluation context: what a quantity's function is given.

A quantity (:mod:`.quantities`) is written once against :class:`Context` and so serves
both contexts that implement it: the NLP's (:class:`~.stations.NlpContext`, CasADi
expressions of the decision variables) and the numeric one
(:class:`~.numeric.NumericContext`, numbers from the continuation solver on given
hardpoint sets; built by :func:`~.numeric.numeric_context`). A verification, which
re-solves the design, may also ask for the numeric context's solvers and poses
(:class:`VerifyContext`).
"""

from __future__ import annotations

from typing import Any, Callable, Protocol, runtime_checkable


@runtime_checkable
class Context(Protocol):
    """The interface every quantity function ``fn(ctx, axle, state, z)`` takes."""

    #: the :class:`~.problem.Problem` being evaluated (its inputs, axles, load states,
    #: settings)
    problem: Any

    def input(self, path: str) -> Any:
        """A study input's value (a number, or an expression of the decision variables)."""

    def metric(self, axle: str, name: str, z: Any, state: str) -> Any:
        """A corner metric of ``axle`` at wheel travel(s) ``z`` (mm) in load state
        ``state`` ('' the design state)."""

    def station(self, axle: str, fn: Any, z: Any, state: str, paths: Any) -> Any:
        """A :class:`~.stations.StationFunction`'s output at travel(s) ``z``, its extra
        inputs the values at ``paths``."""

    def memo(self, key: Any, build: Callable[[], Any]) -> Any:
        """A computation shared by the quantities that read it, built once per context."""


@runtime_checkable
class VerifyContext(Context, Protocol):
    """The numeric context as verifications use it: the corners solved again."""

    #: per axle, the hardpoint set being evaluated
    hardpoints: dict

    def solver(self, axle: str, state: str) -> Any:
        """The continuation solver of ``axle``'s corner at a load state."""

    def poses(self, axle: str, z: Any, state: str) -> Any:
        """Knuckle poses (6 x n) at travels ``z``."""
