"""The quantity registry: every output a target can name, declared once.

A :class:`Quantity` is a function of an *evaluation context*
(:class:`~.context.Context`) that offers ``ctx.metric(axle, name, z, state)`` (a corner
metric at wheel travel ``z``) and ``ctx.input(path)``. The optimiser's context answers
with CasADi expressions of the decision variables (poses at the travel stations held by
closure constraints); the verification context answers with numbers from the
continuation solver run on the optimised hardpoint files read back. So a quantity is
written once and serves both, and a quantity whose verification must be a different
computation (a simulation against a condensed formula) gives its own ``verify``.

Adding a quantity is one :func:`register` call in a module of
:mod:`suspopt.optimise.quantity_sets` (one module per model family: ride, braking,
strut, adjuster ...); every module there is loaded before the registry is read. A
quantity declares the study inputs it ``needs`` so that a target naming it without
them is refused at load time, and the "every quantity" listings leave it out.
"""

from __future__ import annotations

import difflib
import fnmatch
import importlib
import math
import pkgutil
from dataclasses import dataclass
from typing import Callable

import numpy as np

from ..axles import AXLES
from ..errors import InputError
from ..kinematics.metrics import METRICS

#: nominal magnitude per unit: targets are scaled by it so that mm, deg and N compare
UNIT_SCALE = {"mm": 10.0, "deg": 1.0, "deg/mm": 0.01, "deg/deg": 0.1, "%": 10.0, "-": 0.1,
              "1/mm": 1e-4, "N/mm": 10.0, "N": 100.0, "m": 1.0, "Hz": 0.1, "s": 0.1,
              "deg/g": 0.5, "N m/deg": 100.0, "A": 1.0, "W": 10.0, "J": 10.0, "m/s2": 0.1,
              "N m": 1.0, "mm/s": 1.0, "deg/kN": 0.1, "mm/kN": 1.0, "deg/kN m": 1.0}


@dataclass(frozen=True)
class Quantity:
    """An output: ``pattern`` uses ``{axle}`` for per-axle quantities and ``{case}`` for
    one per name that ``cases(values)`` finds in the study's inputs (a load case, say);
    such a quantity's ``fn``, ``verify`` and ``needs`` take the name as a last argument.

    ``parts`` = "largest" (or "smallest"): the quantity is the largest (smallest) of
    several values, and ``fn`` returns them all (a column in the NLP, an array whose
    first axis runs over them numerically). The NLP holds every part to a target (an
    epigraph for minimise, a bound on each for max), which is exact and smooth where a
    max() is not; the reported value is the largest (smallest) part."""

    pattern: str
    unit: str
    description: str
    fn: Callable                      # fn(ctx: Context, axle, state, z) -> value (z: mm)
    over_travel: bool = False         # meaningful at wheel-travel stations
    verify: Callable | None = None    # independent evaluation, when not fn itself
    needs: Callable | None = None     # needs(axle, state) -> input paths that must be given
    parts: str | None = None          # "largest" | "smallest": see above
    cases: Callable | None = None     # cases(values) -> the names that fill {case}
    target: bool = True               # False: an analysis output (a time-domain peak,
                                      # say) that no NLP expression stands for
    verify_rel_tol: float = 0.0       # a statistical verification's relative spread:
                                      # bounds and agreement are judged within it
    model_rel_tol: float = 0.0        # the verification is a fuller model: predicted
                                      # and verified agree within this relative
                                      # difference (bounds: the verified value alone)
    costly_hessian: bool = False      # IPOPT uses a quasi-Newton Hessian when it appears
    #: whether the verification is a formulation of its own that can disagree with the
    #: NLP's: None derives it (True exactly when a ``verify`` is given); a quantity whose
    #: ``verify`` restates ``fn`` says False, and its targets report "not independently
    #: verified" rather than an agreement that follows by construction
    independent: bool | None = None

    @property
    def verified_independently(self) -> bool:
        if self.independent is not None:
            return self.independent
        return self.verify is not None and self.verify is not self.fn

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
    case: str | None = None           # what fills the pattern's {case}

    @property
    def _extra(self) -> tuple:
        return () if self.case is None else (self.case,)

    def evaluate(self, ctx, z=0.0):
        """The value in the NLP (every part, for a quantity of parts)."""
        return self.quantity.fn(ctx, self.axle, self.state, z, *self._extra)

    def verify(self, ctx, z=0.0):
        """The verification model's value (numeric context), the reported part."""
        f = self.quantity.verify or self.quantity.fn
        return self._reported(f(ctx, self.axle, self.state, z, *self._extra))

    def condensed(self, ctx, z=0.0):
        """The condensed formula the NLP and the sweeps use, evaluated numerically (the
        reported part): a sweep's value for this name."""
        return self._reported(self.quantity.fn(ctx, self.axle, self.state, z, *self._extra))

    def _reported(self, v):
        if self.quantity.parts == "largest":
            return np.max(np.asarray(v, float), axis=0)
        if self.quantity.parts == "smallest":
            return np.min(np.asarray(v, float), axis=0)
        return v

    def missing(self, values, states) -> list[str]:
        """The input paths it needs that ``values`` (path -> number) lacks or has as
        NaN; ``states`` the study's load states (the first is the design state)."""
        if self.quantity.needs is None:
            return []
        paths = self.quantity.needs(self.axle, self.state or states[0], *self._extra)
        return [p for p in paths if not _given(p, values)]


def _given(path: str, values) -> bool:
    """A needed path is finite in ``values``; a pattern (``load_cases.*.ax_g``) needs
    at least one finite match."""
    if "*" in path:
        return any(fnmatch.fnmatchcase(p, path) and math.isfinite(v) for p, v in values.items())
    return math.isfinite(values.get(path, math.nan))


QUANTITIES: dict[str, Quantity] = {}


def register(q: Quantity) -> Quantity:
    if q.pattern in QUANTITIES:
        raise ValueError(f"quantity {q.pattern!r} registered twice")
    QUANTITIES[q.pattern] = q
    return q


def _metric_quantity(metric: str, unit: str, description: str) -> Quantity:
    # independent: the verification re-solves the written and parsed-back file by the
    # continuation solver (its own poses, and sensitivities by linear solves), where the
    # NLP reads its pose and sensitivity variables; the pose-to-metric definitions are
    # shared (checked against numpy references in the tests, not by the verification)
    return Quantity("{axle}." + metric, unit, description,
                    lambda ctx, axle, state, z: ctx.metric(axle, metric, z, state),
                    over_travel=True, independent=True)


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
        cases = [None] if q.cases is None else \
            (q.cases(values) if values is not None else ["<case>"])
        for case in cases:
            for axle in axles if q.per_axle else [None]:
                name = pattern.format(axle=axle, case=case)
                if values is not None and q.needs is not None and \
                        QuantityRef(name, q, axle, "", case).missing(values, states):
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
    for pattern, q in reg.items():                  # one per case: <prefix>{case}
        if q.cases is None or not pattern.endswith("{case}"):
            continue
        prefix = pattern[:-len("{case}")]
        axle = head if q.per_axle else None
        if q.per_axle and (head not in AXLES or not prefix.startswith("{axle}.")):
            continue
        pre = prefix.format(axle=axle)
        if base.startswith(pre) and len(base) > len(pre):
            if q.per_axle and head not in axles:
                raise InputError(f"{name!r} names the {head} axle, which the study does "
                                 "not have", file=file, key=key)
            return QuantityRef(name, q, axle, state, base[len(pre):])
    close = difflib.get_close_matches(base, names(axles), n=1, cutoff=0.7)
    hint = f"did you mean {close[0]!r}?" if close else "see `suspopt check --quantities`"
    raise InputError(f"unknown quantity {name!r} ({hint})", file=file, key=key)
