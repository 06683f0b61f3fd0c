"""Results a chassis engineer would call suspicious: one warning line each.

The input is valid and the kinematics solved, but a design-position metric is outside
what real suspensions have, which usually means a point typed in the wrong place (a
spring seat on the wrong arm, a pivot axis through the ball joint, a swapped
coordinate). These are warnings, not errors: the command still succeeds.
"""

from __future__ import annotations

import math

#: metric -> (lowest, highest unsuspicious value, what a value outside usually means)
RANGES: dict[str, tuple[float, float, str]] = {
    "spring_mr": (0.2, 1.5, "is the spring seat on the right part, away from its pivot axis?"),
    "damper_mr": (0.2, 1.5, "is the damper seat on the right part, away from its pivot axis?"),
    "wheel_rate_N_per_mm": (0.0, 1000.0, "check the spring rate, free length and seats"),
    "camber_deg": (-10.0, 10.0, "check the spindle and wheel-centre points"),
    "toe_deg": (-5.0, 5.0, "check the tie-rod points and the spindle"),
    "kpi_deg": (0.0, 25.0, "check the ball joints (or strut top) and the side"),
    "caster_deg": (-5.0, 15.0, "check the ball joints' x (and the frame)"),
    "rc_height_mm": (-150.0, math.inf, "check the arm pivots' heights"),
}


def suspicious(design: dict[str, float], wheel_center_height_mm: float | None = None
               ) -> list[str]:
    """One line per suspicious design metric: its name, value and the expected range.

    ``wheel_center_height_mm`` (above the ground) caps the roll centre: one above the
    wheel centre is a geometry no car is built with. Undefined (NaN/inf) metrics are
    explained elsewhere (:mod:`.reasons`) and not repeated here.
    """
    out = []
    for name, (lo, hi, hint) in RANGES.items():
        v = design.get(name)
        if name == "rc_height_mm" and wheel_center_height_mm is not None:
            hi = wheel_center_height_mm
        if v is None or not math.isfinite(v) or lo <= v <= hi:
            continue
        expected = f"{lo:g} to {hi:.4g}" if math.isfinite(hi) else f"at least {lo:g}"
        if name == "rc_height_mm" and math.isfinite(hi):
            expected += " (the wheel-centre height)"
        out.append(f"{name} = {v:.4g} at the design position is outside the plausible "
                   f"{expected}: {hint}")
    return out


def design_warnings(hp, design: dict[str, float]) -> list[str]:
    """:func:`suspicious` for hardpoint set ``hp`` (its wheel-centre height above the
    design ground plane caps the roll centre)."""
    return suspicious(design, float(hp["wheel_center"][2]) - design["contact_point_z_mm"])
