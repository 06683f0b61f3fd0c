"""Bushings: the elastic joints a corner's body-side points may have instead of rigid ones.

One table per joint, ``[bushings.<joint>]`` in a hardpoint file and
``[axle.<axle>.bushings.<joint>]`` in a study (which overrides the file's key by key):
radial and axial rates (N/mm), conical and torsional rates (N m/deg), and an optional
axis (the file's frame in a hardpoint file, ISO 8855 in a study; default: the pivot
line of the arm the joint holds, else the z axis; see :mod:`suspopt.kinematics.compliance`).
Linear, undamped, no preload. A joint without a table stays rigid.
"""

from __future__ import annotations

import math
from typing import Annotated

import numpy as np
from pydantic import Field, field_validator

from ..errors import InputError
from ..validation import InputMeta, Strict

RADIAL = (10.0, 1.0e6, "a bushing radial rate (N/mm)")
AXIAL = (1.0, 1.0e6, "a bushing axial rate (N/mm)")
ANGULAR = (0.0, 1.0e5, "a bushing conical or torsional rate (N m/deg)")
#: the rates a bushing's table gives, in the order the compliance model takes them
RATES = ("radial_N_per_mm", "axial_N_per_mm", "conical_N_m_per_deg", "torsional_N_m_per_deg")


class Bushing(Strict):
    """``[bushings.<joint>]``: one joint's bushing. A hardpoint file's must give both
    translational rates; a study's table may give any key, over the file's."""

    radial_N_per_mm: Annotated[float | None, InputMeta(
        "N/mm", "bushing {name} radial rate", plausible=RADIAL, rate=True)] = Field(
        None, gt=0, description="normal to the bushing axis, N/mm")
    axial_N_per_mm: Annotated[float | None, InputMeta(
        "N/mm", "bushing {name} axial rate", plausible=AXIAL, rate=True)] = Field(
        None, gt=0, description="along the bushing axis, N/mm")
    conical_N_m_per_deg: Annotated[float | None, InputMeta(
        "N m/deg", "bushing {name} conical rate", plausible=ANGULAR, rate=True,
        default=0.0)] = Field(None, ge=0, description="tilting of the axis (both "
                                                      "directions), N m/deg; default 0")
    torsional_N_m_per_deg: Annotated[float | None, InputMeta(
        "N m/deg", "bushing {name} torsional rate", plausible=ANGULAR, rate=True,
        default=0.0)] = Field(None, ge=0, description="about the axis, N m/deg; default 0")
    axis: list[float] | None = Field(None, description="bushing axis [x, y, z] (the "
                                     "hardpoint file's frame there, ISO 8855 in a study); "
                                     "default: the held arm's pivot line, else z")

    @field_validator("axis")
    @classmethod
    def _axis(cls, v):
        if v is None:
            return v
        if len(v) != 3 or not all(math.isfinite(c) for c in v):
            raise ValueError("axis must be three finite numbers")
        if math.hypot(*v) < 1e-9:
            raise ValueError("axis must not be the zero vector")
        return [float(c) for c in v]

    def over(self, base: "Bushing | None") -> "Bushing":
        """This table's keys over ``base``'s (a study's table over its corner file's)."""
        if base is None:
            return self
        return base.model_copy(update=self.model_dump(exclude_none=True))

    def rates(self) -> tuple[float, float, float, float]:
        """(radial, axial, conical, torsional), the angular ones 0 when not given."""
        return (self.radial_N_per_mm, self.axial_N_per_mm,
                self.conical_N_m_per_deg or 0.0, self.torsional_N_m_per_deg or 0.0)


def check_bushings(bushings: dict[str, Bushing], layout, prefix: str = "bushings") -> None:
    """Every bushing on a body-side joint of the type (a ``PointLayout``), with both
    translational rates, and angular rates only where a part turns on it."""
    body = layout.body
    for joint, b in bushings.items():
        if joint not in body:
            raise InputError(f"a {layout.name} corner has no body-side joint {joint!r} "
                             f"(bushings go on: {', '.join(body)})", key=f"{prefix}.{joint}")
        if joint not in layout.pivots:
            for rate in RATES[2:]:
                if getattr(b, rate):
                    raise InputError(
                        f"{joint} is a single-point joint: a bushing there has only "
                        f"translational rates (angular ones act on the arm pivots: "
                        f"{', '.join(layout.pivots) or 'none on this type'})",
                        key=f"{prefix}.{joint}.{rate}")
        for rate in RATES[:2]:
            if getattr(b, rate) is None:
                raise InputError("missing key: a bushing needs both translational rates "
                                 "(radial_N_per_mm and axial_N_per_mm)",
                                 key=f"{prefix}.{joint}.{rate}")


def axis_in(b: Bushing, signs: np.ndarray) -> Bushing:
    """``b`` with its axis multiplied by ``signs`` (a frame change or a mirror)."""
    if b.axis is None:
        return b
    return b.model_copy(update={"axis": [float(c) for c in np.asarray(b.axis) * signs]})
