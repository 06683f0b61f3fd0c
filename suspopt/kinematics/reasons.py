"""Why a metric is undefined (NaN or infinite) for a given corner and position."""

from __future__ import annotations

import math

from ..geometry import HardpointSet
from .types import suspension_type


def never_defined(hp: HardpointSet) -> dict[str, str]:
    """Metric -> why this corner never has it, at any position or geometry: its type's
    (a steering axis on a trailing arm, ...) and its axle's (anti-dive on a rear axle)."""
    out = dict(suspension_type(hp.type).never)
    if hp.suspension.axle == "front":
        out["anti_squat_pct"] = ("anti-squat is a rear-axle metric (front: anti_lift_pct "
                                 "under traction)")
    else:
        out["anti_dive_pct"] = ("anti-dive is a front-axle metric (rear: anti_lift_pct "
                                "under braking)")
    return out


def undefined_reasons(hp: HardpointSet, values: dict[str, float]) -> dict[str, str]:
    """Reason for each non-finite metric value in ``values`` (a design-position dict)."""
    v = hp.vehicle
    by_type = {**suspension_type(hp.type).undefined, **never_defined(hp)}
    out = {}
    for name, val in values.items():
        if val is None or math.isfinite(val):
            continue
        if name in by_type:
            why = by_type[name]
        elif name.startswith("anti_"):
            if v.wheelbase_mm is None or v.cg_height_mm is None:
                why = "needs [vehicle] wheelbase_mm and cg_height_mm"
            else:
                why = "side-view instant centre at infinity"
        elif name == "wheel_rate_N_per_mm":
            why = "needs [spring] rate_N_per_mm"
        elif name == "steering_ratio":
            why = "needs [vehicle] c_factor_mm_per_rev" if v.c_factor_mm_per_rev is None \
                else "the rack does not steer the wheel"
        elif name in ("fvsa_mm", "fvic_height_mm"):
            why = "front-view instant centre at infinity (links parallel in front view)"
        elif name in ("svsa_mm", "svic_height_mm"):
            why = "side-view instant centre at infinity (no pitch rotation in bump)"
        elif name in ("ackermann_pct", "turning_circle_m"):
            why = "needs a rack sweep with non-zero rack travel and [vehicle] wheelbase_mm"
        elif name == "rc_height_geometric_mm":
            why = "link lines do not intersect the contact-point line"
        else:
            why = "undefined at this position"
        out[name] = why
    return out
