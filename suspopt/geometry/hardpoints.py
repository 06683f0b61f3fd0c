"""Hardpoint sets: one suspension corner, its wheel and the vehicle data its metrics need.

Points are held in ISO 8855 (x forward, y left, z up), mm, whatever frame the file used;
``suspension.frame`` remembers the file's frame so that saving writes it back the same way.
"""

from __future__ import annotations

import difflib
from typing import Annotated, Literal

import numpy as np
from pydantic import Field, field_validator

from ..errors import InputError
from ..validation import InputMeta, Strict
from . import names as N
from .bushings import Bushing, axis_in, check_bushings
from .layouts import COINCIDENT_MM, LAYOUTS, PointLayout, unknown_type_message

MAX_COORDINATE_MM = 100_000.0    # 100 m: beyond, a digit or the unit is wrong


class SuspensionInfo(Strict):
    """The ``[suspension]`` table."""

    name: str
    type: str = Field(description="suspension type: a name of "
                                  ":data:`suspopt.geometry.layouts.LAYOUTS`")
    frame: Literal["iso8855", "adams"] = "iso8855"
    side: Literal["left", "right"] = "left"
    axle: Literal["front", "rear"] = "front"
    spring_lower_body: str = Field("lca", description="the part carrying spring_lower "
                                   "(and damper_lower): one of the type's carriers; the "
                                   "default means the type's own default")
    source: str = ""
    notes: str = ""

    @field_validator("type")
    @classmethod
    def _known_type(cls, v):
        if v not in LAYOUTS:
            raise ValueError(unknown_type_message(v))
        return v


#: plausible ranges of the corner's numbers (the study's fields of the same meaning too)
LOADED_RADIUS = (100.0, 800.0, "a loaded tyre radius (mm)")
TYRE_RATE = (20.0, 2000.0, "a tyre vertical rate (N/mm)")
SPRING_RATE = (1.0, 1000.0, "a coil-spring rate (N/mm)")
FREE_LENGTH = (20.0, 1500.0, "a spring free length (mm)")
WHEELBASE = (1000.0, 8000.0, "a wheelbase (mm)")
CG_HEIGHT = (100.0, 3000.0, "a centre-of-gravity height (mm)")
C_FACTOR = (10.0, 200.0, "a rack travel per steering-wheel turn (mm/rev)")


class WheelInfo(Strict):
    """The ``[wheel]`` table."""

    loaded_radius_mm: Annotated[float, InputMeta(
        "mm", plausible=LOADED_RADIUS, param="loaded_radius_mm")] = Field(gt=0)
    tyre_rate_N_per_mm: Annotated[float | None, InputMeta(
        "N/mm", plausible=TYRE_RATE)] = Field(default=None, gt=0)


class SpringInfo(Strict):
    """The optional ``[spring]`` table: coil spring data for the wheel rate."""

    rate_N_per_mm: Annotated[float | None, InputMeta(
        "N/mm", plausible=SPRING_RATE, param="spring_rate_N_per_mm")] = \
        Field(default=None, gt=0)
    free_length_mm: Annotated[float | None, InputMeta(
        "mm", plausible=FREE_LENGTH, param="spring_free_length_mm")] = \
        Field(default=None, gt=0)


class VehicleInfo(Strict):
    """The vehicle data the anti-features and steering metrics of a corner need. A
    study gives them (its ``[vehicle]``, ``[brakes]`` and load states); an old corner
    file's optional ``[vehicle]`` table is still read."""

    wheelbase_mm: Annotated[float | None, InputMeta(
        "mm", plausible=WHEELBASE, param="wheelbase_mm")] = Field(default=None, gt=0)
    cg_height_mm: Annotated[float | None, InputMeta(
        "mm", plausible=CG_HEIGHT, param="cg_height_mm")] = Field(default=None, gt=0)
    brake_front_fraction: Annotated[float, InputMeta(param="brake_front_fraction")] = \
        Field(default=0.65, ge=0, le=1)
    drive_front_fraction: Annotated[float, InputMeta(param="drive_front_fraction")] = \
        Field(default=1.0, ge=0, le=1)
    brakes: Literal["outboard", "inboard"] = "outboard"
    c_factor_mm_per_rev: Annotated[float | None, InputMeta(
        "mm/rev", plausible=C_FACTOR, param="c_factor_mm_per_rev")] = \
        Field(default=None, gt=0)


#: the corner's tables (attributes of a :class:`HardpointSet`) that hold model parameters
PARAM_TABLES = {"wheel": WheelInfo, "vehicle": VehicleInfo, "spring": SpringInfo}


class HardpointSet:
    """One corner's hardpoints (ISO 8855, mm) with its metadata.

    Read one with :func:`suspopt.geometry.io.load_hardpoints` (files and their parsed
    structure are :mod:`.io`'s); the constructor validates everything and raises
    :class:`InputError` on bad data.
    """

    def __init__(self, suspension: SuspensionInfo, wheel: WheelInfo,
                 points: dict[str, np.ndarray], *, spring: SpringInfo | None = None,
                 vehicle: VehicleInfo | None = None,
                 bushings: dict[str, Bushing] | None = None):
        self.suspension = suspension
        self.wheel = wheel
        self.spring = spring or SpringInfo()
        self.vehicle = vehicle or VehicleInfo()
        self.file: str | None = None        # where it was read from, for error messages
        self.imported: str | None = None    # the CSV an [import] table pulled in
        #: its type's point layout (the name resolved once, here)
        self.layout: PointLayout = LAYOUTS[suspension.type]
        self.points = {k: np.asarray(v, dtype=float).copy() for k, v in points.items()}
        for v in self.points.values():
            v.flags.writeable = False
        _validate_points(self)
        #: joint -> its bushing (ISO 8855 axis); a joint not named is rigid
        self.bushings: dict[str, Bushing] = dict(bushings or {})
        check_bushings(self.bushings, self.layout)

    # -- convenience -------------------------------------------------------------------
    @property
    def type(self) -> str:
        return self.suspension.type

    @property
    def spring_carrier(self) -> str:
        """The part carrying ``spring_lower`` (``[suspension] spring_lower_body``
        resolved against the type: MacPherson always the knuckle)."""
        return self.layout.carrier(self.suspension.spring_lower_body)

    @property
    def side_sign(self) -> float:
        """+1 for a left corner (outboard is +y in ISO 8855), -1 for a right one."""
        return 1.0 if self.suspension.side == "left" else -1.0

    @property
    def sources(self) -> tuple[str, ...]:
        """The files it was read from (the TOML, and an imported CSV): a run's inputs."""
        return tuple(f for f in (self.file, self.imported) if f)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.points[name]

    def point_names(self) -> tuple[str, ...]:
        """The kinematically used points, required then optional present, in order."""
        opt = tuple(n for n in self.layout.optional if n in self.points)
        return self.layout.required + opt

    def replace(self, points: dict[str, np.ndarray] | None = None, **meta) -> "HardpointSet":
        """A copy with some points (ISO 8855 mm) and/or metadata tables replaced."""
        new_points = dict(self.points)
        new_points.update(points or {})
        new = HardpointSet(meta.get("suspension", self.suspension), meta.get("wheel", self.wheel),
                           new_points, spring=meta.get("spring", self.spring),
                           vehicle=meta.get("vehicle", self.vehicle),
                           bushings=meta.get("bushings", self.bushings))
        new.file = self.file
        return new

    def mirrored(self) -> "HardpointSet":
        """The opposite corner: every point mirrored in the centre plane y = 0."""
        flip = np.array([1.0, -1.0, 1.0])
        side = "right" if self.suspension.side == "left" else "left"
        return HardpointSet(self.suspension.model_copy(update={"side": side}), self.wheel,
                            {k: v * flip for k, v in self.points.items()},
                            spring=self.spring, vehicle=self.vehicle,
                            bushings={j: axis_in(b, flip) for j, b in self.bushings.items()})

    def __repr__(self) -> str:
        return (f"HardpointSet({self.suspension.name!r}, {self.type}, "
                f"{self.suspension.side}, {len(self.points)} points)")


def _validate_points(hp: HardpointSet) -> None:
    """Check the set is complete, finite and physically plausible."""
    t, lay = hp.type, hp.layout
    for name, v in hp.points.items():
        if v.shape != (3,) or not np.all(np.isfinite(v)):
            raise InputError("coordinates must be three finite numbers", key=f"hardpoints.{name}")
    missing = [n for n in lay.required if n not in hp.points]
    if missing:
        known = set(lay.required) | set(lay.optional)
        extras = [n for n in hp.points if n not in known]
        hints = [f"{close[0]!r} for {m!r}?" for m in missing
                 if (close := difflib.get_close_matches(m, extras, n=1, cutoff=0.75))]
        hint = f" (a typo? {'; '.join(hints)})" if hints else ""
        raise InputError(f"missing point(s) for a {t} corner: {', '.join(missing)}{hint}",
                         key="hardpoints")
    req = np.array([hp.points[n] for n in lay.required])
    span = float(np.linalg.norm(req.max(axis=0) - req.min(axis=0)))
    if span < N.MIN_SPAN_MM:
        raise InputError(f"the points span only {span:.3g} mm: suspopt reads millimetres "
                         "(are they in metres?)", key="hardpoints")
    for a, b in lay.distinct:
        if a in hp.points and b in hp.points:
            d = float(np.linalg.norm(hp.points[a] - hp.points[b]))
            if d < COINCIDENT_MM:
                raise InputError(f"coincides with {b} (distance {d:.2g} mm): the joint "
                                 "pair must define a link or an axis", key=f"hardpoints.{a}")
    if ("damper_upper" in hp.points) != ("damper_lower" in hp.points):
        raise InputError("give both damper_upper and damper_lower, or neither",
                         key="hardpoints")
    wc = hp.points["wheel_center"]
    for name in lay.knuckle:
        d = float(np.linalg.norm(hp.points[name] - wc))
        if d > N.UPRIGHT_REACH_MM:
            raise InputError(
                f"knuckle point is {d:.0f} mm from wheel_center, farther than a plausible "
                f"upright ({N.UPRIGHT_REACH_MM:.0f} mm): the table is inconsistent "
                "(points in different frames or a wrong digit?)", key=f"hardpoints.{name}")
    for upper, lower, why in lay.above:
        if hp.points[upper][2] <= hp.points[lower][2]:
            raise InputError(f"must be above {lower}: {why}", key=f"hardpoints.{upper}")
    if lay.ground_above and wc[2] - hp.wheel.loaded_radius_mm >= hp.points[lay.ground_above][2]:
        raise InputError(f"{hp.wheel.loaded_radius_mm:g} mm puts the ground above the lower "
                         "ball joint (is it in metres?)", key="wheel.loaded_radius_mm")
    inboard = -hp.side_sign * (hp.points["spindle"][1] - wc[1])
    if inboard <= 0:
        raise InputError(f"spindle must be inboard of wheel_center on a {hp.suspension.side} "
                         "corner (check side and frame)", key="hardpoints.spindle")
    for name in lay.body:
        if -hp.side_sign * (hp.points[name][1] - wc[1]) <= 0:
            raise InputError(f"body-side point is outboard of wheel_center on a "
                             f"{hp.suspension.side} corner (check side and frame)",
                             key=f"hardpoints.{name}")
    lay.carrier(hp.suspension.spring_lower_body)
    for check in lay.checks:
        check(hp.points, hp.side_sign)
