"""MacPherson strut: a lower A-arm, a strut whose axis (fixed in the knuckle) passes
through the top mount, and a tie rod. Steering axis lca_outer -> strut_top; the spring's
lower seat and the damper are on the strut (the knuckle)."""

from __future__ import annotations

import casadi as ca

from ...geometry.layouts import MACPHERSON
from ..primitives import link, perpendicular_pair, unit
from .base import (SuspensionType, arm_bushing_axis, arm_part_rotation, arm_side, plane_line,
                   tie_rod_closure, tie_rod_indicator)

ARMS = {"lca": ("lca_front", "lca_rear", "lca_outer")}


class MacPherson(SuspensionType):
    layout = MACPHERSON
    branch_names = ("lower arm", "strut", "tie rod")
    rigid_pairs = (ARMS["lca"][:2],)

    def part_rotation(self, C, joint):
        return arm_part_rotation(C, ARMS, joint)

    def bushing_axis(self, P, joint):
        return arm_bushing_axis(P, ARMS, joint)

    def closure(self, C):
        P = C.P
        lo = C.knuckle(P["lca_outer"])
        # strut axis (fixed in the knuckle) passes through the top mount
        k0 = unit(P["strut_top"] - P["strut_lower"])
        e1, e2 = perpendicular_pair(k0)
        d = C.body("strut_top") - C.knuckle(P["strut_lower"])
        return [link(lo, C.body("lca_front"), P["lca_outer"], P["lca_front"]),
                link(lo, C.body("lca_rear"), P["lca_outer"], P["lca_rear"]),
                ca.dot(d, C.R @ e1), ca.dot(d, C.R @ e2),
                tie_rod_closure(C)]

    def steering_axis(self, C):
        return C.knuckle(C.P["lca_outer"]), C.P["strut_top"]

    def damper_ends(self, C):
        return C.P["strut_top"], C.knuckle(C.P["strut_lower"])

    def moving_points(self, C):
        return {"lca_outer": C.knuckle(C.P["lca_outer"]),
                "strut_lower": C.knuckle(C.P["strut_lower"])}

    def branch_indicators(self, C):
        P = C.P
        lo, up = self.steering_axis(C)
        axis = C.R @ unit(P["strut_top"] - P["strut_lower"])
        return [arm_side(P["lca_front"], P["lca_rear"], lo),
                ca.dot(P["strut_top"] - C.knuckle(P["strut_lower"]), axis),
                tie_rod_indicator(C, lo, up)]

    def front_view_pole(self, C, G, Rphi, x_w):
        P = C.P
        lo = G(C.knuckle(P["lca_outer"]))
        lower = plane_line(G(P["lca_front"]), G(P["lca_rear"]), lo, x_w)
        # perpendicular to the strut through the top mount
        top = G(P["strut_top"])
        d = Rphi @ (P["strut_top"] - C.knuckle(P["strut_lower"]))
        upper = ca.vertcat(d[1], d[2], -(d[1] * top[1] + d[2] * top[2]))
        return ca.cross(lower, upper)
