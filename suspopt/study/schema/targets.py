"""``[[variables]]``, ``[[targets]]``, ``[[packaging]]`` and ``[solver]``: what may move,
what must come out and how it is solved."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, field_validator, model_validator

from ...validation import MAX_LABEL, Label, Strict
from .types import MAX_TRAVEL_MM, Pair, Triple


class Variable(Strict):
    """``[[variables]]``: a study input that the optimiser may move."""

    path: Label = Field(description="dotted input path, e.g. axle.front.hardpoints."
                        "uca_front.z (ISO 8855 mm whatever the file's frame)")
    range: Pair | None = Field(
        None, description="[below, above] the study's value, in the input's unit")
    lower: float | None = Field(None, description="absolute lower bound")
    upper: float | None = Field(None, description="absolute upper bound")
    tie: list[Label] = Field(default_factory=list, max_length=1000,
                           description="paths that move by the same amount")

    @model_validator(mode="after")
    def _bounds(self):
        if self.range is not None and (self.lower is not None or self.upper is not None):
            raise ValueError("give range or lower/upper, not both")
        if self.range is None and (self.lower is None or self.upper is None):
            raise ValueError("needs range = [below, above], or both lower and upper")
        if self.range is not None and not self.range[0] <= 0 <= self.range[1]:
            raise ValueError(f"range {list(self.range)} must contain 0 (it is relative to "
                             "the study's value): write [-a, b]")
        if self.lower is not None and self.upper is not None and self.lower > self.upper:
            raise ValueError(f"lower {self.lower:g} is above upper {self.upper:g}")
        return self


class Target(Strict):
    """``[[targets]]``: a quantity's goal: equal (with tolerance), min/max, minimise or
    maximise (a weight), or a curve over travel (least squares)."""

    quantity: Label = Field(description="quantity name, e.g. front.camber_gain_deg_per_mm "
                            "(@<load state> for a state other than the design one)")
    name: Label | None = Field(None, description="label (default: the "
                               f"quantity name); one printable line, at most {MAX_LABEL} "
                               "characters, unique among the targets")
    equal: float | None = None
    tolerance: float | None = Field(None, gt=0, description="for equal and curve targets")
    min: float | None = None
    max: float | None = None
    minimise: float | None = Field(None, ge=1e-6, le=1e6, description="weight (relative "
                                   "to the other targets': 1e-6 to 1e6)")
    maximise: float | None = Field(None, ge=1e-6, le=1e6, description="weight, as minimise")
    curve: str | None = Field(None, description="CSV with travel_mm and the quantity's "
                                                "column, relative to the study")
    over_travel_mm: Pair | None = Field(
        None, description="must hold over this wheel travel (default: design position)")
    stations: int | None = Field(None, ge=2, le=200,
                                 description="NLP travel stations over over_travel_mm")
    margin: float | None = Field(None, gt=0, description="the optimiser keeps this far "
                                 "inside min/max (or the tolerance), in the quantity's "
                                 "unit, so that a verification by a fuller model than the "
                                 "NLP's can confirm the target (default: 1e-3 of the "
                                 "tolerance, or of the unit's nominal size inside min/max)")

    @field_validator("quantity")
    @classmethod
    def _state(cls, v):
        base, at, state = v.partition("@")
        if at and not state:
            raise ValueError(f"{v!r} ends in a bare '@': write {base}@<load state>, or "
                             f"{base} for the design state")
        return v

    @model_validator(mode="after")
    def _kind(self):
        kinds = [k for k in ("equal", "minimise", "maximise", "curve")
                 if getattr(self, k) is not None]
        if self.min is not None or self.max is not None:
            kinds.append("bounds")
        if len(kinds) != 1:
            raise ValueError("give exactly one of equal, min/max, minimise, maximise, curve"
                             + (f" (got {', '.join(kinds)})" if kinds else ""))
        if self.min is not None and self.max is not None and self.min > self.max:
            raise ValueError(f"min {self.min:g} is above max {self.max:g}")
        if self.equal is not None and self.tolerance is None:
            raise ValueError("an equal target needs a tolerance")
        if self.over_travel_mm is not None:
            a, b = self.over_travel_mm
            if not a < b:
                raise ValueError(f"over_travel_mm {[a, b]} must run from low to high")
            if max(abs(a), abs(b)) > MAX_TRAVEL_MM:
                raise ValueError(f"over_travel_mm {[a, b]} is beyond ±500 mm of wheel "
                                 "travel (metres?)")
        if self.margin is not None:
            if self.kind not in ("bounds", "equal"):
                raise ValueError("margin applies to min/max and equal targets")
            if self.kind == "equal" and self.margin >= self.tolerance:
                raise ValueError(f"margin {self.margin:g} leaves nothing of tolerance "
                                 f"{self.tolerance:g}")
            if self.min is not None and self.max is not None and \
                    self.min + 2 * self.margin > self.max:
                raise ValueError(f"margin {self.margin:g} closes the band [{self.min:g}, "
                                 f"{self.max:g}]")
        if self.stations is not None and self.over_travel_mm is None and self.curve is None:
            raise ValueError("stations needs over_travel_mm")
        return self

    @property
    def kind(self) -> str:
        for k in ("equal", "minimise", "maximise", "curve"):
            if getattr(self, k) is not None:
                return k
        return "bounds"


class SolverOptions(Strict):
    """``[solver]``"""

    method: Literal["auto", "ipopt", "convex"] = Field(
        "auto", description="auto: the convex rate layer (cvxpy) when only spring rates "
        "and bars are free and every target is a rate target, else IPOPT warm-started "
        "from it; ipopt; convex (refused when the study is not a rate problem)")
    max_iterations: int = Field(300, ge=1, le=100000)
    tolerance: float = Field(1e-9, gt=0, le=1e-2, description="IPOPT tol")
    multi_start: int = Field(1, ge=1, le=100, description="IPOPT runs from scattered "
                                                          "starts; the best is kept")
    seed: int = Field(0, ge=0, description="for the multi-start scatter")
    station_spacing_mm: float = Field(5.0, gt=0, le=100, description="default NLP station "
                                      "spacing over a target's travel")
    verify_spacing_mm: float = Field(1.0, gt=0, le=20, description="verification station "
                                     "spacing over a target's travel")


class Packaging(Strict):
    """``[[packaging]]``: a box (ISO 8855 mm, absolute) that a point must stay inside."""

    point: Label = Field(description="axle.<axle>.hardpoints.<point>")
    lower: Triple
    upper: Triple

    @model_validator(mode="after")
    def _box(self):
        for a, lo, hi in zip("xyz", self.lower, self.upper):
            if lo > hi:
                raise ValueError(f"lower {a} {lo:g} is above upper {a} {hi:g}")
        return self
