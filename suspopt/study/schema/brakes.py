"""``[brakes]`` (the split and the hydraulics) and ``[braking]`` (the stop)."""

from __future__ import annotations

from typing import Annotated

from pydantic import Field, model_validator

from ...validation import InputMeta, Strict
from .types import SPEED, Pair


class Brakes(Strict):
    """``[brakes]``: the split and the hydraulics (seed 001 ch. 6: T = n·μ_b·p·A·r_e per
    wheel; master cylinder from pedal force and leverage; fluid volume)."""

    front_share: Annotated[float | None, InputMeta(
        "-", "share of the braking force on the front axle",
        plausible=(0.0, 1.0, "a share of the braking force (0 to 1)"),
        corner="vehicle.brake_front_fraction")] = \
        Field(None, ge=0, le=1, description="share of the total "
                                      "braking force on the front axle")
    time_constant_s: Annotated[float, InputMeta(
        "s", "line pressure lag")] = Field(0.0, ge=0, le=1, description="first-order lag of the "
                                   "line pressure at the callipers, s (seed 000 CarSim: 0.06)")
    front_torque_N_m_per_MPa: Annotated[float | None, InputMeta(
        "N m/MPa", "front brake torque per pressure")] = Field(
        None, gt=0, le=1e5, description="brake torque per line pressure, one front wheel "
        "(used when the calliper sizing is not given; seed 000 CarSim: 650)")
    rear_torque_N_m_per_MPa: Annotated[float | None, InputMeta(
        "N m/MPa", "rear brake torque per pressure")] = Field(
        None, gt=0, le=1e5, description="the same, one rear wheel (seed 000 CarSim: 320)")
    pads_per_caliper: Annotated[float, InputMeta(
        "-", "pads per calliper")] = Field(2.0, ge=1, le=4, description="pads clamping the disc")
    pad_mu: Annotated[float | None, InputMeta(
        "-", "pad friction")] = Field(None, gt=0, le=1, description="pad-disc friction μ_b")
    front_piston_area_mm2: Annotated[float | None, InputMeta(
        "mm2", "front calliper piston area")] = Field(None, gt=0, le=1e5,
                                                description="one front calliper piston, mm²")
    front_pistons: Annotated[float, InputMeta(
        "-", "pistons per front calliper")] = \
        Field(1.0, ge=1, le=8, description="pistons pressing one pad "
                                 "per front calliper")
    rear_piston_area_mm2: Annotated[float | None, InputMeta(
        "mm2", "rear calliper piston area")] = Field(None, gt=0, le=1e5,
                                               description="one rear calliper piston, mm²")
    rear_pistons: Annotated[float, InputMeta(
        "-", "pistons per rear calliper")] = \
        Field(1.0, ge=1, le=8, description="pistons per rear calliper")
    front_effective_radius_mm: Annotated[float | None, InputMeta(
        "mm", "front disc effective radius")] = Field(None, gt=0, le=1000,
                                                    description="mean front disc radius, mm")
    rear_effective_radius_mm: Annotated[float | None, InputMeta(
        "mm", "rear disc effective radius")] = Field(None, gt=0, le=1000,
                                                   description="mean rear disc radius, mm")
    pedal_force_N: Annotated[float | None, InputMeta(
        "N", "pedal force")] = Field(None, gt=0, le=5000, description="driver's pedal "
                                        "force at the design stop, N")
    pedal_ratio: Annotated[float | None, InputMeta(
        "-", "pedal leverage")] = Field(None, gt=0, le=20, description="pedal leverage")
    booster_gain: Annotated[float, InputMeta(
        "-", "brake servo gain")] = \
        Field(1.0, ge=1, le=20, description="servo assistance (1 = none)")
    master_cylinder_bore_mm: Annotated[float | None, InputMeta(
        "mm", "master-cylinder bore")] = Field(None, gt=0, le=100,
                                                  description="master-cylinder bore, mm")
    caliper_clearance_mm: Annotated[float | None, InputMeta(
        "mm", "calliper running clearance")] = Field(None, gt=0, le=10, description="piston "
                                               "travel to close the running clearance, mm")
    pedal_travel_mm: Annotated[float | None, InputMeta(
        "mm", "pedal travel")] = Field(None, gt=0, le=500, description="usable pedal "
                                          "travel, mm")


class Braking(Strict):
    """``[braking]``: the stop that the ``braking.*`` quantities describe, and what the
    stop simulation that verifies them needs beyond the study's other tables."""

    speed_kmh: Annotated[float, InputMeta(
        "km/h", "initial speed of the stop", plausible=SPEED)] = \
        Field(100.0, gt=0, le=400, description="initial speed, km/h")
    mu: Annotated[float, InputMeta(
        "-", "tyre-road friction coefficient",
        plausible=(0.05, 3.0, "a tyre-road friction coefficient"))] = \
        Field(1.0, gt=0, le=2, description="tyre-road friction coefficient")
    mu_range: Pair | None = Field(None, description="front-locks-first is checked over it "
                                  "(default: [mu, mu])")
    reaction_time_s: Annotated[float, InputMeta(
        "s", "driver reaction time", plausible=(0.0, 10.0, "a driver reaction time (s)"))] = \
        Field(0.0, ge=0, le=5, description="driver reaction, s")
    build_up_time_s: Annotated[float, InputMeta(
        "s", "brake build-up time", plausible=(0.0, 10.0, "a brake build-up time (s)"))] = \
        Field(0.2, ge=0, le=5, description="linear ramp to full "
                                                                "deceleration, s")
    grade_pct: Annotated[float, InputMeta(
        "%", "road grade, + uphill")] = \
        Field(0.0, ge=-30, le=30, description="road grade, %, + uphill")
    drag_area_m2: Annotated[float, InputMeta(
        "m2", "aerodynamic drag area")] = \
        Field(0.0, ge=0, le=20, description="aerodynamic Cx·S, m² "
                                "(stop simulation)")
    air_density_kg_per_m3: Annotated[float, InputMeta(
        "kg/m3", "air density")] = Field(1.2, gt=0, le=2, description="air density")
    rolling_resistance: Annotated[float, InputMeta(
        "-", "rolling resistance coefficient")] = \
        Field(0.0, ge=0, le=0.1, description="rolling resistance "
                                      "coefficient f (stop simulation)")
    abs: Annotated[bool, InputMeta(
        "-", "ABS in the stop simulation (1 = on)")] = \
        Field(False, description="slip-threshold ABS in the stop simulation")
    wheel_inertia_kg_m2: Annotated[float, InputMeta(
        "kg m2", "rotating inertia per wheel")] = \
        Field(1.0, gt=0, le=50, description="wheel, tyre and "
                                       "brake rotating inertia per wheel (seed 000: 1)")
    rolling_radius_mm: float | None = Field(None, gt=100, le=800, description="default: "
                                            "the first axle's loaded radius")
    front_ride_rate_N_per_mm: Annotated[float | None, InputMeta(
        "N/mm", "front ride rate per wheel")] = Field(
        None, gt=0, le=2000, description="per wheel, tyre in series (default: the front "
        "axle's wheel rate from its kinematics in series with its tyre rate)")
    rear_ride_rate_N_per_mm: Annotated[float | None, InputMeta(
        "N/mm", "rear ride rate per wheel")] = Field(None, gt=0, le=2000,
                                                  description="per wheel, as the front")
    front_damping_N_s_per_m: Annotated[float | None, InputMeta(
        "N s/m", "front damping per wheel")] = Field(
        None, gt=0, le=1e5, description="per wheel (default: axle.front.damping_N_s_per_m)")
    rear_damping_N_s_per_m: Annotated[float | None, InputMeta(
        "N s/m", "rear damping per wheel")] = Field(None, gt=0, le=1e5,
                                                 description="per wheel, as the front")
    anti_dive_pct: Annotated[float | None, InputMeta(
        "%", "front anti-dive")] = Field(None, ge=-200, le=200, description="default: the "
                                        "front axle's kinematic anti_dive_pct (0 without)")
    anti_lift_pct: Annotated[float | None, InputMeta(
        "%", "rear anti-lift in braking")] = \
        Field(None, ge=-200, le=200, description="rear, braking; "
                                        "default: the rear axle's anti_lift_pct (0 without)")
    tyre_B: Annotated[float, InputMeta(
        "-", "Magic Formula B")] = \
        Field(10.0, gt=0, le=50, description="Magic Formula stiffness factor")
    tyre_C: Annotated[float, InputMeta(
        "-", "Magic Formula C")] = Field(1.9, gt=1, le=3, description="Magic Formula shape factor")
    tyre_E: Annotated[float, InputMeta(
        "-", "Magic Formula E")] = \
        Field(0.97, ge=-5, le=1, description="Magic Formula curvature factor")
    relaxation_length_mm: Annotated[float, InputMeta(
        "mm", "tyre relaxation length")] = Field(300.0, gt=0, le=2000, description="tyre "
                                        "longitudinal relaxation length, mm")

    @model_validator(mode="after")
    def _range(self):
        if self.mu_range is not None and not 0 < self.mu_range[0] <= self.mu_range[1]:
            raise ValueError(f"mu_range {self.mu_range} must be [low, high], low > 0")
        if self.mu_range is not None and self.mu_range[1] > 2:
            raise ValueError(f"mu_range {self.mu_range} reaches above a friction of 2")
        return self

    @InputMeta("-", "lowest friction of the front-locks-first range")
    def mu_min(self, ctx):
        return (self.mu_range or (self.mu, self.mu))[0]

    @InputMeta("-", "highest friction of the front-locks-first range")
    def mu_max(self, ctx):
        return (self.mu_range or (self.mu, self.mu))[1]

    @InputMeta("mm", "tyre rolling radius", name="rolling_radius_mm")
    def _rolling_radius(self, ctx):
        """The given one, else the first axle's loaded radius."""
        if self.rolling_radius_mm is not None or not ctx.hps:
            return self.rolling_radius_mm
        return next(iter(ctx.hps.values())).wheel.loaded_radius_mm
