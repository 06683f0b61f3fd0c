"""The quantity registry: every output a target can name, declared once.

A :class:`Quantity` is a function of an *evaluation context* that offers
``ctx.metric(axle, name, z, state)`` (a corner metric at wheel travel ``z``) and
``ctx.input(path)``. The optimiser's context answers with CasADi expressions of the
decision variables (poses at the travel stations held by closure constraints); the
verification context answers with numbers from the continuation solver run on the
optimised hardpoint files read back. So a quantity is written once and serves both,
and a quantity whose verification must be a different computation (a simulation
against a condensed formula) gives its own ``verify``.

Adding a quantity is one :func:`register` call next to its model.
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass
from typing import Callable

from ..errors import InputError
from ..kinematics.metrics import METRICS
from .inputs import AXLES

#: nominal magnitude per unit: targets are scaled by it so that mm, deg and N compare
UNIT_SCALE = {"mm": 10.0, "deg": 1.0, "deg/mm": 0.01, "deg/deg": 0.1, "%": 10.0, "-": 0.1,
              "1/mm": 1e-4, "N/mm": 10.0, "N": 100.0, "m": 1.0, "Hz": 0.1, "s": 0.1,
              "deg/g": 0.5, "N m/deg": 100.0, "A": 1.0, "W": 10.0, "J": 10.0}


@dataclass(frozen=True)
class Quantity:
    """An output: ``pattern`` uses ``{axle}`` for per-axle quantities."""

    pattern: str
    unit: str
    description: str
    fn: Callable                      # fn(ctx, axle, state, z) -> value (z: travel, mm)
    over_travel: bool = False         # meaningful at wheel-travel stations
    verify: Callable | None = None    # independent evaluation, when not fn itself

    @property
    def scale(self) -> float:
        return UNIT_SCALE.get(self.unit, 1.0)

    @property
    def per_axle(self) -> bool:
        return "{axle}" in self.pattern


@dataclass(frozen=True)
class QuantityRef:
    """A resolved quantity name: which quantity, for which axle and load state."""

    name: str                         # as written, e.g. "front.rc_height_mm@unladen"
    quantity: Quantity
    axle: str | None
    state: str                        # load state ("" = the design state)

    def evaluate(self, ctx, z=0.0):
        return self.quantity.fn(ctx, self.axle, self.state, z)

    def verify(self, ctx, z=0.0):
        f = self.quantity.verify or self.quantity.fn
        return f(ctx, self.axle, self.state, z)


QUANTITIES: dict[str, Quantity] = {}


def register(q: Quantity) -> Quantity:
    if q.pattern in QUANTITIES:
        raise ValueError(f"quantity {q.pattern!r} registered twice")
    QUANTITIES[q.pattern] = q
    return q


def _metric_quantity(metric: str, unit: str, description: str) -> Quantity:
    return Quantity("{axle}." + metric, unit, description,
                    lambda ctx, axle, state, z: ctx.metric(axle, metric, z, state),
                    over_travel=True)


for _name, (_unit, _desc) in METRICS.items():
    register(_metric_quantity(_name, _unit, _desc))


def names(axles=AXLES) -> list[str]:
    """Every concrete quantity name for the given axles (design state)."""
    out = []
    for pattern, q in QUANTITIES.items():
        out += [pattern.format(axle=a) for a in axles] if q.per_axle else [pattern]
    return out


def resolve(name: str, axles, states, *, file: str | None = None,
            key: str | None = None) -> QuantityRef:
    """Parse ``[<axle>.]<quantity>[@<state>]`` against the registry and the study."""
    base, _, state = name.partition("@")
    if state and state not in states:
        raise InputError(f"unknown load state {state!r} in {name!r} (the study has "
                         f"{', '.join(states) or 'no load states'})", file=file, key=key)
    head, _, rest = base.partition(".")
    if head in AXLES and "{axle}." + rest in QUANTITIES:
        if head not in axles:
            raise InputError(f"{name!r} names the {head} axle, which the study does not "
                             "have", file=file, key=key)
        return QuantityRef(name, QUANTITIES["{axle}." + rest], head, state)
    if base in QUANTITIES and not QUANTITIES[base].per_axle:
        return QuantityRef(name, QUANTITIES[base], None, state)
    close = difflib.get_close_matches(base, names(axles), n=1, cutoff=0.7)
    hint = f"did you mean {close[0]!r}?" if close else "see `suspopt check --quantities`"
    raise InputError(f"unknown quantity {name!r} ({hint})", file=file, key=key)
