"""The whole study file (docs/reference/study-file.md): its root table and ``[[choose]]``.

Unknown keys are refused with a "did you mean" hint, strings are never read as numbers
and physical values outside their plausible range are refused (:mod:`suspopt.validation`).
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import Field, field_validator, model_validator

from ...optimise.paths import paths
from ...validation import ABSENT, MAX_LABEL, InputMeta, Strict
from .adjuster import Adjuster
from .axle import AxleData, Strut
from .brakes import Brakes, Braking
from .handling import Handling
from .ride import Ride
from .sweep import Sweep
from .targets import Packaging, SolverOptions, Target, Variable
from .types import IMPLICIT_STATE, MAX_ALTERNATIVES, STATE_NAME
from .vehicle import LoadCase, LoadState, VehicleData


class StudyInfo(Strict):
    """``[study]``"""

    name: str = Field(min_length=1, max_length=100, pattern=r"^[A-Za-z0-9][A-Za-z0-9_.\-]*$",
                      description="output folder name: reports/<name>/")
    description: str = ""
    mode: Literal["optimise", "analyse"] = Field(
        "optimise", description="optimise the variables, or evaluate and verify as given")


class Choice(Strict):
    """``[[choose]]``: a study-file key that takes each of several values in turn (a
    catalogue motor, a number of thread starts): one solve each, the best verified
    design is kept and the others are tabulated in results.json."""

    key: str = Field(max_length=MAX_LABEL,
                     pattern=r"^[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z_][A-Za-z0-9_]*)+$",
                     description="dotted key of a table value, e.g. adjuster.motor")
    values: list[str | int | float] = Field(min_length=1, max_length=100)

    @model_validator(mode="after")
    def _input(self):
        k = self.key
        if k.split(".")[0] in ("study", "choose", "sweep") or k.endswith("hardpoints"):
            raise ValueError(f"{k!r}: only input values can be chosen")
        return self


class Choices(Strict):
    """The ``[[choose]]`` list alone (read before the alternatives it makes)."""

    choose: list[Choice]

    @model_validator(mode="after")
    def _unique(self):
        keys = [c.key for c in self.choose]
        if len(set(keys)) != len(keys):
            raise ValueError(f"choose keys must be unique (got {keys})")
        return self

    @field_validator("choose")
    @classmethod
    def _count(cls, v):
        n = math.prod(len(c.values) for c in v)
        if n > MAX_ALTERNATIVES:            # each one is validated and solved
            raise ValueError(f"the values make {n} alternatives (one solve each), more "
                             f"than {MAX_ALTERNATIVES}")
        return v


class StudyFile(Strict):
    """The whole study file."""

    study: StudyInfo
    vehicle: VehicleData = VehicleData()
    load_states: dict[str, LoadState] = Field(default_factory=dict)
    axle: dict[Literal["front", "rear"], AxleData] = Field(default_factory=dict)
    brakes: Brakes = Brakes()
    braking: Braking | None = None
    ride: Ride | None = None
    handling: Handling | None = None
    load_cases: list[LoadCase] = Field(default_factory=list)
    strut: Strut | None = None
    sweep: Sweep | None = None
    variables: list[Variable] = Field(default_factory=list)
    targets: list[Target] = Field(default_factory=list)
    packaging: list[Packaging] = Field(default_factory=list)
    adjuster: Adjuster | None = None
    choose: list[Choice] = Field(default_factory=list)
    solver: SolverOptions = SolverOptions()

    @model_validator(mode="after")
    def _some_axle(self):
        # a height-adjuster study with its load given needs no corner
        if not self.axle and (self.adjuster is None or self.adjuster.load_N is None):
            raise ValueError("needs at least one [axle.front] or [axle.rear] (or an "
                             "[adjuster] with load_N)")
        if self.adjuster is not None and self.adjuster.axle is not None:
            if self.adjuster.axle not in self.axle:
                raise ValueError(f"adjuster.axle: the study has no [axle."
                                 f"{self.adjuster.axle}]")
            if not self.load_states:
                raise ValueError("adjuster.axle: the corner load needs [load_states]")
            if self.axle[self.adjuster.axle].unsprung_mass_kg is None:
                raise ValueError(f"adjuster.axle: the corner load needs axle."
                                 f"{self.adjuster.axle}.unsprung_mass_kg")
        return self

    @InputMeta("mm", "CG height (from [vehicle] or the hardpoint files)",
               corner="vehicle.cg_height_mm",
               name=paths.load_state(IMPLICIT_STATE).cg_height_mm)
    def _implicit_cg(self, ctx):
        """A study without load states is evaluated in one, its CG height the
        vehicle's."""
        return ABSENT if self.load_states else self.vehicle.cg_height_mm

    @model_validator(mode="after")
    def _state_names(self):
        for name in self.load_states:   # a quantity names one as <quantity>@<state>
            if not STATE_NAME.fullmatch(name):
                raise ValueError(f"load state name {name!r} must be 1 to 100 letters, "
                                 "digits, '_' or '-'")
        return self

    @model_validator(mode="after")
    def _choices(self):
        return Choices._unique(self)

    @model_validator(mode="after")
    def _unique_cases(self):
        names = [c.name for c in self.load_cases]
        if len(set(names)) != len(names):
            raise ValueError(f"load case names must be unique (got {names})")
        return self

    @model_validator(mode="after")
    def _one_cg(self):
        if self.load_states and self.vehicle.cg_height_mm is not None:
            raise ValueError("vehicle.cg_height_mm: with [load_states], each load state "
                             "gives its own cg_height_mm")
        return self


#: tables whose keys arrive with later issues: refused by name
NOT_YET: dict[str, str] = {}
#: tables read and checked now whose models arrive later: what uses them
READ_ONLY: dict[str, str] = {}
