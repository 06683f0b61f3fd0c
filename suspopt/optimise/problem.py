"""The optimisation problem described, before it is transcribed: named decision
variables with bounds and ties, targets on named quantities, the axles' corner models.

The study layer builds a :class:`Problem` from a study file; :mod:`.nlp` transcribes and
solves it; the result is read back by the same names.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from ..geometry import HardpointSet
from ..kinematics.model import KinematicModel, model_for
from .inputs import InputSet
from .quantities import QuantityRef


#: the NLP's default margin inside a target's band, as a fraction of its scale
DEFAULT_MARGIN = 1e-3


@dataclass(frozen=True)
class DesignVariable:
    path: str
    baseline: float
    lower: float
    upper: float
    unit: str
    tie: tuple[str, ...] = ()

    @property
    def scale(self) -> float:
        """Half the bound width: the optimiser works on (value - baseline) / scale."""
        return max(0.5 * (self.upper - self.lower), 1e-6)


@dataclass(frozen=True)
class Derived:
    """Inputs computed from other inputs: ``outputs`` (paths) = ``fn(get)``, with
    ``get(path)`` another input's value -- a number, or in the NLP an expression of the
    decision variables -- so that moving a design input (a spring inclination) moves the
    inputs made from it (the spring seats) in the NLP, the results and the files alike."""

    outputs: tuple[str, ...]
    fn: Callable

    def apply(self, get) -> dict:
        return dict(zip(self.outputs, self.fn(get)))


@dataclass(frozen=True)
class TargetSpec:
    """A goal on a quantity, over a set of wheel-travel stations (0 = design).

    ``kind``: "equal" (goal +- tolerance), "bounds" (lower/upper), "minimise",
    "maximise" (weight), "curve" (goal values at the stations, RMS tolerance).
    """

    name: str
    ref: QuantityRef
    kind: str
    stations: np.ndarray                   # NLP stations (mm)
    verify_stations: np.ndarray            # verification stations (mm)
    goal: float | None = None
    tolerance: float | None = None
    lower: float | None = None
    upper: float | None = None
    weight: float = 1.0
    curve: tuple[np.ndarray, np.ndarray] | None = None   # (travel_mm, value)
    key: str = ""                          # where it is in the study file (messages)
    margin: float = 0.0                    # the NLP keeps this far inside bounds/tolerance
                                           # (0: DEFAULT_MARGIN, see nlp_margin)

    @property
    def unit(self) -> str:
        return self.ref.quantity.unit

    @property
    def scale(self) -> float:
        return self.tolerance if self.kind in ("equal", "curve") else self.ref.quantity.scale

    @property
    def nlp_margin(self) -> float:
        """How far inside its band the NLP holds the target: ``margin`` when given, else
        DEFAULT_MARGIN of its scale (the tolerance, or the unit's nominal size), at most
        a quarter of a two-sided band, so that an optimum on an edge verifies with room
        rather than on the last digit."""
        if self.margin:
            return self.margin
        if self.kind == "equal":
            return DEFAULT_MARGIN * self.tolerance
        if self.kind == "bounds":
            m = DEFAULT_MARGIN * self.ref.quantity.scale
            if self.lower is not None and self.upper is not None:
                m = min(m, 0.25 * (self.upper - self.lower))
            return m
        return 0.0

    def curve_at(self, z) -> np.ndarray:
        return np.interp(z, *self.curve)

    def reduce(self, values, z) -> float:
        """The one number a target reports from its values at travels ``z``: the value
        farthest from its goal (equal), the one nearest to (or past) a bound, the
        extreme that is optimised, or the RMS deviation from a curve."""
        v = np.atleast_1d(np.asarray(values, float))
        if v.size == 1 and self.kind != "curve":
            return float(v[0])
        if self.kind == "equal":
            return float(v[np.argmax(np.abs(v - self.goal))])
        if self.kind == "minimise":
            return float(v.max())
        if self.kind == "maximise":
            return float(v.min())
        if self.kind == "curve":
            return float(np.sqrt(np.mean((v - self.curve_at(z)) ** 2)))
        margins = []
        if self.lower is not None:
            margins.append((v - self.lower, v))
        if self.upper is not None:
            margins.append((self.upper - v, v))
        m, vals = min(margins, key=lambda mv: mv[0].min())
        return float(vals[np.argmin(m)])


@dataclass
class AxleModel:
    """One axle of the study: its corner's hardpoints as the study reads them (overrides
    applied), the corner model, and ``source(param, state)``: the input path that feeds
    each entry of the model's parameter vector (the study's declarations say)."""

    name: str
    hardpoints: HardpointSet
    source: Callable[[str, str], str]
    model: KinematicModel = field(init=False)

    def __post_init__(self):
        self.model = model_for(self.hardpoints)

    def param_paths(self, state: str) -> list[str]:
        """The input path of each entry of the model's parameter vector."""
        return [self.source(n, state) for n in self.model.layout.names]

    def hardpoints_at(self, values: dict[str, float], state: str) -> HardpointSet:
        """The corner with every input at ``values`` (points ISO 8855 mm), as a
        hardpoint set: what the optimised file holds and the verification reads."""
        layout = self.model.layout
        return layout.hardpoints(self.hardpoints, dict(zip(
            layout.names, (values[p] for p in self.param_paths(state)))))


@dataclass
class Problem:
    inputs: InputSet
    axles: dict[str, AxleModel]
    states: tuple[str, ...]                # load states; the first is the design state
    variables: list[DesignVariable]
    targets: list[TargetSpec]
    max_iterations: int = 300
    tolerance: float = 1e-9
    multi_start: int = 1
    seed: int = 0
    #: non-numeric study settings the quantity sets read, by family (e.g. "adjuster":
    #: the screw type and the corner that loads it)
    settings: dict = field(default_factory=dict)
    derived: tuple[Derived, ...] = ()

    def state(self, name: str) -> str:
        """'' (the design state) or a named one, as a concrete state name."""
        return name or self.states[0]

    def values(self, moved: dict[str, float] | None = None) -> dict[str, float]:
        """Every input's value, with the given variables moved (ties follow)."""
        vals = {i.path: i.value for i in self.inputs}
        for v in self.variables:
            if moved and v.path in moved:
                delta = moved[v.path] - v.baseline
                vals[v.path] = moved[v.path]
                for t in v.tie:
                    vals[t] = self.inputs.get(t).value + delta
        for d in self.derived:
            vals.update({k: float(v) for k, v in d.apply(vals.__getitem__).items()})
        return vals
