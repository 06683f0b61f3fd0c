"""The optimisation problem described, before it is transcribed: named decision
variables with bounds and ties, targets on named quantities (:mod:`.targets`), the
axles' corner models.

The study layer builds a :class:`Problem` from a study file; :mod:`.transcription`
transcribes it and :mod:`.nlp` solves it; the result is read back by the same names.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable


from ..geometry import HardpointSet
from ..geometry.bushings import RATES
from ..kinematics.model import KinematicModel, model_for
from .paths import paths
from .inputs import InputSet
from .targets import Target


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
        hp = layout.hardpoints(self.hardpoints, dict(zip(
            layout.names, (values[p] for p in self.param_paths(state)))))
        if not hp.bushings:
            return hp
        bushings = {j: b.model_copy(update={r: values[paths.axle(self.name).bushings[j][r]]
                                            for r in RATES})
                    for j, b in hp.bushings.items()}
        return hp.replace(bushings=bushings)


@dataclass
class Problem:
    inputs: InputSet
    axles: dict[str, AxleModel]
    states: tuple[str, ...]                # load states; the first is the design state
    variables: list[DesignVariable]
    targets: list[Target]
    max_iterations: int = 300
    tolerance: float = 1e-9
    multi_start: int = 1
    seed: int = 0
    #: non-numeric study settings the quantity sets read, by family (e.g. "adjuster":
    #: the screw type and the corner that loads it)
    settings: dict = field(default_factory=dict)
    derived: tuple[Derived, ...] = ()
    #: bounds on analysis outputs (a simulation's result, no NLP expression): judged on
    #: the verification alone, never rows of the NLP
    checks: list[Target] = field(default_factory=list)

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
