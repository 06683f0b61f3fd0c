"""``[ride]``: the road, speed and driver place of the comfort quantities."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field

from ...dynamics.road import road_class_gd_n0
from ...validation import InputMeta, Strict
from .types import SPEED
from .vehicle import MASS


class RideSeat(Strict):
    """``[ride.seat]``: seed 003's eighth degree of freedom at the driver's place."""

    mass_kg: Annotated[float, InputMeta(
        "kg", "seat mass_kg", plausible=MASS)] = Field(gt=0, le=500, description="seat and driver")
    stiffness_N_per_m: Annotated[float, InputMeta(
        "N/m", "seat stiffness_N_per_m")] = Field(gt=0, le=1e7)
    damping_N_s_per_m: Annotated[float, InputMeta(
        "N s/m", "seat damping_N_s_per_m",
        plausible=(10.0, 100000.0, "a wheel damping coefficient (N s/m)"))] = Field(ge=0, le=1e6)


class RideBump(Strict):
    """``[ride.bump]``: the parametric speed bump of the time-domain check (seed 003)."""

    height_mm: Annotated[float, InputMeta("mm", "speed bump height_mm")] = Field(70.0, gt=0, le=500)
    length_mm: Annotated[float, InputMeta(
        "mm", "speed bump length_mm")] = Field(1200.0, gt=0, le=20000)
    speed_kmh: Annotated[float, InputMeta("kmh", "speed bump speed_kmh", plausible=SPEED)] = \
        Field(30.0, gt=0, le=200)


class Ride(Strict):
    """``[ride]``: the road and speed of the ISO 2631 comfort quantities, and the
    time-domain runs that verify them."""

    road_class: Literal["A", "B", "C", "D", "E", "F", "G", "H"] = Field(
        "C", description="ISO 8608 class (its geometric-mean roughness)")
    speed_kmh: Annotated[float, InputMeta(
        "km/h", "speed of the comfort quantities", plausible=SPEED)] = Field(
        80.0, description="vehicle speed, km/h")
    driver_x_mm: Annotated[float, InputMeta(
        "mm", "driver ahead of the CG")] = \
        Field(0.0, ge=-5000, le=5000, description="driver ahead of the "
                               "CG (ISO 8855), mm")
    driver_y_mm: Annotated[float, InputMeta(
        "mm", "driver left of the centre plane")] = \
        Field(0.0, ge=-2000, le=2000, description="driver left of the "
                               "centre plane, mm")
    duration_s: Annotated[float, InputMeta(
        "s", "random-road verification run")] = \
        Field(60.0, ge=5, le=3600, description="the random-road run of "
                              "the verification")
    seed: int = Field(0, ge=0, description="its road realisation")
    frequencies: int = Field(240, ge=40, le=2000, description="spectral grid points, "
                             "0.3-40 Hz log-spaced")
    seat: RideSeat | None = None
    bump: RideBump = RideBump()

    @InputMeta("m3", "ISO 8608 class {model.road_class} roughness G_d(n0)")
    def road_gd_n0_m3(self, ctx):
        return road_class_gd_n0(self.road_class)
