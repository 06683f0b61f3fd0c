"""``[sweep]``: what ``suspopt sweep`` varies and keeps."""

from __future__ import annotations

import math
from typing import Literal

from pydantic import Field, model_validator

from ...validation import Strict
from .types import Pair


class SweepParameter(Strict):
    """``[[sweep.parameters]]``: one swept study input (or a target's goal)."""

    path: str = Field(description="a study input path (`suspopt check --inputs`), or a "
                                  "target's goal: targets.<name>.<equal|min|max>")
    values: list[float] | None = Field(None, min_length=1, max_length=1000000,
                                       description="the values (grid, list)")
    range: Pair | None = Field(None, description="[a, b] in the input's unit (grid: with "
                                                 "steps; lhs: the sampled interval)")
    steps: int | None = Field(None, ge=2, le=100000, description="grid points over range")

    @model_validator(mode="after")
    def _given(self):
        if (self.values is None) == (self.range is None):
            raise ValueError("give values = [...] or range = [a, b] with steps")
        if self.range is not None and not self.range[0] <= self.range[1]:
            raise ValueError(f"range {list(self.range)} must be [low, high]")
        if any(not math.isfinite(v) for v in (self.values or []) + (self.range or [])):
            raise ValueError("values must be finite")
        return self


class Sweep(Strict):
    """``[sweep]``: what ``suspopt sweep`` varies, how, and what it keeps."""

    mode: Literal["analyse", "optimise"] = Field(
        "analyse", description="evaluate every quantity at each point, or one IPOPT solve "
                               "per point (warm-started from its neighbour)")
    method: Literal["grid", "lhs", "list"] = Field(
        "grid", description="full factorial, Latin hypercube (samples, seed) or the "
                            "parameters' values side by side")
    samples: int | None = Field(None, ge=1, le=1000000, description="lhs: number of points")
    seed: int = Field(0, ge=0, description="lhs: the sampler's seed")
    parameters: list[SweepParameter] = Field(default_factory=list)
    quantities: list[str] | None = Field(
        None, description="the quantity columns (default: every quantity the study "
                          "evaluates at design, as results.json)")
    travel_mm: Pair | None = Field(None, description="analyse: also solve each point's "
                                   "kinematics over this wheel travel (the curves)")
    stations: int = Field(11, ge=2, le=1001, description="travel stations over travel_mm")
    curves: list[str] | None = Field(
        None, description="metrics kept at every travel station (default camber_deg, "
                          "toe_deg, rc_height_mm of each axle)")
    pareto: list[str] | None = Field(None, min_length=2, max_length=2,
                                     description="two quantities (both minimised; prefix "
                                                 "with - to maximise) for the Pareto plot")
    batch: int | None = Field(None, ge=1, le=100000, description="points per task "
                              "(default: about four tasks per worker, at most 2000)")

    @model_validator(mode="after")
    def _method(self):
        if self.method == "lhs":
            if self.samples is None:
                raise ValueError("method = \"lhs\" needs samples")
            if any(p.range is None for p in self.parameters):
                raise ValueError("method = \"lhs\" samples each parameter's range = [a, b]")
        if self.method == "grid" and any(p.range is not None and p.steps is None
                                         for p in self.parameters):
            raise ValueError("a grid parameter with range needs steps")
        if self.method == "list":
            n = {len(p.values) if p.values is not None else None for p in self.parameters}
            if None in n or len(n) > 1:
                raise ValueError("method = \"list\": every parameter gives values, all of "
                                 "one length")
        return self
