"""``[axle.<axle>]`` with its anti-roll bar and hydraulic interconnection, and the
MacPherson ``[strut]`` of one axle."""

from __future__ import annotations

from typing import Annotated, ClassVar, Literal

import numpy as np
from pydantic import Field, model_validator

from ...geometry.bushings import RATES, Bushing
from ...geometry.hardpoints import LOADED_RADIUS, SPRING_RATE, TYRE_RATE
from ...kinematics.model import AXES
from ...optimise.paths import paths
from ...validation import ABSENT, InputMeta, Strict, input_meta
from .handling import Tyre

Num = float | None
DIAMETER = (1.0, 200.0, "a diameter (mm)")


class Bar(Strict):
    """``[axle.<axle>.bar]``: an anti-roll bar by its geometry (instead of
    ``arb_N_m_per_deg``): roll stiffness k_bar·(IR·t/lever)² at the axle."""

    torsional_rate_N_m_per_rad: Annotated[Num, InputMeta(
        "N m/rad", "anti-roll bar twist rate")] = Field(
        None, gt=0, description="bar twist rate; or give diameter_mm and active_length_mm")
    diameter_mm: Annotated[Num, InputMeta(
        "mm", "anti-roll bar diameter", plausible=DIAMETER)] = Field(
        None, description="solid round bar")
    active_length_mm: Annotated[Num, InputMeta(
        "mm", "anti-roll bar active length",
        plausible=(50.0, 3000.0, "an anti-roll-bar active length (mm)"))] = Field(
        None, description="twisted length between the levers")
    shear_modulus_MPa: Annotated[float, InputMeta("MPa", "anti-roll bar shear modulus")] = \
        Field(79300.0, gt=1000, le=500000, description="steel 79300")
    lever_mm: Annotated[float, InputMeta(
        "mm", "anti-roll bar lever arm",
        plausible=(20.0, 1000.0, "an anti-roll-bar lever arm (mm)"))] = Field(
        description="lever arm length")
    installation_ratio: Annotated[float, InputMeta(
        "-", "anti-roll bar installation ratio")] = Field(
        1.0, gt=0, le=3, description="bar-end travel / wheel travel")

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

    piston_radius_mm: Annotated[float, InputMeta(
        "mm", "HIS piston_radius_mm",
        plausible=(5.0, 150.0, "a cylinder bore radius (mm)"))]
    rod_radius_mm: Annotated[float, InputMeta(
        "mm", "HIS rod_radius_mm", plausible=(1.0, 100.0, "a piston-rod radius (mm)"))]
    accumulator_volume_l: Annotated[float, InputMeta(
        "l", "HIS accumulator_volume_l",
        plausible=(0.01, 50.0, "an accumulator volume (litres)"))] = Field(
        description="total, per line")
    precharge_bar: Annotated[float, InputMeta(
        "bar", "HIS precharge_bar",
        plausible=(0.5, 500.0, "a gas precharge pressure (bar)"))] = Field(
        description="gauge, fluid chamber empty")
    liquid_volume_l: Annotated[float, InputMeta("l", "HIS liquid_volume_l")] = Field(
        ge=0, description="liquid in the accumulator at the static state")
    polytropic_index: Annotated[float, InputMeta("-", "HIS polytropic_index")] = Field(
        1.4, ge=1.0, le=1.67)
    motion_ratio: Annotated[Num, InputMeta("-", "HIS motion_ratio")] = Field(
        None, gt=0, le=3, description="cylinder stroke / wheel travel (default: the "
        "damper's)")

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

    #: a table of ``[axle]`` is one corner's: its inputs fall back to that corner file
    keyed_by_corner: ClassVar[bool] = True

    hardpoints: str = Field(min_length=1, description="hardpoint TOML, relative to the study")
    unsprung_mass_kg: Annotated[Num, InputMeta(
        "kg", "unsprung mass per corner",
        plausible=(1.0, 500.0, "an unsprung corner mass (kg)"))] = Field(
        None, description="per corner, kg")
    tyre_rate_N_per_mm: Annotated[Num, InputMeta(
        "N/mm", "tyre vertical rate", plausible=TYRE_RATE,
        corner="wheel.tyre_rate_N_per_mm")] = Field(None, description="tyre vertical rate, N/mm")
    spring_rate_N_per_mm: Annotated[Num, InputMeta(
        "N/mm", "coil spring rate", plausible=SPRING_RATE, corner="spring.rate_N_per_mm",
        rate=True)] = Field(None, description="coil spring rate, N/mm")
    damping_N_s_per_m: Annotated[Num, InputMeta(
        "N s/m", "wheel damping",
        plausible=(10.0, 100000.0, "a wheel damping coefficient (N s/m)"))] = Field(
        None, description="per corner at the wheel, N s/m")
    arb_N_m_per_deg: Annotated[Num, InputMeta(
        "N m/deg", "anti-roll bar",
        plausible=(0.0, 20000.0, "an anti-roll-bar roll stiffness (N m/deg)"), rate=True)] = \
        Field(None, description="anti-roll bar, axle roll stiffness, N m/deg")
    bar: Bar | None = Field(None, description="the bar by its geometry instead")
    his: His | None = Field(None, description="hydraulic interconnection")
    tyre: Tyre | None = Field(None, description="the tyres' lateral data (handling)")
    bushings: dict[str, Bushing] = Field(
        default_factory=dict, description="[axle.<axle>.bushings.<joint>]: over the corner "
        "file's [bushings.<joint>], key by key (axis in ISO 8855)")

    # inputs from the corner file alone
    loaded_radius_mm: ClassVar = InputMeta("mm", "loaded tyre radius", plausible=LOADED_RADIUS,
                                           corner="wheel.loaded_radius_mm")
    spring_free_length_mm: ClassVar = InputMeta("mm", "spring free length",
                                                corner="spring.free_length_mm")

    @InputMeta("mm", name="hardpoints", many=True)
    def _coordinates(self, ctx):
        """Every point's x, y, z (ISO 8855 mm) as the corner file gives it."""
        hp = ctx.hp
        return [(paths.axle(ctx.key).hardpoint(n).axis(a), c,
                 f"{ctx.key} {n} {a} (ISO 8855)")
                for n in hp.point_names() for a, c in zip(AXES, hp.points[n])]

    @InputMeta("N/mm", name="bushings", many=True)
    def _bushing_rates(self, ctx):
        """Every bushing's rates: the corner file's bushings with this table's over them
        (the loader has merged them into the corner, ``ctx.hp``)."""
        out = []
        for joint, b in ctx.hp.bushings.items():
            for rate, value in zip(RATES, b.rates()):
                meta = input_meta(Bushing.model_fields[rate])
                out.append((paths.axle(ctx.key).bushings[joint][rate], value,
                            meta.what.format(name=f"{ctx.key} {joint}"), meta))
        return out

    @model_validator(mode="after")
    def _one_bar(self):
        if self.bar is not None and self.arb_N_m_per_deg is not None:
            raise ValueError("give arb_N_m_per_deg or [bar], not both")
        return self


class Strut(Strict):
    """``[strut]``: the MacPherson strut of one axle: the spring axis (generated from an
    inclination and an offset, replacing the hardpoint file's spring seats), the rod
    guide and piston for the rod reactions and friction, and the coil/damper packaging.
    Its numbers are inputs ``axle.<axle>.strut.<key>``."""

    #: where its inputs are (see :meth:`input_prefix`)
    input_pattern: ClassVar[str] = "axle.*.strut"

    axle: Literal["front", "rear"] = Field("front", description="the MacPherson axle")
    spring_inclination_deg: Annotated[Num, InputMeta(
        "deg", "spring axis inclination about the top mount (+ lower seat outboard)",
        when="spring_inclination_deg")] = Field(
        None, ge=-45, le=45, description="spring axis about the top mount in the strut's "
        "front view, deg: + swings the lower seat outboard (the axis leans inward at its "
        "top), - inboard; the seats are generated from it")
    spring_offset_mm: Annotated[Num, InputMeta(
        "mm", "spring upper seat offset from the top mount (+ outboard)",
        when="spring_inclination_deg", default=0.0)] = Field(
        None, ge=-150, le=150, description="spring upper seat from the top-mount pivot "
        "along the strut's outboard front-view normal, mm (with spring_inclination_deg)")
    guide_below_top_mm: Annotated[Num, InputMeta(
        "mm", "rod guide below the top mount at design")] = Field(
        None, gt=0, le=1500, description="rod guide below the top-mount pivot along the "
        "strut axis at design, mm")
    guide_spacing_mm: Annotated[Num, InputMeta("mm", "rod guide to piston at design")] = \
        Field(None, gt=0, le=1500, description="rod guide to piston at design, mm")
    friction_coefficient: Annotated[Num, InputMeta(
        "-", "rod guide and piston friction coefficient")] = Field(
        None, ge=0, le=1, description="sliding friction of the rod guide and the piston")
    spring_inner_diameter_mm: Annotated[Num, InputMeta("mm", "coil inner diameter")] = \
        Field(None, gt=0, le=600, description="coil inner diameter, mm")
    damper_body_diameter_mm: Annotated[Num, InputMeta("mm", "damper tube outer diameter")] = \
        Field(None, gt=0, le=300, description="damper tube outer diameter, mm")

    def input_prefix(self, ctx) -> str | None:
        """Its inputs are its axle's (none when the study has no such axle)."""
        return paths.axle(self.axle).strut if self.axle in ctx.hps else None

    @InputMeta("mm", "spring seat to seat (the hardpoint file's)")
    def spring_seat_distance_mm(self, ctx):
        if self.spring_inclination_deg is None:
            return ABSENT
        hp = ctx.hps[self.axle]
        return float(np.linalg.norm(hp["spring_lower"] - hp["spring_upper"]))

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
