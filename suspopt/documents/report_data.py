"""``report_data.json``: what the design report draws, computed once after the solve
(baseline and optimised design) and stored beside ``results.json``, so that
``suspopt report`` redraws without solving. The study writes it through these models;
the report reads it back through them.

Its fixed part (the corners' points and kinematic sweeps, the baseline's quantities
and every quantity's unit) is :class:`ReportData`; each model section (K&C, ride,
roll, handling, braking, strut, adjuster, ...) is registered in :mod:`.sections` with
its model here, and is present only when the study evaluates that model.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Literal, Optional

from pydantic import Field, model_validator

from .base import Document, Num, parse, read_json
from .sections import SECTIONS, register

REPORT_DATA = "report_data.json"
FORMAT = 1
Design = Literal["baseline", "optimised"]
Series = list[Num]                    # a trace: at most MAX_POINTS numbers, null: undefined
Pair = dict[Design, Num]


# -- the fixed part ----------------------------------------------------------------------
class Points(Document):
    baseline: dict[str, list[float]]
    optimised: dict[str, list[float]]

    @model_validator(mode="after")
    def check_xyz(self):
        for design in (self.baseline, self.optimised):
            for name, p in design.items():
                if len(p) != 3:
                    raise ValueError(f"point {name[:80]!r} is not [x, y, z]")
        if set(self.baseline) - set(self.optimised):
            raise ValueError("every baseline point has an optimised one")
        return self


class AxleData(Document):
    name: str
    type: str
    side: str
    loaded_radius_mm: Num = None
    links: list[list[str]] = []          # point pairs drawn as lines
    points: Points
    #: sweep kind -> design -> column -> trace ("x": travel_mm, rack_mm or roll_deg)
    sweeps: dict[Literal["travel", "roll", "rack"], dict[Design, dict[str, Series]]]
    #: the K&C summary: every kinematic metric of the corner at the design position
    #: (and its compliance where it has bushings), quantity name -> value, per design;
    #: the optimised values are the verification's (results.json's quantities)
    design: dict[Design, dict[str, Num]] = {}


def described(model: type[Document], field: str) -> tuple[str, str]:
    """(label, unit) of a section's own value, as its model declares them."""
    f = model.model_fields[field]
    return f.description or field, (f.json_schema_extra or {}).get("unit", "")


class ReportData(Document):
    format: int = FORMAT
    notes: list[str] = []               # parts left out, and why
    date: str = ""
    study_file: str = ""                # as given on the command line
    vehicle: str = ""
    design_state: str = ""
    axles: dict[str, AxleData] = {}
    baseline_quantities: dict[str, Num] = {}
    baseline_targets: dict[str, Num] = {}      # by target name, judged as its verified value
    target_curves: dict[str, list[Series]] = {}    # a curve target's [travel_mm, goal]
    #: the unit of every quantity in results.json and baseline_quantities (the registry's)
    units: dict[str, str] = {}
    # then each model section the study evaluates (:mod:`.sections`), under its key

    def section(self, key: str):
        """A model section's part (typed), or None when the study does not have it."""
        part = (self.model_extra or {}).get(key)
        return part if isinstance(part, SECTIONS[key].model) else None

    def text(self) -> str:
        return json.dumps(self.dump(), allow_nan=False) + "\n"

    @classmethod
    def of(cls, doc, file) -> "ReportData":
        """``doc`` read as report data, every model section typed by its model."""
        data = parse(cls, doc, file)
        for key, s in SECTIONS.items():
            if doc.get(key) is not None:
                data.model_extra[key] = parse(s.model, doc[key], file, at=key)
        return data

    @classmethod
    def read(cls, folder) -> "ReportData":
        path = Path(folder) / REPORT_DATA
        return cls.of(read_json(path), path)


# -- the model sections, in the report's order -------------------------------------------
class KcTest(Document):
    """One K&C rig test swept over its load by the nonlinear rig: the changes from the
    unloaded corner (null where the rig found no equilibrium)."""
    load: Series                        # kN, or kN m for the aligning moment
    toe_deg: Series                     # toe change, + in
    camber_deg: Series                  # camber change, + top out
    wc_mm: Series = []                  # wheel-centre displacement along the load


class KcAxle(Document):
    """A bushed corner's K&C: the rig's force sweeps and the linear compliance over
    wheel travel (its K&C quantities are in the corner's :attr:`AxleData.design`)."""
    tests: dict[Design, dict[str, KcTest]]
    travel_mm: Series = []
    over_travel: dict[Design, dict[str, Series]] = {}   # kc key -> value at each travel


class KandC(Document):
    axles: dict[str, KcAxle]

    @model_validator(mode="after")
    def check_designs(self):
        for axle, a in self.axles.items():
            if set(a.tests) != {"baseline", "optimised"}:
                raise ValueError(f"{axle[:40]!r}: the rig tests of both designs are needed")
        return self


class Mode(Document):
    kind: str
    frequency_hz: Num = None
    damping_ratio: Num = None


class Bump(Document):
    t_s: Series
    driver_acc_m_s2: Series
    travel_fl_mm: Series
    travel_rl_mm: Series
    tyre_load_fl_N: Series


class Ride(Document):
    speed_kmh: Num = None
    f_hz: Series = []
    frf: dict[Design, dict[str, Series]] = {}       # output -> |H(f)| per metre of road
    modes: dict[Design, list[Mode]]
    bump: Optional[dict[Design, Bump]] = Field(None, exclude_if=lambda v: v is None)
    weighted_rms_m_s2: Pair = Field(description="ISO 2631-1 Wk-weighted RMS at the driver "
                                   "(spectral)", json_schema_extra={"unit": "m/s2"})
    comfort: dict[Design, str] = Field(description="ISO 2631-1 comfort")


class Ramp(Document):
    ay_g: Series = []
    roll_deg: Series = []
    pitch_deg: Series = []
    roll_gradient_deg_per_g: Num = Field(None, description="roll gradient (roll ramp)",
                                         json_schema_extra={"unit": "deg/g"})
    lltd_front: Num = Field(None, description="front lateral load transfer (roll ramp)",
                            json_schema_extra={"unit": "-"})
    camber_front_deg: Series = []
    camber_rear_deg: Series = []


class Roll(Document):
    ramp: dict[Design, Ramp]


class Parabola(Document):
    mu: Series
    fx_front_N: Series
    fx_rear_N: Series


class LockLine(Document):
    fx_front_N: Series
    front_lock_N: Series
    rear_lock_N: Series


class Stop(Document):
    t_s: Series = []
    speed_kmh: Series = []
    decel_g: Series = []
    pitch_deg: Series = []
    distance_m: Series = []
    slip_front: Series = []             # each axle's longitudinal wheel slip (+ braking)
    slip_rear: Series = []
    stop_distance_m: Num = Field(None, description="stopping distance (stop simulation)",
                                 json_schema_extra={"unit": "m"})
    first_lock: Optional[str] = Field(None, description="first axle to lock")


class Braking(Document):
    state: str = ""
    mass_kg: Num = None
    mu: Num = None
    speed_kmh: Num = None
    parabola: Optional[Parabola] = None
    lock_lines: dict[str, LockLine] = {}            # by μ
    share: Pair = Field(description="front share of the braking force",
                        json_schema_extra={"unit": "-"})
    stop: dict[Design, Stop]
    abs: Optional[bool] = None          # the stop's ABS (None: not recorded)
    #: the ABS's slip band (it releases above the high slip and reapplies below the
    #: low) and the speed below which it hands back to the plain brake
    abs_slip_high: Num = None
    abs_slip_low: Num = None
    abs_min_speed_kmh: Num = None


class Inclination(Document):
    offset_mm: Num = None
    deg: Series = []
    side_load_N: dict[str, Series] = {}             # by load case
    design_deg: Num = None


class Strut(Document):
    axle: str
    cases: list[str]
    travel_mm: list[float]
    side_load_N: dict[Design, dict[str, Series]]
    inclination: Inclination

    @model_validator(mode="after")
    def check_cases(self):
        if not self.travel_mm:
            raise ValueError("travel_mm is empty")
        for d in self.side_load_N.values():
            for c in self.cases:
                if len(d.get(c, ())) != len(self.travel_mm) or all(v is None for v in d[c]):
                    raise ValueError(f"side_load_N of {c!r} is not one value per travel")
        return self


class MemberRow(Document):
    """A member's load in one load case (the compact table: each case's outer wheel)."""
    case: str
    wheel: str
    member: str
    kind: str
    at: str
    F: Num = None                                   # |F|, N
    axial_N: Num = None                             # links: tension +; the spring: compression


class MemberLoads(Document):
    cases: list[str]                                # in the study's order
    #: axle -> design -> rows
    axles: dict[str, dict[Design, list[MemberRow]]]


class Adjuster(Document):
    kind: str
    sim: dict[Design, dict[str, Series]] = {}       # the lift simulation's traces
    model: dict[Design, dict[str, Num]]             # the closed form's values


class HandlingRamp(Document):
    """The time-domain ramp steer: the front road-wheel steer from the steering beyond
    L·r/U against a_y, the line fitted over the fit range, the condensed gradient (the
    NLP's) and the quasi-static ramp steer's steady states (its verification)."""
    ay_g: Series = []                   # the time-domain ramp (none without its inputs)
    excess_steer_deg: Series = []
    fit_ay_g: list[Num] = []            # its fit range, g
    gradient_deg_per_g: Num = None      # the fitted line's slope
    intercept_deg: Num = None
    condensed_deg_per_g: Num = None
    static_ay_g: Series = []
    static_excess_steer_deg: Series = []


class HandlingStep(Document):
    """The ISO 7401 step steer's traces and measures (measure name -> value)."""
    t_s: Series
    steer_sw_deg: Series
    yaw_rate_deg_s: Series
    ay_g: Series
    roll_deg: Series
    measures: dict[str, Num]


class HandlingLane(Document):
    """The ISO 3888-2 double lane change: the CG path, the cones (x, y; hit or not),
    the lanes (x0, x1, y_right, y_left) and the driver's steering over distance."""
    x_m: Series
    y_m: Series
    steer_sw_deg: Series
    yaw_rate_deg_s: Series
    cones: list[list[float]]
    hit: list[bool]
    lanes: list[list[float]]
    cones_hit: int
    peak_yaw_rate_deg_s: Num = None
    peak_ay_g: Num = None
    #: the driver of the reported run (preview s, gain) and how many drivers tried
    driver_preview_s: Num = None
    driver_gain: Num = None
    attempts: int = 1


class HandlingRun(Document):
    """One design at one load state: the events that ran, every handling quantity
    (verified), and why an event is missing."""
    ramp: Optional[HandlingRamp] = None
    step: Optional[HandlingStep] = None
    lane: Optional[HandlingLane] = None
    quantities: dict[str, Num] = {}
    notes: list[str] = []


class Handling(Document):
    speed_kmh: Num = None
    lane_change_speed_kmh: Num = None
    #: load state -> design -> its runs
    states: dict[str, dict[Design, HandlingRun]]

    @model_validator(mode="after")
    def check_designs(self):
        for s, d in self.states.items():
            if set(d) != {"baseline", "optimised"}:
                raise ValueError(f"{s[:40]!r}: both designs are needed")
        return self


KC = register("kc", KandC)
RIDE = register("ride", Ride, needs="ride.weighted_rms_m_s2")
ROLL = register("roll", Roll, needs="roll_gradient_deg_per_g")
HANDLING = register("handling", Handling, needs="handling.understeer_gradient_deg_per_g")
BRAKING = register("braking", Braking, needs="braking.distance_m")
STRUT = register("strut", Strut)
MEMBER_LOADS = register("member_loads", MemberLoads)
ADJUSTER = register("adjuster", Adjuster, needs="adjuster.lift_time_s")
