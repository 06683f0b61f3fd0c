"""Spring-axis design of a MacPherson strut: seats from an inclination and an offset.

Sign convention (seed 003: "negative toward the outside of the car, positive toward
the inside"). The inclination ``beta`` turns the spring axis about the top mount in the
strut's front-view plane (the plane of the strut axis and the lateral direction);
``beta > 0`` swings the spring's **lower seat outboard**, toward the wheel, so that the
spring axis leans **inward** at its top relative to the strut axis; ``beta < 0`` swings
it inboard. The offset ``e`` moves the spring's upper seat from the top-mount pivot
along the front-view normal of the strut axis, ``e > 0`` outboard: the eccentricity a
designer adds when the inclined coil would touch the damper body.

With ``u`` the strut axis (up), ``e1`` its outboard front-view normal:

    upper = strut_top + e * e1
    lower = upper + L * (-cos(beta) * u + sin(beta) * e1)

``L`` the seat-to-seat distance (the spring's installed length at design). The
packaging check: the damper body (diameter ``d_body``, on the strut axis from the rod
guide down past the lower seat) must stay inside the coil (inner diameter ``d_in``);
the clearance is ``d_in / 2 - d_body / 2 - (distance of the spring axis from the strut
axis)``, taken at both ends of the length where the coil surrounds the body (the lower
seat and the rod-guide level): the distance between two lines is convex along either,
so the ends bound it. All functions take CasADi symbols or floats (angles in deg,
lengths in mm).
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

from ..errors import InputError
from .strut import strut_frame

RAD = math.pi / 180.0


def _given(**args) -> None:
    """Numeric arguments (floats, arrays, CasADi numbers) must be finite: a missing value
    (None, NaN) is an InputError naming it. Symbols pass."""
    for name, v in args.items():
        if isinstance(v, (ca.SX, ca.MX)):
            continue
        if v is None:
            raise InputError("missing: the spring-axis geometry needs it", key=name)
        a = np.asarray(v.full() if isinstance(v, ca.DM) else v, float)
        if not np.all(np.isfinite(a)):
            raise InputError(f"not a finite number ({a.ravel().tolist()})", key=name)


def inclined_spring_seats(strut_top, strut_lower, side_sign, beta_deg, offset_mm,
                          seat_distance_mm):
    """(spring_upper, spring_lower) positions (mm) for an inclination (deg) and offset."""
    _given(strut_top=strut_top, strut_lower=strut_lower, beta_deg=beta_deg,
           offset_mm=offset_mm, seat_distance_mm=seat_distance_mm)
    u, e1, _ = strut_frame(strut_top, strut_lower, side_sign)
    upper = strut_top + offset_mm * e1
    b = beta_deg * RAD
    return upper, upper + seat_distance_mm * (-ca.cos(b) * u + ca.sin(b) * e1)


def spring_axis_angles(strut_top, strut_lower, spring_upper, spring_lower, side_sign):
    """(beta_deg, offset_mm, out_of_plane_deg) of given seats, the inverse of
    :func:`inclined_spring_seats`: beta in the front-view plane, the upper seat's offset
    along the outboard normal, and the axis' lean out of that plane (about fore-aft)."""
    _given(strut_top=strut_top, strut_lower=strut_lower, spring_upper=spring_upper,
           spring_lower=spring_lower)
    u, e1, e2 = strut_frame(strut_top, strut_lower, side_sign)
    d = spring_lower - spring_upper
    beta = ca.atan2(ca.dot(d, e1), -ca.dot(d, u)) / RAD
    lean = ca.atan2(ca.dot(d, e2), -ca.dot(d, u)) / RAD
    return beta, ca.dot(spring_upper - strut_top, e1), lean


def _axis_distance(X, top, u):
    r = X - top
    return ca.norm_2(r - ca.dot(r, u) * u)


def spring_clearance(strut_top, strut_lower, spring_upper, spring_lower, side_sign,
                     spring_inner_diameter_mm, damper_body_diameter_mm,
                     guide_below_top_mm):
    """Radial clearance (mm) between the coil's inside and the damper body at the two
    ends of their overlap: ``(at the lower seat, at the rod guide)``; negative = clash.
    The guide level is ``guide_below_top_mm`` down the strut axis from the top mount
    (clipped to the spring's length)."""
    _given(strut_top=strut_top, strut_lower=strut_lower, spring_upper=spring_upper,
           spring_lower=spring_lower, spring_inner_diameter_mm=spring_inner_diameter_mm,
           damper_body_diameter_mm=damper_body_diameter_mm,
           guide_below_top_mm=guide_below_top_mm)
    u, _, _ = strut_frame(strut_top, strut_lower, side_sign)
    room = 0.5 * (spring_inner_diameter_mm - damper_body_diameter_mm)
    d = spring_lower - spring_upper
    depth = -ca.dot(d, u)                    # axial extent of the spring
    t = ca.fmin(ca.fmax((guide_below_top_mm + ca.dot(spring_upper - strut_top, u)) / depth,
                        0.0), 1.0)
    at_guide = spring_upper + t * d
    return (room - _axis_distance(spring_lower, strut_top, u),
            room - _axis_distance(at_guide, strut_top, u))
