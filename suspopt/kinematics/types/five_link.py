"""Five-link (multilink): five two-force links, ball-jointed at both ends, between the
body and the knuckle; the fifth is the toe link (the tie rod, whose inner end the rack
moves where there is one).

Assumptions: the links are rigid and their joints spherical (a bushing at a link's
inner end lets it move: :mod:`..compliance`);
a link's spin about its own axis does not matter to the knuckle. The virtual steering
axis runs from the lower to the upper link pair's crossing point (the points of
closest approach of the two links' lines, their midpoint where the lines are skew): with
two links meeting at a ball joint this is that joint, as on a double wishbone, and the
geometric roll centre uses each pair's plane through its body ends and that point. A spring
seat on a link moves with the link's smallest rotation about its body end that carries
its design direction to the current one (a two-force link's spin is not defined).
"""

from __future__ import annotations

import casadi as ca

from ...geometry.layouts import FIVE_LINK, FIVE_LINKS
from ..primitives import link, skew, unit
from .base import (STEERING_AXIS_METRICS, SuspensionType, arm_side, plane_line,
                   tie_rod_closure, tie_rod_indicator)


def crossing_point(a0, a1, b0, b1):
    """Midpoint of the common perpendicular of the lines a0-a1 and b0-b1 (their
    intersection when they meet)."""
    u, v, w = a1 - a0, b1 - b0, a0 - b0
    a, b, c, d, e = ca.dot(u, u), ca.dot(u, v), ca.dot(v, v), ca.dot(u, w), ca.dot(v, w)
    den = a * c - b * b
    s, t = (b * e - c * d) / den, (a * e - b * d) / den
    return 0.5 * (a0 + s * u + b0 + t * v)


class FiveLink(SuspensionType):
    layout = FIVE_LINK
    branch_names = ("lower links", "upper links", "toe link")

    @property
    def undefined(self):
        why = "the lower or upper link pair is parallel: no virtual steering axis"
        return {m: why for m in STEERING_AXIS_METRICS + ("tierod_arm_angle_deg",
                                                         "rc_height_geometric_mm")}

    def _ends(self, C, pair):
        inner, outer = FIVE_LINKS[pair]
        return C.P[inner], C.knuckle(C.P[outer])

    def closure(self, C):
        P = C.P
        res = []
        for pair, (inner, outer) in FIVE_LINKS.items():
            if pair == "toe link":
                res.append(tie_rod_closure(C))
            else:
                res.append(link(C.knuckle(P[outer]), C.body(inner), P[outer], P[inner]))
        return res

    def _virtual_joint(self, C, level):
        (f0, f1), (r0, r1) = self._ends(C, f"{level}_front"), self._ends(C, f"{level}_rear")
        return crossing_point(f0, f1, r0, r1)

    def steering_axis(self, C):
        return self._virtual_joint(C, "lower"), self._virtual_joint(C, "upper")

    def carried(self, C, X, body):
        if body == "knuckle":
            return C.knuckle(X)
        inner, outer = FIVE_LINKS[body]
        a0, a = C.P[inner], C.body(inner)          # a bushed body end is displaced
        d0, d1 = unit(C.P[outer] - a0), unit(C.knuckle(C.P[outer]) - a)
        # smallest rotation taking d0 to d1, rational in both (smooth through zero)
        K = skew(ca.cross(d0, d1))
        R = ca.DM.eye(3) + K + (K @ K) / (1.0 + ca.dot(d0, d1))
        return a + R @ (X - a0)

    def moving_points(self, C):
        return {outer: C.knuckle(C.P[outer]) for pair, (_, outer) in FIVE_LINKS.items()}

    def front_view_pole(self, C, G, Rphi, x_w):
        # each link pair's plane through its body ends and its crossing point (a
        # wishbone's plane when the pair meets at a ball joint)
        P = C.P
        lo, up = (G(p) for p in self.steering_axis(C))
        lines = []
        for level, joint in (("lower", lo), ("upper", up)):
            f, r = FIVE_LINKS[f"{level}_front"][0], FIVE_LINKS[f"{level}_rear"][0]
            lines.append(plane_line(G(P[f]), G(P[r]), joint, x_w))
        return ca.cross(*lines)

    def branch_indicators(self, C):
        # the side of each link pair's mean outer joint across the vertical plane through
        # its body ends (on a double-wishbone layout: the arms' own indicators)
        P = C.P
        mids = []
        for level in ("lower", "upper"):
            (fi, fo), (ri, ro) = FIVE_LINKS[f"{level}_front"], FIVE_LINKS[f"{level}_rear"]
            mids.append((P[fi], P[ri], 0.5 * (C.knuckle(P[fo]) + C.knuckle(P[ro]))))
        return [arm_side(*mids[0]), arm_side(*mids[1]),
                tie_rod_indicator(C, mids[0][2], mids[1][2])]
