"""The study file (DESIGN.md, "Study files"): one pydantic model per table.

Unknown keys are refused with a "did you mean" hint, strings are never read as numbers
and physical values outside their plausible range are refused (:mod:`suspopt.validation`).
Tables whose models have not arrived yet (``[ride]``, ``[sweep]`` ...) are
refused by name rather than silently ignored.
"""

from __future__ import annotations

import difflib
import math
import re
from typing import Annotated, Literal

from pydantic import Field, ValidationError, field_validator, model_validator

from ..dynamics.motor import CATALOGUE
from ..validation import MAX_LABEL, Label, Strict, validation_error

MAX_ALTERNATIVES = 1000         # [[choose]]: the product of the values' counts
MAX_TRAVEL_MM = 500.0            # the widest wheel travel a target may ask for, ±mm

#: a load state's name (quantities name it after an @)
STATE_NAME = re.compile(r"[A-Za-z0-9_\-]{1,100}")

Pair = Annotated[list[float], Field(min_length=2, max_length=2)]
Triple = Annotated[list[float], Field(min_length=3, max_length=3)]


class StudyInfo(Strict):
    """``[study]``"""

    name: str = Field(min_length=1, max_length=100, pattern=r"^[A-Za-z0-9][A-Za-z0-9_.\-]*$",
                      description="output folder name: reports/<name>/")
    description: str = ""
    mode: Literal["optimise", "analyse"] = Field(
        "optimise", description="optimise the variables, or evaluate and verify as given")


class VehicleData(Strict):
    """``[vehicle]``: overrides the hardpoint files' ``[vehicle]`` values."""

    wheelbase_mm: float | None = Field(None, description="wheelbase, mm")
    c_factor_mm_per_rev: float | None = Field(
        None, description="rack travel per steering-wheel turn, mm/rev")
    drive_front_share: float | None = Field(None, ge=0, le=1, description="share of the "
                                            "drive force on the front axle")
    overall_length_mm: float | None = Field(None, description="overall length, mm (empirical "
                                    "pitch and yaw inertias, seed 001 Eqs. 25-26)")
    roof_height_mm: float | None = Field(None, description="roof height, mm (empirical roll "
                                    "inertia, seed 001 Eq. 24)")


class LoadState(Strict):
    """``[load_states.<name>]``: the first one is the design state."""

    mass_kg: float = Field(description="whole vehicle, unsprung included, kg")
    front_fraction: float = Field(0.5, gt=0, lt=1,
                                  description="static share of the weight on the front axle")
    cg_height_mm: float = Field(description="CG height above the ground, mm")
    roll_inertia_kg_m2: float | None = Field(None, gt=0, description="about the CG "
                                             "(default: seed 001 Eq. 24 from [vehicle] "
                                             "roof_height_mm)")
    pitch_inertia_kg_m2: float | None = Field(None, gt=0, description="about the CG "
                                              "(default: seed 001 Eq. 25 from [vehicle] "
                                              "overall_length_mm; the stop simulation "
                                              "without it: 1.36 wheelbases, the seed's "
                                              "3.2 m / 2.35 m)")


class Bar(Strict):
    """``[axle.<axle>.bar]``: an anti-roll bar by its geometry (instead of
    ``arb_N_m_per_deg``): roll stiffness k_bar·(IR·t/lever)² at the axle."""

    torsional_rate_N_m_per_rad: float | None = Field(None, gt=0, description="bar twist "
                                                     "rate; or give diameter_mm and "
                                                     "active_length_mm")
    diameter_mm: float | None = Field(None, description="solid round bar")
    active_length_mm: float | None = Field(None, description="twisted length between "
                                           "the levers")
    shear_modulus_MPa: float = Field(79300.0, gt=1000, le=500000, description="steel "
                                     "79300")
    lever_mm: float = Field(description="lever arm length")
    installation_ratio: float = Field(1.0, gt=0, le=3, description="bar-end travel / "
                                      "wheel travel")

    @model_validator(mode="after")
    def _rate(self):
        geometric = self.diameter_mm is not None or self.active_length_mm is not None
        if (self.torsional_rate_N_m_per_rad is None) == (not geometric) or \
                (geometric and (self.diameter_mm is None or self.active_length_mm is None)):
            raise ValueError("give torsional_rate_N_m_per_rad, or diameter_mm and "
                             "active_length_mm")
        return self


class His(Strict):
    """``[axle.<axle>.his]``: a hydraulic interconnection across the axle (seed 002):
    cross-connected double-acting cylinders, one gas accumulator per line."""

    piston_radius_mm: float
    rod_radius_mm: float
    accumulator_volume_l: float = Field(description="total, per line")
    precharge_bar: float = Field(description="gauge, fluid chamber empty")
    liquid_volume_l: float = Field(ge=0, description="liquid in the accumulator at the "
                                   "static state")
    polytropic_index: float = Field(1.4, ge=1.0, le=1.67)
    motion_ratio: float | None = Field(None, gt=0, le=3, description="cylinder stroke / "
                                       "wheel travel (default: the damper's)")

    @model_validator(mode="after")
    def _sizes(self):
        if self.rod_radius_mm >= self.piston_radius_mm:
            raise ValueError(f"rod_radius_mm {self.rod_radius_mm:g} must be below "
                             f"piston_radius_mm {self.piston_radius_mm:g}")
        if self.liquid_volume_l >= self.accumulator_volume_l:
            raise ValueError(f"liquid_volume_l {self.liquid_volume_l:g} leaves no gas in "
                             f"accumulator_volume_l {self.accumulator_volume_l:g}")
        return self


class AxleData(Strict):
    """``[axle.front]`` / ``[axle.rear]``: one corner's hardpoint file, the other is its
    mirror image; the rates here override the hardpoint file's."""

    hardpoints: str = Field(min_length=1, description="hardpoint TOML, relative to the study")
    unsprung_mass_kg: float | None = Field(None, description="per corner, kg")
    tyre_rate_N_per_mm: float | None = Field(None, description="tyre vertical rate, N/mm")
    spring_rate_N_per_mm: float | None = Field(None, description="coil spring rate, N/mm")
    damping_N_s_per_m: float | None = Field(None, description="per corner at the wheel, N s/m")
    arb_N_m_per_deg: float | None = Field(None, description="anti-roll bar, axle roll "
                                                            "stiffness, N m/deg")
    bar: Bar | None = Field(None, description="the bar by its geometry instead")
    his: His | None = Field(None, description="hydraulic interconnection")

    @model_validator(mode="after")
    def _one_bar(self):
        if self.bar is not None and self.arb_N_m_per_deg is not None:
            raise ValueError("give arb_N_m_per_deg or [bar], not both")
        return self


class Brakes(Strict):
    """``[brakes]``: the split and the hydraulics (seed 001 ch. 6: T = n·μ_b·p·A·r_e per
    wheel; master cylinder from pedal force and leverage; fluid volume)."""

    front_share: float | None = Field(None, ge=0, le=1, description="share of the total "
                                      "braking force on the front axle")
    time_constant_s: float = Field(0.0, ge=0, le=1, description="first-order lag of the "
                                   "line pressure at the callipers, s (seed 000 CarSim: 0.06)")
    front_torque_N_m_per_MPa: float | None = Field(
        None, gt=0, le=1e5, description="brake torque per line pressure, one front wheel "
        "(used when the calliper sizing is not given; seed 000 CarSim: 650)")
    rear_torque_N_m_per_MPa: float | None = Field(
        None, gt=0, le=1e5, description="the same, one rear wheel (seed 000 CarSim: 320)")
    pads_per_caliper: float = Field(2.0, ge=1, le=4, description="pads clamping the disc")
    pad_mu: float | None = Field(None, gt=0, le=1, description="pad-disc friction μ_b")
    front_piston_area_mm2: float | None = Field(None, gt=0, le=1e5,
                                                description="one front calliper piston, mm²")
    front_pistons: float = Field(1.0, ge=1, le=8, description="pistons pressing one pad "
                                 "per front calliper")
    rear_piston_area_mm2: float | None = Field(None, gt=0, le=1e5,
                                               description="one rear calliper piston, mm²")
    rear_pistons: float = Field(1.0, ge=1, le=8, description="pistons per rear calliper")
    front_effective_radius_mm: float | None = Field(None, gt=0, le=1000,
                                                    description="mean front disc radius, mm")
    rear_effective_radius_mm: float | None = Field(None, gt=0, le=1000,
                                                   description="mean rear disc radius, mm")
    pedal_force_N: float | None = Field(None, gt=0, le=5000, description="driver's pedal "
                                        "force at the design stop, N")
    pedal_ratio: float | None = Field(None, gt=0, le=20, description="pedal leverage")
    booster_gain: float = Field(1.0, ge=1, le=20, description="servo assistance (1 = none)")
    master_cylinder_bore_mm: float | None = Field(None, gt=0, le=100,
                                                  description="master-cylinder bore, mm")
    caliper_clearance_mm: float | None = Field(None, gt=0, le=10, description="piston "
                                               "travel to close the running clearance, mm")
    pedal_travel_mm: float | None = Field(None, gt=0, le=500, description="usable pedal "
                                          "travel, mm")


class Braking(Strict):
    """``[braking]``: the stop that the ``braking.*`` quantities describe, and what the
    stop simulation that verifies them needs beyond the study's other tables."""

    speed_kmh: float = Field(100.0, gt=0, le=400, description="initial speed, km/h")
    mu: float = Field(1.0, gt=0, le=2, description="tyre-road friction coefficient")
    mu_range: Pair | None = Field(None, description="front-locks-first is checked over it "
                                  "(default: [mu, mu])")
    reaction_time_s: float = Field(0.0, ge=0, le=5, description="driver reaction, s")
    build_up_time_s: float = Field(0.2, ge=0, le=5, description="linear ramp to full "
                                                                "deceleration, s")
    grade_pct: float = Field(0.0, ge=-30, le=30, description="road grade, %, + uphill")
    drag_area_m2: float = Field(0.0, ge=0, le=20, description="aerodynamic Cx·S, m² "
                                "(stop simulation)")
    air_density_kg_per_m3: float = Field(1.2, gt=0, le=2, description="air density")
    rolling_resistance: float = Field(0.0, ge=0, le=0.1, description="rolling resistance "
                                      "coefficient f (stop simulation)")
    abs: bool = Field(False, description="slip-threshold ABS in the stop simulation")
    wheel_inertia_kg_m2: float = Field(1.0, gt=0, le=50, description="wheel, tyre and "
                                       "brake rotating inertia per wheel (seed 000: 1)")
    rolling_radius_mm: float | None = Field(None, gt=100, le=800, description="default: "
                                            "the first axle's loaded radius")
    front_ride_rate_N_per_mm: float | None = Field(
        None, gt=0, le=2000, description="per wheel, tyre in series (default: the front "
        "axle's wheel rate from its kinematics in series with its tyre rate)")
    rear_ride_rate_N_per_mm: float | None = Field(None, gt=0, le=2000,
                                                  description="per wheel, as the front")
    front_damping_N_s_per_m: float | None = Field(
        None, gt=0, le=1e5, description="per wheel (default: axle.front.damping_N_s_per_m)")
    rear_damping_N_s_per_m: float | None = Field(None, gt=0, le=1e5,
                                                 description="per wheel, as the front")
    anti_dive_pct: float | None = Field(None, ge=-200, le=200, description="default: the "
                                        "front axle's kinematic anti_dive_pct (0 without)")
    anti_lift_pct: float | None = Field(None, ge=-200, le=200, description="rear, braking; "
                                        "default: the rear axle's anti_lift_pct (0 without)")
    tyre_B: float = Field(10.0, gt=0, le=50, description="Magic Formula stiffness factor")
    tyre_C: float = Field(1.9, gt=1, le=3, description="Magic Formula shape factor")
    tyre_E: float = Field(0.97, ge=-5, le=1, description="Magic Formula curvature factor")
    relaxation_length_mm: float = Field(300.0, gt=0, le=2000, description="tyre "
                                        "longitudinal relaxation length, mm")

    @model_validator(mode="after")
    def _range(self):
        if self.mu_range is not None and not 0 < self.mu_range[0] <= self.mu_range[1]:
            raise ValueError(f"mu_range {self.mu_range} must be [low, high], low > 0")
        if self.mu_range is not None and self.mu_range[1] > 2:
            raise ValueError(f"mu_range {self.mu_range} reaches above a friction of 2")
        return self


class LoadCase(Strict):
    """``[[load_cases]]``: a quasi-static state of the vehicle for the strut forces
    (``<axle>.strut_side_load_N``): accelerations in g, steady load transfer."""

    name: str = Field(min_length=1, max_length=100, pattern=r"^[A-Za-z0-9_\-]+$")
    ax_g: float = Field(0.0, ge=-3, le=3, description="longitudinal acceleration, g "
                        "(+ forward; braking is negative)")
    ay_g: float = Field(0.0, ge=-3, le=3, description="lateral acceleration, g (+ toward "
                        "+y: a left-hand turn)")
    vertical_factor: float = Field(1.0, ge=0, le=5, description="factor on every weight "
                                   "(1 at rest, above 1 over a bump)")


class Strut(Strict):
    """``[strut]``: the MacPherson strut of one axle: the spring axis (generated from an
    inclination and an offset, replacing the hardpoint file's spring seats), the rod
    guide and piston for the rod reactions and friction, and the coil/damper packaging.
    Its numbers are inputs ``axle.<axle>.strut.<key>``."""

    axle: Literal["front", "rear"] = Field("front", description="the MacPherson axle")
    spring_inclination_deg: float | None = Field(
        None, ge=-45, le=45, description="spring axis about the top mount in the strut's "
        "front view, deg: + swings the lower seat outboard (the axis leans inward at its "
        "top), - inboard; the seats are generated from it")
    spring_offset_mm: float | None = Field(
        None, ge=-150, le=150, description="spring upper seat from the top-mount pivot "
        "along the strut's outboard front-view normal, mm (with spring_inclination_deg)")
    guide_below_top_mm: float | None = Field(
        None, gt=0, le=1500, description="rod guide below the top-mount pivot along the "
        "strut axis at design, mm")
    guide_spacing_mm: float | None = Field(
        None, gt=0, le=1500, description="rod guide to piston at design, mm")
    friction_coefficient: float | None = Field(
        None, ge=0, le=1, description="sliding friction of the rod guide and the piston")
    spring_inner_diameter_mm: float | None = Field(
        None, gt=0, le=600, description="coil inner diameter, mm")
    damper_body_diameter_mm: float | None = Field(
        None, gt=0, le=300, description="damper tube outer diameter, mm")

    @model_validator(mode="after")
    def _consistent(self):
        if self.spring_offset_mm is not None and self.spring_inclination_deg is None:
            raise ValueError("spring_offset_mm needs spring_inclination_deg (the seats are "
                             "generated from both)")
        d, b = self.spring_inner_diameter_mm, self.damper_body_diameter_mm
        if d is not None and b is not None and d <= b:
            raise ValueError(f"spring_inner_diameter_mm {d:g} must exceed "
                             f"damper_body_diameter_mm {b:g} (the coil goes round the "
                             "damper)")
        return self


class RideSeat(Strict):
    """``[ride.seat]``: seed 003's eighth degree of freedom at the driver's place."""

    mass_kg: float = Field(gt=0, le=500, description="seat and driver")
    stiffness_N_per_m: float = Field(gt=0, le=1e7)
    damping_N_s_per_m: float = Field(ge=0, le=1e6)


class RideBump(Strict):
    """``[ride.bump]``: the parametric speed bump of the time-domain check (seed 003)."""

    height_mm: float = Field(70.0, gt=0, le=500)
    length_mm: float = Field(1200.0, gt=0, le=20000)
    speed_kmh: float = Field(30.0, gt=0, le=200)


class Ride(Strict):
    """``[ride]``: the road and speed of the ISO 2631 comfort quantities, and the
    time-domain runs that verify them."""

    road_class: Literal["A", "B", "C", "D", "E", "F", "G", "H"] = Field(
        "C", description="ISO 8608 class (its geometric-mean roughness)")
    speed_kmh: float = Field(80.0, description="vehicle speed, km/h")
    driver_x_mm: float = Field(0.0, ge=-5000, le=5000, description="driver ahead of the "
                               "CG (ISO 8855), mm")
    driver_y_mm: float = Field(0.0, ge=-2000, le=2000, description="driver left of the "
                               "centre plane, mm")
    duration_s: float = Field(60.0, ge=5, le=3600, description="the random-road run of "
                              "the verification")
    seed: int = Field(0, ge=0, description="its road realisation")
    frequencies: int = Field(240, ge=40, le=2000, description="spectral grid points, "
                             "0.3-40 Hz log-spaced")
    seat: RideSeat | None = None
    bump: RideBump = RideBump()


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


class Screw(Strict):
    """``[adjuster.screw]``: the power screw that raises the spring seat (it turns about
    the damper tube: a hollow screw whose bore must clear the tube)."""

    type: Literal["trapezoidal", "ball"] = Field(
        "trapezoidal", description="ISO metric trapezoidal (30° thread) or ball screw")
    diameter_mm: float = Field(gt=0, le=400, description="nominal diameter (trapezoidal) "
                               "or ball-circle diameter (ball), mm")
    pitch_mm: float = Field(gt=0, le=60, description="thread pitch, mm")
    starts: int = Field(1, ge=1, le=8, description="thread starts: lead = starts x pitch")
    friction: float | None = Field(None, gt=0, lt=1, description="thread friction "
                                   "coefficient (default 0.10 trapezoidal, 0.005 ball)")
    wall_mm: float = Field(0.0, ge=0, le=50, description="wall under the thread root: the "
                           "bore is the minor diameter less twice the wall, mm")
    ball_diameter_mm: float | None = Field(None, gt=0, le=40, description="ball screws: "
                                           "ball diameter, mm (default 0.6 x pitch)")
    collar_friction: float = Field(0.0, ge=0, lt=1, description="thrust collar/bearing "
                                   "friction coefficient")
    collar_diameter_mm: float = Field(0.0, ge=0, le=500, description="thrust collar mean "
                                      "diameter, mm")
    inertia_kg_cm2: float = Field(0.0, ge=0, le=1000, description="screw and driven pulley "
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

    k_t_N_m_per_A: float = Field(gt=0, le=10, description="torque constant, N m/A")
    k_e_V_s_per_rad: float = Field(gt=0, le=10, description="back-emf constant, V s/rad")
    resistance_ohm: float = Field(gt=0, le=100, description="terminal resistance, ohm")
    inductance_mH: float = Field(gt=0, le=1000, description="armature inductance, mH")
    inertia_kg_cm2: float = Field(gt=0, le=1000, description="rotor inertia, kg cm2")
    no_load_current_A: float = Field(0.0, ge=0, le=100, description="no-load current "
                                     "(its friction torque k_t I0), A")
    rated_current_A: float = Field(gt=0, le=1000, description="continuous current, A")
    rated_power_W: float = Field(gt=0, le=100000, description="rated mechanical power, W")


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
    load_N: float | None = Field(None, gt=0, le=100000, description="or the screw's axial "
                                 "load given, N")
    lift_mm: float = Field(50.0, gt=0, le=500, description="seat lift, mm")
    supply_voltage_V: float = Field(12.0, gt=0, le=1000, description="supply voltage, V")
    damper_tube_diameter_mm: float | None = Field(None, gt=0, le=300, description="damper "
                                                  "tube outer diameter, mm")
    reduction: float = Field(gt=0, le=10000, description="motor turns per screw turn")
    reduction_efficiency: float = Field(0.9, gt=0, le=1, description="belt and gear train")
    current_limit_A: float | None = Field(None, gt=0, le=10000, description="the supply's "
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

    @property
    def motor_constants(self) -> MotorConstants:
        if not isinstance(self.motor, str):
            return self.motor
        m = CATALOGUE[self.motor]
        return MotorConstants(**{k: getattr(m, k) for k in MotorConstants.model_fields})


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


#: tables whose keys arrive with later issues: refused by name
NOT_YET: dict[str, str] = {}
#: tables read and checked now whose models arrive later: what uses them
READ_ONLY: dict[str, str] = {}
