"""What every suspension type declares (see :mod:`suspopt.kinematics.types`).

A type's methods receive the :class:`~suspopt.kinematics.templates.Corner` being
built (pose, hardpoints ``C.P``, rack and side) and return CasADi expressions, so one
definition serves the numeric solver and the optimiser.
"""

from __future__ import annotations

from abc import ABC, abstractmethod

import casadi as ca

from ...geometry.layouts import PointLayout
from ..primitives import EZ, link, triangle_rotation, unit

#: metrics of the steering axis (NaN on a type without one)
STEERING_AXIS_METRICS = ("caster_deg", "kpi_deg", "scrub_radius_mm", "mechanical_trail_mm",
                         "kingpin_offset_wc_mm")
#: metrics of the rack and tie rod (NaN on a type that is not steered)
STEERING_METRICS = ("steer_gain_deg_per_mm", "steering_ratio", "tierod_arm_angle_deg",
                    "ackermann_pct", "turning_circle_m")


class SuspensionType(ABC):
    """Base of the registered types: the kinematics of one layout of points. A type
    holds its layout (:attr:`layout`, the data half in :mod:`suspopt.geometry.layouts`)
    and is named after it."""

    layout: PointLayout
    branch_names: tuple[str, ...] = ()
    steered: bool = True       # a tie rod whose inner end the rack moves
    coupled: bool = False      # the closure involves the other corner's travel (``C.w``)

    @property
    def name(self) -> str:
        return self.layout.name

    def __repr__(self) -> str:               # stable: a model's options are digested
        return f"<suspension type {self.name}>"

    @property
    def never(self) -> dict[str, str]:
        """Metric -> why this type never has it (NaN at every position)."""
        out = {}
        if not self.has_steering_axis:
            out.update({m: f"a {self.name} has no steering axis (not steered)"
                        for m in STEERING_AXIS_METRICS})
        if not self.steered:
            out.update({m: f"a {self.name} is not steered (no tie rod or rack)"
                        for m in STEERING_METRICS})
        return out

    @property
    def undefined(self) -> dict[str, str]:
        """Metric -> why it is undefined where it is NaN (reported with the NaN): the
        :attr:`never` ones and those the type's geometry can make undefined."""
        return dict(self.never)

    has_steering_axis = True

    # -- kinematics ----------------------------------------------------------------------
    @abstractmethod
    def closure(self, C) -> list:
        """The five linkage residuals (mm) of corner C; the travel row is the corner's."""

    def steering_axis(self, C):
        """(lower point, upper point) of the steering axis at C's pose, or None."""
        return None

    def carried(self, C, X, body: str):
        """Current position of design point X carried by ``body`` (a layout carrier)."""
        return C.knuckle(X)

    def damper_ends(self, C):
        """(upper, lower) ends of the damper: its own points, else the spring's."""
        P = C.P
        if "damper_upper" in P:
            return P["damper_upper"], self.carried(C, P["damper_lower"], C.spring_lower_body)
        return C.spring_ends()

    def moving_points(self, C) -> dict:
        """Current positions of the type's own moving points (beyond the wheel's)."""
        return {}

    @abstractmethod
    def branch_indicators(self, C) -> list:
        """Quantities whose signs fix the assembly mode (names: :attr:`branch_names`)."""

    # -- bushings (the compliant corner, :mod:`..compliance`) -----------------------------
    #: pairs of body-side joints on one rigid part other than the knuckle (an arm's
    #: pivots): when either is bushed, the pair keeps its design distance
    rigid_pairs: tuple[tuple[str, str], ...] = ()

    def part_rotation(self, C, joint: str):
        """Rotation of the part that the body-side ``joint`` holds (its conical and
        torsional rates act on it), or None at a single-point joint (a link's end, the
        top mount: translational rates only)."""
        return None

    def bushing_axis(self, P, joint: str):
        """Default axis of a bushing at ``joint``: the pivot line of the part it holds,
        else z."""
        return EZ

    def front_view_pole(self, C, G, Rphi, x_w):
        """Homogeneous front-view (y, z, w) point of the instant centre that the
        geometric roll centre construction uses, at the plane x = x_w (ground frame;
        ``G`` maps body to ground positions), or None where the type has none."""
        return None


# -- shared pieces -------------------------------------------------------------------------
def arm_pivots(arms: dict, joint: str):
    """(front pivot, rear pivot, outer joint) of the arm with pivot ``joint``, or None."""
    return next((pts for pts in arms.values() if joint in pts[:2]), None)


def arm_part_rotation(C, arms: dict, joint: str):
    """Rotation of an A-arm (pivots and outer ball joint) from its design triangle."""
    pts = arm_pivots(arms, joint)
    if pts is None:
        return None
    f, r, o = pts
    P = C.P
    return triangle_rotation(P[f], P[r], P[o], C.body(f), C.body(r), C.knuckle(P[o]))


def arm_bushing_axis(P, arms: dict, joint: str):
    pts = arm_pivots(arms, joint)
    return EZ if pts is None else unit(P[pts[1]] - P[pts[0]])


def tie_rod_closure(C):
    P = C.P
    return link(C.knuckle(P["tierod_outer"]), C.tierod_inner(), P["tierod_outer"],
                P["tierod_inner"])


def tie_rod_indicator(C, lo, up):
    """Side of the tie rod relative to the steering arm (toggle at its dead point)."""
    u = unit(up - lo)
    to = C.knuckle(C.P["tierod_outer"])
    return ca.dot(ca.cross(u, to - lo), to - C.tierod_inner())


def arm_side(fa, fb, outer):
    """Signed distance of the outer joint across the vertical plane through the arm axis."""
    a = unit(fb - fa)
    n = unit(ca.cross(a, EZ))
    return ca.dot(outer - fa, n)


def plane_line(a, b, c, x):
    """Homogeneous (y, z) line where the plane through a, b, c meets the plane X = x."""
    n = ca.cross(b - a, c - a)
    return ca.vertcat(n[1], n[2], n[0] * x - ca.dot(n, a))


def axis_pierce(a, b, x):
    """Homogeneous (y, z, w) point where the line a-b meets the plane X = x (at
    infinity, w = 0, when the line is parallel to that plane)."""
    d = b - a
    s = x - a[0]
    return ca.vertcat(a[1] * d[0] + s * d[1], a[2] * d[0] + s * d[2], d[0])


def arm_angle_indicator(C, pivot):
    """Positive while the arm has turned less than a quarter turn from the design."""
    r0 = C.c - pivot
    return ca.dot(C.R @ r0, r0) / ca.sqrt(ca.sumsqr(r0))
