"""The quantity registry: every output a target can name, declared once.

A :class:`Quantity` is a function of an *evaluation context* that offers
``ctx.metric(axle, name, z, state)`` (a corner metric at wheel travel ``z``) and
``ctx.input(path)``. The optimiser's context answers with CasADi expressions of the
decision variables (poses at the travel stations held by closure constraints); the
verification context answers with numbers from the continuation solver run on the
optimised hardpoint files read back. So a quantity is written once and serves both,
and a quantity whose verification must be a different computation (a simulation
against a condensed formula) gives its own ``verify``.

Adding a quantity is one :func:`register` call in a module of
:mod:`suspopt.optimise.quantity_sets` (one module per model family: ride, braking,
strut, adjuster ...); every module there is loaded before the registry is read. A
quantity declares the study inputs it ``needs`` so that a target naming it without
them is refused at load time, and the "every quantity" listings leave it out.
"""

from __future__ import annotations

import difflib
import importlib
import math
import pkgutil
from dataclasses import dataclass
from typing import Callable

from ..errors import InputError
from ..kinematics.metrics import METRICS
from .inputs import AXLES

#: nominal magnitude per unit: targets are scaled by it so that mm, deg and N compare
UNIT_SCALE = {"mm": 10.0, "deg": 1.0, "deg/mm": 0.01, "deg/deg": 0.1, "%": 10.0, "-": 0.1,
              "1/mm": 1e-4, "N/mm": 10.0, "N": 100.0, "m": 1.0, "Hz": 0.1, "s": 0.1,
              "deg/g": 0.5, "N m/deg": 100.0, "A": 1.0, "W": 10.0, "J": 10.0,
              "N m": 1.0, "mm/s": 1.0}


@dataclass(frozen=True)
class Quantity:
    """An output: ``pattern`` uses ``{axle}`` for per-axle quantities."""

    pattern: str
    unit: str
    description: str
    fn: Callable                      # fn(ctx, axle, state, z) -> value (z: travel, mm)
    over_travel: bool = False         # meaningful at wheel-travel stations
    verify: Callable | None = None    # independent evaluation, when not fn itself
    needs: Callable | None = None     # needs(axle, state) -> input paths that must be given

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

    def missing(self, values, states) -> list[str]:
        """The input paths it needs that ``values`` (path -> number) lacks or has as
        NaN; ``states`` the study's load states (the first is the design state)."""
        if self.quantity.needs is None:
            return []
        paths = self.quantity.needs(self.axle, self.state or states[0])
        return [p for p in paths if not math.isfinite(values.get(p, math.nan))]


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
    if _name != "wheel_rate_N_per_mm":       # the ride set's, at the load state
        register(_metric_quantity(_name, _unit, _desc))


_LOADED = False


def _load_sets() -> None:
    """Import every module of :mod:`suspopt.optimise.quantity_sets` (they register)."""
    global _LOADED
    if not _LOADED:
        _LOADED = True
        from . import quantity_sets
        for mod in pkgutil.iter_modules(quantity_sets.__path__):
            importlib.import_module(f"{quantity_sets.__name__}.{mod.name}")


def registry() -> dict[str, Quantity]:
    _load_sets()
    return QUANTITIES


def names(axles=AXLES, values=None, states=("",)) -> list[str]:
    """Every concrete quantity name for the given axles (design state); with
    ``values`` (input path -> number) only those whose needs are met."""
    out = []
    for pattern, q in registry().items():
        for name in [pattern.format(axle=a) for a in axles] if q.per_axle else [pattern]:
            if values is not None and q.needs is not None:
                axle = name.split(".")[0] if q.per_axle else None
                if QuantityRef(name, q, axle, "").missing(values, states):
                    continue
            out.append(name)
    return out


def resolve(name: str, axles, states, *, file: str | None = None,
            key: str | None = None) -> QuantityRef:
    """Parse ``[<axle>.]<quantity>[@<state>]`` against the registry and the study."""
    base, _, state = name.partition("@")
    if state and state not in states:
        raise InputError(f"unknown load state {state!r} in {name!r} (the study has "
                         f"{', '.join(states) or 'no load states'})", file=file, key=key)
    head, _, rest = base.partition(".")
    reg = registry()
    if head in AXLES and "{axle}." + rest in reg:
        if head not in axles:
            raise InputError(f"{name!r} names the {head} axle, which the study does not "
                             "have", file=file, key=key)
        return QuantityRef(name, reg["{axle}." + rest], head, state)
    if base in reg and not reg[base].per_axle:
        return QuantityRef(name, reg[base], None, state)
    close = difflib.get_close_matches(base, names(axles), n=1, cutoff=0.7)
    hint = f"did you mean {close[0]!r}?" if close else "see `suspopt check --quantities`"
    raise InputError(f"unknown quantity {name!r} ({hint})", file=file, key=key)
