"""Point layouts: which hardpoints each suspension type has, and how they must sit.

This is the *data* half of a suspension type (the kinematics half, closure constraints,
steering axis and the rest, lives in :mod:`suspopt.kinematics.types`, one module per
type, each holding its layout from here). It lives in geometry because the hardpoint
loader validates a file before any kinematics exists, and geometry must not import
kinematics; the kinematics registry refuses to load unless it names the same types.

Each :class:`PointLayout` declares the required and optional points, the points rigid
with the wheel carrier (within a plausible upright size of the wheel centre), the
body-side points (inboard of the wheel centre), the point pairs that define a link or an
axis (must not coincide), the parts that may carry the spring's lower seat, ordering
checks, and any checks particular to the type.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from ..errors import InputError

COINCIDENT_MM = 1e-3
DAMPER = ("damper_upper", "damper_lower")
ARB = ("arb_link_lower", "arb_link_upper")
WHEEL = ("wheel_center", "spindle")


@dataclass(frozen=True)
class PointLayout:
    """The points of one suspension type (names as docs/hardpoints.md lists them, ISO 8855 mm)."""

    name: str
    required: tuple[str, ...]
    optional: tuple[str, ...]
    knuckle: tuple[str, ...]            # rigid with the wheel carrier
    body: tuple[str, ...]               # on the body: inboard of wheel_center
    distinct: tuple[tuple[str, str], ...]
    carriers: tuple[str, ...]           # values of spring_lower_body; first = default
    #: (upper, lower, why): ``upper`` must be above ``lower``
    above: tuple[tuple[str, str, str], ...] = ()
    ground_above: str | None = None     # the ground must lie below this point
    checks: tuple[Callable[[dict, float], None], ...] = field(default=())
    summary: str = ""
    #: the body-side joints that hold a part turning on them (an arm's pivots): the
    #: only ones where a bushing's conical and torsional rates act
    pivots: tuple[str, ...] = ()

    def carrier(self, value: str | None) -> str:
        """The part carrying ``spring_lower`` for a ``[suspension] spring_lower_body``
        value (None or the global default "lca" on a type without one: the default)."""
        if value in self.carriers:
            return value
        if value is None or value == "lca":
            return self.carriers[0]
        raise InputError(f"a {self.name} corner carries spring_lower on "
                         f"{' or '.join(repr(c) for c in self.carriers)}, not {value!r}",
                         key="suspension.spring_lower_body")


_STEER_UP = ("the steering axis runs upward from the lower ball joint (check the frame's z "
             "direction)")

COMMON = ("lca_front", "lca_rear", "lca_outer", "tierod_inner", "tierod_outer",
          "wheel_center", "spindle")

DOUBLE_WISHBONE = PointLayout(
    "double_wishbone",
    COMMON + ("uca_front", "uca_rear", "uca_outer", "spring_upper", "spring_lower"),
    DAMPER + ARB,
    knuckle=("lca_outer", "uca_outer", "tierod_outer", "spindle"),
    body=("lca_front", "lca_rear", "tierod_inner", "uca_front", "uca_rear"),
    distinct=(("lca_front", "lca_rear"), ("uca_front", "uca_rear"),
              ("lca_front", "lca_outer"), ("lca_rear", "lca_outer"),
              ("uca_front", "uca_outer"), ("uca_rear", "uca_outer"),
              ("lca_outer", "uca_outer"), ("tierod_inner", "tierod_outer"),
              ("wheel_center", "spindle"), ("spring_upper", "spring_lower"),
              ("damper_upper", "damper_lower")),
    carriers=("lca", "uca", "knuckle"),
    above=(("uca_outer", "lca_outer", _STEER_UP),),
    ground_above="lca_outer",
    summary="two wishbones and a tie rod; steering axis lca_outer -> uca_outer",
    pivots=("lca_front", "lca_rear", "uca_front", "uca_rear"))

MACPHERSON = PointLayout(
    "macpherson",
    COMMON + ("strut_top", "strut_lower", "spring_upper", "spring_lower"),
    ARB,
    knuckle=("lca_outer", "tierod_outer", "spindle", "strut_lower", "spring_lower"),
    body=("lca_front", "lca_rear", "tierod_inner", "strut_top"),
    distinct=(("lca_front", "lca_rear"), ("lca_front", "lca_outer"),
              ("lca_rear", "lca_outer"), ("lca_outer", "strut_top"),
              ("strut_top", "strut_lower"), ("tierod_inner", "tierod_outer"),
              ("wheel_center", "spindle"), ("spring_upper", "spring_lower")),
    carriers=("knuckle",),
    above=(("strut_top", "lca_outer", _STEER_UP),
           ("strut_top", "strut_lower", "the strut axis points up to the top mount")),
    ground_above="lca_outer",
    summary="lower wishbone, strut and tie rod; steering axis lca_outer -> strut_top",
    pivots=("lca_front", "lca_rear"))

#: the five links of a five-link: name -> (body end, knuckle end); the toe link is the
#: tie rod (its inner end moves with the rack where there is one)
FIVE_LINKS = {
    "upper_front": ("upper_front_inner", "upper_front_outer"),
    "upper_rear": ("upper_rear_inner", "upper_rear_outer"),
    "lower_front": ("lower_front_inner", "lower_front_outer"),
    "lower_rear": ("lower_rear_inner", "lower_rear_outer"),
    "toe link": ("tierod_inner", "tierod_outer"),
}


def _distinct_links(points: dict, side_sign: float) -> None:
    """Two links with the same two ends constrain one direction twice: the knuckle is
    then held by four links and moves in two freedoms."""
    names = list(FIVE_LINKS)
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            (a0, a1), (b0, b1) = FIVE_LINKS[a], FIVE_LINKS[b]
            pa = np.array([points[a0], points[a1]])
            for pb in (np.array([points[b0], points[b1]]), np.array([points[b1], points[b0]])):
                d = float(np.max(np.linalg.norm(pa - pb, axis=1)))
                if d < COINCIDENT_MM:
                    raise InputError(
                        f"the {b} link coincides with the {a} link (both ends within "
                        f"{d:.2g} mm): five distinct links must hold the knuckle",
                        key=f"hardpoints.{b0}")


def _upper_links_above(points: dict, side_sign: float) -> None:
    up = 0.5 * (points["upper_front_outer"][2] + points["upper_rear_outer"][2])
    lo = 0.5 * (points["lower_front_outer"][2] + points["lower_rear_outer"][2])
    if up <= lo:
        raise InputError("the upper links' knuckle ends must be above the lower links' on "
                         f"average: {_STEER_UP}", key="hardpoints.upper_front_outer")


FIVE_LINK = PointLayout(
    "five_link",
    tuple(p for ends in FIVE_LINKS.values() for p in ends) + WHEEL
    + ("spring_upper", "spring_lower"),
    DAMPER + ARB,
    knuckle=tuple(e[1] for e in FIVE_LINKS.values()) + ("spindle",),
    body=tuple(e[0] for e in FIVE_LINKS.values()),
    distinct=tuple(FIVE_LINKS.values()) + (("wheel_center", "spindle"),
                                            ("spring_upper", "spring_lower"), DAMPER),
    carriers=("knuckle", "lower_front", "lower_rear", "upper_front", "upper_rear"),
    ground_above="lower_front_outer",
    checks=(_distinct_links, _upper_links_above),
    summary="five two-force links body to knuckle (the fifth the toe link); virtual "
            "steering axis through the lower and upper link pairs' crossing points")

_ARM = ("arm_pivot_inner", "arm_pivot_outer")


def _arm_layout(name: str, summary: str) -> PointLayout:
    return PointLayout(
        name, _ARM + WHEEL + ("spring_upper", "spring_lower"), DAMPER + ARB,
        knuckle=("spindle", "spring_lower"),
        body=_ARM,
        distinct=((_ARM[0], _ARM[1]), ("wheel_center", "spindle"),
                  ("spring_upper", "spring_lower"), DAMPER),
        carriers=("arm",), summary=summary, pivots=_ARM)


TRAILING_ARM = _arm_layout(
    "trailing_arm", "one arm on a revolute pivot axis (transverse for a pure trailing "
    "arm) through arm_pivot_inner and arm_pivot_outer")
SEMI_TRAILING_ARM = _arm_layout(
    "semi_trailing_arm", "one arm on a revolute pivot axis swept (and inclined) in plan "
    "and rear view through arm_pivot_inner and arm_pivot_outer")


def _twist_centre_within_beam(points: dict, side_sign: float) -> None:
    """The twist centre lies on the crossbeam, between the two arms."""
    half_span = side_sign * float(points["beam_outer"][1])
    y = side_sign * float(points["twist_center"][1])
    if half_span <= 0:
        raise InputError("the crossbeam's end must be on this corner's side of the centre "
                         "plane (check side and frame)", key="hardpoints.beam_outer")
    if abs(y) >= half_span:
        raise InputError(f"y = {points['twist_center'][1]:g} mm lies outside the beam's span "
                         f"(the beam runs between y = -{half_span:g} and +{half_span:g} mm, "
                         "from beam_outer to its mirror)", key="hardpoints.twist_center")


TWIST_BEAM = PointLayout(
    "twist_beam",
    ("arm_pivot", "beam_outer", "twist_center") + WHEEL + ("spring_upper", "spring_lower"),
    DAMPER + ARB,
    knuckle=("spindle", "spring_lower", "beam_outer"),
    body=("arm_pivot",),
    distinct=(("arm_pivot", "beam_outer"), ("arm_pivot", "twist_center"),
              ("wheel_center", "spindle"), ("spring_upper", "spring_lower"), DAMPER),
    carriers=("arm",),
    checks=(_twist_centre_within_beam,),
    pivots=("arm_pivot",),
    summary="two trailing arms on one bushing each, joined by a crossbeam that twists "
            "about its shear-centre axis through twist_center")

#: every layout, by type name (the order of the error message listing them)
LAYOUTS: dict[str, PointLayout] = {lay.name: lay for lay in (
    DOUBLE_WISHBONE, MACPHERSON, FIVE_LINK, SEMI_TRAILING_ARM, TRAILING_ARM, TWIST_BEAM)}


def unknown_type_message(name: str) -> str:
    """Why ``name`` is not a suspension type, listing the types."""
    import difflib

    first, *rest = [repr(n) for n in LAYOUTS]
    hint = {"multilink": "five_link", "semi_trailing": "semi_trailing_arm",
            "twist_axle": "twist_beam", "strut": "macpherson", "sla": "double_wishbone"}
    close = hint.get(name) or next(iter(difflib.get_close_matches(name, LAYOUTS, n=1)), None)
    tail = f" (did you mean {close!r}?)" if close else ""
    return (f"Input should be {first} or {rest[0]}, or {', '.join(rest[1:-1])} or "
            f"{rest[-1]}{tail}")
