"""Double wishbone (short-long arm): two A-arms, each on a revolute pivot axis with an
outer ball joint, and a tie rod. Steering axis lca_outer -> uca_outer."""

from __future__ import annotations

from ...geometry.layouts import DOUBLE_WISHBONE
from ..primitives import arm_rotation, link
from .base import (SuspensionType, arm_bushing_axis, arm_part_rotation, arm_side, plane_line,
                   tie_rod_closure, tie_rod_indicator)

ARMS = {"lca": ("lca_front", "lca_rear", "lca_outer"),
        "uca": ("uca_front", "uca_rear", "uca_outer")}


class DoubleWishbone(SuspensionType):
    layout = DOUBLE_WISHBONE
    branch_names = ("lower arm", "upper arm", "tie rod")
    rigid_pairs = tuple(pts[:2] for pts in ARMS.values())

    def part_rotation(self, C, joint):
        return arm_part_rotation(C, ARMS, joint)

    def bushing_axis(self, P, joint):
        return arm_bushing_axis(P, ARMS, joint)

    def closure(self, C):
        P = C.P
        lo, uo = C.knuckle(P["lca_outer"]), C.knuckle(P["uca_outer"])
        return [link(lo, C.body("lca_front"), P["lca_outer"], P["lca_front"]),
                link(lo, C.body("lca_rear"), P["lca_outer"], P["lca_rear"]),
                link(uo, C.body("uca_front"), P["uca_outer"], P["uca_front"]),
                link(uo, C.body("uca_rear"), P["uca_outer"], P["uca_rear"]),
                tie_rod_closure(C)]

    def steering_axis(self, C):
        return C.knuckle(C.P["lca_outer"]), C.knuckle(C.P["uca_outer"])

    def carried(self, C, X, body):
        if body == "knuckle":
            return C.knuckle(X)
        P = C.P
        f, r, o = ARMS[body]
        if C.bushed(f) or C.bushed(r):          # the arm as its bushed pivots hold it
            return C.body(f) + arm_part_rotation(C, ARMS, f) @ (X - P[f])
        Ra = arm_rotation(P[f], P[r], P[o], C.knuckle(P[o]))
        return P[f] + Ra @ (X - P[f])

    def moving_points(self, C):
        return {"lca_outer": C.knuckle(C.P["lca_outer"]),
                "uca_outer": C.knuckle(C.P["uca_outer"])}

    def branch_indicators(self, C):
        P = C.P
        lo, up = self.steering_axis(C)
        return [arm_side(P["lca_front"], P["lca_rear"], lo),
                arm_side(P["uca_front"], P["uca_rear"], up),
                tie_rod_indicator(C, lo, up)]

    def front_view_pole(self, C, G, Rphi, x_w):
        import casadi as ca

        P = C.P
        lo, up = (G(p) for p in self.steering_axis(C))
        lower = plane_line(G(P["lca_front"]), G(P["lca_rear"]), lo, x_w)
        upper = plane_line(G(P["uca_front"]), G(P["uca_rear"]), up, x_w)
        return ca.cross(lower, upper)
