"""``[vehicle]``, ``[load_states.<name>]`` and ``[[load_cases]]``: the vehicle and the
states it is evaluated in."""

from __future__ import annotations

from typing import Annotated

from pydantic import Field

from ...geometry.hardpoints import C_FACTOR, CG_HEIGHT, WHEELBASE
from ...validation import InputMeta, Strict

#: the plausible mass of a whole vehicle (and, by the same name, of a seat and driver)
MASS = (50.0, 60000.0, "a vehicle mass (kg)")

Num = float | None


class VehicleData(Strict):
    """``[vehicle]``: the vehicle's own data (a corner file's old ``[vehicle]`` table
    gives what the study leaves out)."""

    wheelbase_mm: Annotated[Num, InputMeta(
        "mm", "wheelbase", plausible=WHEELBASE, corner="vehicle.wheelbase_mm")] = \
        Field(None, description="wheelbase, mm")
    c_factor_mm_per_rev: Annotated[Num, InputMeta(
        "mm/rev", "rack travel per steering-wheel turn", plausible=C_FACTOR,
        corner="vehicle.c_factor_mm_per_rev")] = Field(
        None, description="rack travel per steering-wheel turn, mm/rev")
    drive_front_share: Annotated[Num, InputMeta(
        "-", "share of the drive force on the front axle",
        corner="vehicle.drive_front_fraction")] = Field(
        None, ge=0, le=1, description="share of the drive force on the front axle")
    cg_height_mm: Annotated[Num, InputMeta(plausible=CG_HEIGHT, registered=False)] = Field(
        None, gt=0, description="CG height above the ground, mm, of a study without "
        "[load_states] (each load state gives its own)")
    overall_length_mm: Annotated[Num, InputMeta(
        "mm", "overall length", plausible=(1000.0, 25000.0, "a vehicle length (mm)"))] = \
        Field(None, description="overall length, mm (empirical pitch and yaw inertias, "
              "seed 001 Eqs. 25-26)")
    overall_width_mm: Annotated[Num, InputMeta(
        "mm", "overall width", plausible=(500.0, 5000.0, "a vehicle width (mm)"))] = \
        Field(None, description="overall width, mm (the ISO 3888-2 lanes and cones)")
    roof_height_mm: Annotated[Num, InputMeta(
        "mm", "roof height", plausible=(500.0, 5000.0, "a vehicle (roof) height (mm)"))] = \
        Field(None, description="roof height, mm (empirical roll inertia, seed 001 Eq. 24)")


class LoadState(Strict):
    """``[load_states.<name>]``: the first one is the design state."""

    mass_kg: Annotated[float, InputMeta("kg", "{name}: vehicle mass", plausible=MASS)] = \
        Field(description="whole vehicle, unsprung included, kg")
    front_fraction: Annotated[float, InputMeta(
        "-", "{name}: static front weight share",
        plausible=(0.0, 1.0, "a share of the weight (0 to 1)"))] = Field(
        0.5, gt=0, lt=1, description="static share of the weight on the front axle")
    cg_height_mm: Annotated[float, InputMeta(
        "mm", "{name}: CG height", plausible=CG_HEIGHT, corner="vehicle.cg_height_mm")] = \
        Field(description="CG height above the ground, mm")
    roll_inertia_kg_m2: Annotated[Num, InputMeta("kg m2", "{name}: roll inertia")] = Field(
        None, gt=0, description="about the CG (default: seed 001 Eq. 24 from [vehicle] "
        "roof_height_mm)")
    pitch_inertia_kg_m2: Annotated[Num, InputMeta("kg m2", "{name}: pitch inertia")] = Field(
        None, gt=0, description="about the CG (default: seed 001 Eq. 25 from [vehicle] "
        "overall_length_mm; the stop simulation without it: 1.36 wheelbases, the seed's "
        "3.2 m / 2.35 m)")
    yaw_inertia_kg_m2: Annotated[Num, InputMeta("kg m2", "{name}: yaw inertia")] = Field(
        None, gt=0, description="about the CG (default: seed 001 Eq. 26 from [vehicle] "
        "overall_length_mm; the handling model without it: m·a·b)")


class LoadCase(Strict):
    """``[[load_cases]]``: a quasi-static state of the vehicle for the strut forces
    (``<axle>.strut_side_load_N``): accelerations in g, steady load transfer."""

    name: str = Field(min_length=1, max_length=100, pattern=r"^[A-Za-z0-9_\-]+$")
    ax_g: Annotated[float, InputMeta(
        "g", "{name}: longitudinal acceleration",
        plausible=(-5.0, 5.0, "a longitudinal acceleration (g)"))] = Field(
        0.0, ge=-3, le=3, description="longitudinal acceleration, g (+ forward; braking is "
        "negative)")
    ay_g: Annotated[float, InputMeta(
        "g", "{name}: lateral acceleration",
        plausible=(-5.0, 5.0, "a lateral acceleration (g)"))] = Field(
        0.0, ge=-3, le=3, description="lateral acceleration, g (+ toward +y: a left-hand "
        "turn)")
    vertical_factor: Annotated[float, InputMeta(
        "-", "{name}: vertical load factor",
        plausible=(0.0, 10.0, "a vertical load factor"))] = Field(
        1.0, ge=0, le=5, description="factor on every weight (1 at rest, above 1 over a bump)")
