"""``[axle.<axle>.tyre]`` and ``[handling]``: the tyres' lateral data and the speed of the
handling quantities (DESIGN.md, "Handling")."""

from __future__ import annotations

from typing import Annotated

from pydantic import Field

from ...validation import InputMeta, Strict
from .types import SPEED


class Tyre(Strict):
    """``[axle.<axle>.tyre]``: one tyre of the axle, lateral. The cornering stiffness is
    the tyre's at its static load in the design state; at a load F_z it is
    C(F_z) = C_0·(F_z/F_z0)·(1 − λ·(F_z − F_z0)), λ = ``load_sensitivity_per_kN`` (the
    relative drop of the cornering coefficient C/F_z per kN of load above the design
    load: 0 keeps C proportional to the load; a real tyre's 0.05 to 0.3 /kN)."""

    cornering_stiffness_N_per_deg: Annotated[float, InputMeta(
        "N/deg", "tyre cornering stiffness at its static load in the design state",
        plausible=(50.0, 20000.0, "a cornering stiffness of one tyre (N/deg)"))] = Field(
        gt=0, description="dF_y/dα at zero slip, one tyre, N/deg")
    camber_stiffness_N_per_deg: Annotated[float, InputMeta(
        "N/deg", "tyre camber stiffness",
        plausible=(0.0, 2000.0, "a camber stiffness of one tyre (N/deg)"))] = Field(
        0.0, ge=0, description="camber thrust per degree of inclination (toward the "
        "side the top of the wheel leans to), N/deg")
    pneumatic_trail_mm: Annotated[float, InputMeta(
        "mm", "tyre pneumatic trail",
        plausible=(0.0, 100.0, "a pneumatic trail (mm)"))] = Field(
        0.0, ge=0, description="the lateral force acts this far behind the contact point "
        "(aligning moment −t_p·F_y)")
    load_sensitivity_per_kN: Annotated[float, InputMeta(
        "1/kN", "tyre load sensitivity (drop of C/F_z per kN)",
        plausible=(0.0, 2.0, "a load sensitivity per kN (1/kN)"))] = Field(
        0.0, ge=0, lt=5, description="relative drop of the cornering coefficient C/F_z "
        "per kN of load change from the design state's static load")
    peak_mu: Annotated[float, InputMeta(
        "-", "tyre peak lateral friction coefficient",
        plausible=(0.2, 2.5, "a peak friction coefficient"))] = Field(
        1.0, gt=0, le=5, description="peak F_y / F_z (Magic Formula D/F_z), simulations")
    shape_factor: Annotated[float, InputMeta(
        "-", "tyre Magic Formula shape factor C",
        plausible=(1.0, 2.0, "a Magic Formula shape factor (1.3 lateral)"))] = Field(
        1.3, gt=0, lt=2, description="Magic Formula C (lateral: about 1.3), simulations")
    relaxation_length_mm: Annotated[float, InputMeta(
        "mm", "tyre relaxation length",
        plausible=(50.0, 2000.0, "a relaxation length (mm)"))] = Field(
        500.0, gt=0, description="lateral relaxation length, simulations")


class Handling(Strict):
    """``[handling]``: where the handling quantities are evaluated."""

    speed_kmh: Annotated[float, InputMeta(
        "km/h", "speed of the handling quantities", plausible=SPEED)] = Field(
        100.0, gt=0, le=500, description="constant speed of the steady-state cornering, km/h")
    step_steer_deg: Annotated[float | None, InputMeta(
        "deg", "step steer: steering-wheel angle",
        plausible=(0.5, 360.0, "a steering-wheel step (deg)"))] = Field(
        None, gt=0, le=720, description="ISO 7401 step steer amplitude at the steering "
        "wheel, deg (default: the angle for 4 m/s² on the linear tyres-only car, the "
        "standard's level)")
    step_rate_deg_per_s: Annotated[float, InputMeta(
        "deg/s", "step steer: steering-wheel rate",
        plausible=(10.0, 2000.0, "a steering-wheel rate (deg/s)"))] = Field(
        200.0, gt=0, le=5000, description="steering-wheel rate of the step, deg/s "
        "(ISO 7401 asks at least 200)")
    lane_change_speed_kmh: Annotated[float | None, InputMeta(
        "km/h", "ISO 3888-2 lane change speed", plausible=SPEED)] = Field(
        None, gt=0, le=300, description="constant speed of the ISO 3888-2 double lane "
        "change with the preview driver, km/h (needs [vehicle] overall_width_mm and "
        "overall_length_mm)")
