"""``[adjuster]``: the electromechanical ride-height adjuster (seed 000)."""

from __future__ import annotations

import difflib
import math
from typing import Annotated, Literal

from pydantic import Field, ValidationError, field_validator, model_validator

from ...dynamics.motor import CATALOGUE
from ...validation import InputMeta, Strict, validation_error
from .axle import DIAMETER


class Screw(Strict):
    """``[adjuster.screw]``: the power screw that raises the spring seat (it turns about
    the damper tube: a hollow screw whose bore must clear the tube)."""

    type: Literal["trapezoidal", "ball"] = Field(
        "trapezoidal", description="ISO metric trapezoidal (30° thread) or ball screw")
    diameter_mm: Annotated[float, InputMeta(
        "mm", "screw nominal diameter", plausible=DIAMETER)] = \
        Field(gt=0, le=400, description="nominal diameter (trapezoidal) "
                               "or ball-circle diameter (ball), mm")
    pitch_mm: Annotated[float, InputMeta(
        "mm", "screw pitch")] = Field(gt=0, le=60, description="thread pitch, mm")
    starts: Annotated[int, InputMeta(
        "-", "thread starts (an integer)", integer="the number of thread starts")] = \
        Field(1, ge=1, le=8, description="thread starts: lead = starts x pitch")
    friction: float | None = Field(None, gt=0, lt=1, description="thread friction "
                                   "coefficient (default 0.10 trapezoidal, 0.005 ball)")
    wall_mm: Annotated[float, InputMeta(
        "mm", "screw wall under the thread root")] = \
        Field(0.0, ge=0, le=50, description="wall under the thread root: the "
                           "bore is the minor diameter less twice the wall, mm")
    ball_diameter_mm: float | None = Field(None, gt=0, le=40, description="ball screws: "
                                           "ball diameter, mm (default 0.6 x pitch)")
    collar_friction: Annotated[float, InputMeta(
        "-", "thrust collar friction")] = \
        Field(0.0, ge=0, lt=1, description="thrust collar/bearing "
                                   "friction coefficient")
    collar_diameter_mm: Annotated[float, InputMeta(
        "mm", "thrust collar diameter")] = \
        Field(0.0, ge=0, le=500, description="thrust collar mean "
                                      "diameter, mm")
    inertia_kg_cm2: Annotated[float, InputMeta(
        "kg cm2", "screw-side inertia")] = \
        Field(0.0, ge=0, le=1000, description="screw and driven pulley "
                                  "inertia about the screw axis, kg cm2")

    @model_validator(mode="after")
    def _thread(self):
        if self.pitch_mm * self.starts >= math.pi * self.diameter_mm:
            raise ValueError(f"a lead of {self.pitch_mm * self.starts:g} mm on a "
                             f"{self.diameter_mm:g} mm screw is a lead angle above 45°")
        if self.pitch_mm >= 0.5 * self.diameter_mm:
            raise ValueError(f"pitch_mm {self.pitch_mm:g} is not below half the diameter "
                             f"{self.diameter_mm:g} mm")
        if self.type == "trapezoidal" and self.ball_diameter_mm is not None:
            raise ValueError("ball_diameter_mm is for ball screws")
        return self

    @InputMeta("-", "thread friction coefficient", name="friction")
    def _friction(self, ctx):
        return self.mu

    @InputMeta("mm", "ball diameter (ball screws)", name="ball_diameter_mm")
    def _ball_diameter(self, ctx):
        return self.ball_mm

    @property
    def mu(self) -> float:
        return self.friction if self.friction is not None else \
            (0.10 if self.type == "trapezoidal" else 0.005)

    @property
    def ball_mm(self) -> float:
        if self.type != "ball":
            return 0.0
        return self.ball_diameter_mm if self.ball_diameter_mm is not None else \
            0.6 * self.pitch_mm


class MotorConstants(Strict):
    """``[adjuster.motor]`` given by its constants instead of a catalogue name."""

    k_t_N_m_per_A: Annotated[float, InputMeta(
        "N m/A", "motor: {description}")] = Field(gt=0, le=10, description="torque constant, N m/A")
    k_e_V_s_per_rad: Annotated[float, InputMeta(
        "V s/rad", "motor: {description}")] = \
        Field(gt=0, le=10, description="back-emf constant, V s/rad")
    resistance_ohm: Annotated[float, InputMeta(
        "ohm", "motor: {description}")] = \
        Field(gt=0, le=100, description="terminal resistance, ohm")
    inductance_mH: Annotated[float, InputMeta(
        "mH", "motor: {description}")] = Field(gt=0, le=1000, description="armature inductance, mH")
    inertia_kg_cm2: Annotated[float, InputMeta(
        "kg cm2", "motor: {description}")] = \
        Field(gt=0, le=1000, description="rotor inertia, kg cm2")
    no_load_current_A: Annotated[float, InputMeta(
        "A", "motor: {description}")] = Field(0.0, ge=0, le=100, description="no-load current "
                                     "(its friction torque k_t I0), A")
    rated_current_A: Annotated[float, InputMeta(
        "A", "motor: {description}")] = Field(gt=0, le=1000, description="continuous current, A")
    rated_power_W: Annotated[float, InputMeta(
        "W", "motor: {description}")] = \
        Field(gt=0, le=100000, description="rated mechanical power, W")


class AdjusterLimits(Strict):
    """``[adjuster.limits]``: seed 000's constraints, each one target on an
    ``adjuster.*`` quantity (``[[targets]]`` can add more)."""

    lift_time_s: float | None = Field(None, gt=0, le=1000, description="t_max for the lift")
    mean_power_W: float | None = Field(None, gt=0, le=100000, description="P_max, mean "
                                       "electrical power over the lift")
    peak_current_A: float | None = Field(None, gt=0, le=10000, description="start-up peak")
    mean_current_A: float | None = Field(None, gt=0, le=10000, description="mean over "
                                         "the lift")
    reduction: float | None = Field(None, gt=0, le=10000, description="i_th, the largest "
                                    "reduction ratio")
    rated_current_ratio: float | None = Field(None, gt=0, le=100, description="running "
                                              "current / the motor's rated current, at most")
    irreversible: bool = Field(True, description="self-locking: friction angle - lead "
                               "angle >= self_locking_margin_deg (the exact condition)")
    self_locking_margin_deg: float = Field(0.0, ge=0, le=30)
    efficiency_below_half: bool = Field(True, description="seed 000's proxy: raising "
                                        "efficiency < 50 %")
    bore_clearance_mm: float = Field(0.0, ge=0, le=100, description="screw bore minus "
                                     "damper tube diameter, at least (needs "
                                     "damper_tube_diameter_mm)")
    margin_pct: float = Field(0.0, ge=0, lt=50, description="the NLP keeps the lift "
                              "limits (lift time, power, currents) this many % inside: its "
                              "condensed model holds the start load over the lift, the "
                              "verification (judged against the limits themselves) does not")


class Adjuster(Strict):
    """``[adjuster]``: the electromechanical ride-height adjuster (seed 000): a DC motor,
    a belt/gear reduction and a power screw under the spring seat."""

    axle: Literal["front", "rear"] | None = Field(
        None, description="the corner whose spring the screw carries: the load is its "
        "sprung corner weight / spring motion ratio at the load state")
    load_N: Annotated[float | None, InputMeta(
        "N", "screw axial load (NaN: from the corner)")] = \
        Field(None, gt=0, le=100000, description="or the screw's axial "
                                 "load given, N")
    lift_mm: Annotated[float, InputMeta(
        "mm", "seat lift")] = Field(50.0, gt=0, le=500, description="seat lift, mm")
    supply_voltage_V: Annotated[float, InputMeta(
        "V", "supply voltage")] = Field(12.0, gt=0, le=1000, description="supply voltage, V")
    damper_tube_diameter_mm: Annotated[float | None, InputMeta(
        "mm", "damper tube outer diameter")] = Field(None, gt=0, le=300, description="damper "
                                                  "tube outer diameter, mm")
    reduction: Annotated[float, InputMeta(
        "-", "reduction ratio, motor to screw")] = \
        Field(gt=0, le=10000, description="motor turns per screw turn")
    reduction_efficiency: Annotated[float, InputMeta(
        "-", "belt and gear train efficiency")] = \
        Field(0.9, gt=0, le=1, description="belt and gear train")
    current_limit_A: Annotated[float | None, InputMeta(
        "A", "supply/driver current limit (NaN: none)")] = \
        Field(None, gt=0, le=10000, description="the supply's "
                                          "or driver's current limit, A (the verification's "
                                          "lift clips the motor current to it; the NLP's "
                                          "closed form does not)")
    motor: str | MotorConstants = Field(description="a catalogue name (suspopt.dynamics."
                                        "motor.CATALOGUE) or the constants")
    screw: Screw
    limits: AdjusterLimits = AdjusterLimits()

    @model_validator(mode="after")
    def _given(self):
        if (self.axle is None) == (self.load_N is None):
            raise ValueError("give axle (the load from its corner) or load_N, not both")
        return self

    @field_validator("motor", mode="before")
    @classmethod
    def _constants(cls, v):
        """A table is the motor's constants: its own errors, located inside it."""
        if isinstance(v, dict):
            try:
                return MotorConstants(**v)
            except ValidationError as err:
                e = validation_error(err, MotorConstants, "", None)
                raise ValueError(f"{e.key}: {e.reason}") from None
        if not isinstance(v, str):
            raise ValueError("expected a catalogue motor name or a table of its constants")
        return v

    @field_validator("motor")
    @classmethod
    def _catalogued(cls, v):
        if isinstance(v, str) and v not in CATALOGUE:
            close = difflib.get_close_matches(v, CATALOGUE, n=1)
            hint = f"did you mean {close[0]!r}?" if close else \
                f"catalogue: {', '.join(CATALOGUE)}"
            raise ValueError(f"unknown motor {v!r} ({hint})")
        return v

    @InputMeta("s", "specified actuation time, [adjuster.limits] lift_time_s (seed 000's t)")
    def actuation_time_s(self, ctx):
        return self.limits.lift_time_s

    @InputMeta(name="motor")
    def _motor(self, ctx):
        """The motor's constants (from the catalogue when it is named)."""
        return self.motor_constants

    @property
    def motor_constants(self) -> MotorConstants:
        if not isinstance(self.motor, str):
            return self.motor
        m = CATALOGUE[self.motor]
        return MotorConstants(**{k: getattr(m, k) for k in MotorConstants.model_fields})
