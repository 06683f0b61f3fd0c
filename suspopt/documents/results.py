"""``results.json`` (its fields: docs/getting-started.md): written by ``suspopt run`` through
these models and read back by the report through them. A run's variables and targets
*are* these records (``result.targets[name].verified``), so the study and the report
share one definition of each."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Literal, Optional, Union

from pydantic import Field, model_validator

from ..optimise.targets import KINDS
from .base import Document, Num, parse, read_json

RESULTS = "results.json"


class Variable(Document):
    name: str
    baseline: float
    optimised: float
    lower: float
    upper: float
    unit: str
    active: bool = False                 # at (within 1e-6 of its width) one of its bounds

    @classmethod
    def of(cls, name: str, baseline, optimised, lower, upper, unit: str) -> "Variable":
        tol = 1e-6 * max(upper - lower, 1e-9)
        return cls(name=name, baseline=baseline, optimised=optimised, lower=lower,
                   upper=upper, unit=unit,
                   active=bool(optimised <= lower + tol or optimised >= upper - tol))


class Limit(Document):
    """What holds a missed soft target: an active bound and its share (nlp.limited_by)."""
    name: str
    kind: str
    bound: str
    share: float


class Target(Document):
    name: str
    quantity: str
    kind: Literal[tuple(KINDS)]
    goal: Union[float, list[Num], str, None] = None
    tolerance: Num = None
    predicted: Num = None
    verified: Num = None
    unit: str
    passed: bool = Field(alias="pass")
    agrees: Optional[bool] = None         # null: not independently verified
    #: "independent", "not independently verified" or "checked by the simulation" (a
    #: bound on an analysis output, which no NLP value predicts)
    verification: Optional[str] = None
    over_travel_mm: Optional[list[float]] = None
    verified_range: Optional[list[Num]] = None
    message: Optional[str] = ""
    #: a missed soft target: what holds it (written only then)
    limited_by: Optional[list[Limit]] = Field(None, exclude_if=lambda v: v is None)

    @model_validator(mode="after")
    def check_shape(self):
        problem = KINDS[self.kind].record_problem(self.goal, self.tolerance)
        if problem:
            raise ValueError(problem)
        if self.over_travel_mm is not None and len(self.over_travel_mm) != 2:
            raise ValueError("over_travel_mm is [from, to]")
        return self


class Iteration(Document):
    iteration: int
    objective: Num = None
    inf_pr: Num = None
    inf_du: Num = None


class Solver(Document):
    iterations: Optional[int] = None
    time_s: Num = None
    message: str = ""
    starts: Optional[int] = 1
    objective: Num = None
    kkt: dict[str, Union[str, float, None]] = {}
    history: Optional[list[Iteration]] = None


class OptionTarget(Document):
    predicted: Num = None
    verified: Num = None
    passed: bool = Field(alias="pass")


class Option(Document):
    """One alternative of a ``[[choose]]`` study, solved and verified."""
    values: dict[str, Union[str, bool, int, float, None]]
    status: str
    ok: Optional[bool] = None
    objective: Num = None
    iterations: Optional[int] = None
    message: str = ""
    variables: dict[str, Num] = {}
    targets: dict[str, OptionTarget]


class Choices(Document):
    keys: list[str]
    chosen: int
    rule: str
    options: list[Option]


class MemberLoad(Document):
    """One row of the member-load table (:mod:`suspopt.dynamics.member_loads`: the
    force the member exerts on the part ``on`` at the point ``at``, ISO 8855 body axes,
    at the design position; links: tension +, the spring: compression +)."""
    axle: str
    case: str
    wheel: Literal["inner", "outer", "-"]
    member: str
    kind: Literal["link", "joint", "bushing", "spring", "beam"]
    at: str
    on: Literal["body", "knuckle"]
    Fx: Num = None
    Fy: Num = None
    Fz: Num = None
    F: Num = None
    axial_N: Num = None
    radial_N: Num = None
    Mx: Num = None                        # N m
    My: Num = None
    Mz: Num = None
    deflection_mm: Num = None
    deflection_axial_mm: Num = None
    deflection_radial_mm: Num = None


class Results(Document):
    study: str
    description: Optional[str] = ""
    mode: Optional[str] = None
    status: str
    variables: list[Variable]
    targets: list[Target]
    soft_targets_missed: Optional[list[str]] = None
    solver: Solver
    conflicts: Optional[list[str]] = None
    warnings: list[str] = []
    quantities: dict[str, Num] = {}       # by the verification models
    predicted_quantities: dict[str, Num] = {}   # by the condensed formulas
    inputs: dict[str, Num] = {}
    hardpoint_files: dict[str, str] = {}
    choices: Optional[Choices] = Field(None, exclude_if=lambda v: v is None)
    #: every axle's member loads per load case (a study with [[load_cases]])
    member_loads: Optional[list[MemberLoad]] = Field(None, exclude_if=lambda v: v is None)
    suspopt_version: str = ""
    study_sha256: str = ""

    def text(self) -> str:
        """The file's text (indented: read by people too)."""
        return json.dumps(self.dump(), indent=2, allow_nan=False) + "\n"

    @classmethod
    def read(cls, folder) -> "Results":
        path = Path(folder) / RESULTS
        return parse(cls, read_json(path), path)


__all__ = ["RESULTS", "Results", "Target", "Variable", "Limit", "Solver", "Iteration",
           "Choices", "Option", "OptionTarget", "MemberLoad"]
