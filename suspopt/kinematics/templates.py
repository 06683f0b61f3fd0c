"""Constraint templates, one per suspension type.

The knuckle is a rigid body with pose q = (t, g): translation t of the wheel centre (mm)
and Cayley (Gibbs) rotation parameters g, so that a knuckle point X (design position)
moves to ``c + t + R(g) (X - c)`` with c the design wheel centre. Cayley parameters are
rational in g (no trigonometry, smooth through zero), singular only at a half turn.

Every function here takes CasADi SX (or numbers) and returns SX: the same expressions
serve the numeric solver and, with hardpoints as decision variables, the optimiser.
"""

from __future__ import annotations

import casadi as ca

EX = ca.DM([1.0, 0.0, 0.0])
EY = ca.DM([0.0, 1.0, 0.0])
EZ = ca.DM([0.0, 0.0, 1.0])


def skew(v):
    return ca.vertcat(ca.horzcat(0, -v[2], v[1]),
                      ca.horzcat(v[2], 0, -v[0]),
                      ca.horzcat(-v[1], v[0], 0))


def cayley(g):
    """Rotation matrix of Cayley parameters g (|g| = tan(angle/2))."""
    S = skew(g)
    return ca.DM.eye(3) + 2.0 / (1.0 + ca.dot(g, g)) * (S + S @ S)


def unit(v):
    return v / ca.norm_2(v)


def rodrigues(axis, angle):
    """Rotation by ``angle`` (rad) about the unit vector ``axis``."""
    K = skew(axis)
    return ca.DM.eye(3) + ca.sin(angle) * K + (1 - ca.cos(angle)) * (K @ K)


def link(a, b, a0, b0):
    """Length-keeping residual (mm) of a link a-b whose design ends are a0-b0.

    (|a-b|^2 - L^2) / (2L) is smooth, equals the length error to first order and
    keeps the Jacobian well scaled.
    """
    L2 = ca.sumsqr(a0 - b0)
    return (ca.sumsqr(a - b) - L2) / (2.0 * ca.sqrt(L2))


def arm_rotation(foot_a, foot_b, outer0, outer):
    """Rotation (3x3) of an arm about its pivot axis foot_a-foot_b that carries the
    outer joint from outer0 to outer (the outer joint is on the arm's circle)."""
    a = unit(foot_b - foot_a)
    r0 = outer0 - foot_a
    r1 = outer - foot_a
    r0p = r0 - ca.dot(r0, a) * a
    r1p = r1 - ca.dot(r1, a) * a
    angle = ca.atan2(ca.dot(ca.cross(r0p, r1p), a), ca.dot(r0p, r1p))
    return rodrigues(a, angle)


def perpendicular_pair(k):
    """Two unit vectors spanning the plane normal to the unit vector k."""
    e1 = unit(ca.cross(k, EX))
    return e1, ca.cross(k, e1)


class Corner:
    """Positions of every moving point of one corner, for pose q, rack travel and
    hardpoints P (a dict name -> SX 3-vector, ISO 8855, design position)."""

    def __init__(self, kind: str, P: dict, q, rack, side_sign: float,
                 spring_lower_body: str = "lca"):
        self.kind = kind
        self.P = P
        self.s = side_sign
        self.t = q[0:3]
        self.g = q[3:6]
        self.R = cayley(self.g)
        self.c = P["wheel_center"]
        self.rack = rack
        self.spring_lower_body = "knuckle" if kind == "macpherson" else spring_lower_body

    def knuckle(self, X):
        return self.c + self.t + self.R @ (X - self.c)

    # moving points -------------------------------------------------------------------
    def lca_outer(self):
        return self.knuckle(self.P["lca_outer"])

    def tierod_inner(self):
        return self.P["tierod_inner"] + self.rack * EY

    def steering_axis(self):
        """(lower point, upper point) of the steering axis, current position."""
        if self.kind == "double_wishbone":
            return self.lca_outer(), self.knuckle(self.P["uca_outer"])
        return self.lca_outer(), self.P["strut_top"]

    def carried(self, X, body: str):
        """Current position of design point X carried by ``body``."""
        P = self.P
        if body == "knuckle":
            return self.knuckle(X)
        arm = {"lca": ("lca_front", "lca_rear", "lca_outer"),
               "uca": ("uca_front", "uca_rear", "uca_outer")}[body]
        Ra = arm_rotation(P[arm[0]], P[arm[1]], P[arm[2]], self.knuckle(P[arm[2]]))
        return P[arm[0]] + Ra @ (X - P[arm[0]])

    def moving_points(self) -> dict:
        """Current positions of the points that move (for drawings and checks)."""
        P = self.P
        out = {"wheel_center": self.knuckle(P["wheel_center"]),
               "spindle": self.knuckle(P["spindle"]),
               "lca_outer": self.lca_outer(),
               "tierod_outer": self.knuckle(P["tierod_outer"]),
               "tierod_inner": self.tierod_inner(),
               "spring_lower": self.spring_ends()[1],
               "damper_lower": self.damper_ends()[1]}
        if self.kind == "double_wishbone":
            out["uca_outer"] = self.knuckle(P["uca_outer"])
        else:
            out["strut_lower"] = self.knuckle(P["strut_lower"])
        return out

    def spring_ends(self):
        return self.P["spring_upper"], self.carried(self.P["spring_lower"], self.spring_lower_body)

    def damper_ends(self):
        P = self.P
        if self.kind == "macpherson":
            return P["strut_top"], self.knuckle(P["strut_lower"])
        if "damper_upper" in P:
            return P["damper_upper"], self.carried(P["damper_lower"], self.spring_lower_body)
        return self.spring_ends()

    # closure ---------------------------------------------------------------------------
    def closure(self, travel):
        """Six residuals (mm): five linkage closures and the wheel-centre travel."""
        P = self.P
        lo = self.lca_outer()
        res = [link(lo, P["lca_front"], P["lca_outer"], P["lca_front"]),
               link(lo, P["lca_rear"], P["lca_outer"], P["lca_rear"])]
        if self.kind == "double_wishbone":
            uo = self.knuckle(P["uca_outer"])
            res += [link(uo, P["uca_front"], P["uca_outer"], P["uca_front"]),
                    link(uo, P["uca_rear"], P["uca_outer"], P["uca_rear"])]
        else:
            # strut axis (fixed in the knuckle) passes through the top mount
            k0 = unit(P["strut_top"] - P["strut_lower"])
            e1, e2 = perpendicular_pair(k0)
            d = P["strut_top"] - self.knuckle(P["strut_lower"])
            res += [ca.dot(d, self.R @ e1), ca.dot(d, self.R @ e2)]
        res.append(link(self.knuckle(P["tierod_outer"]), self.tierod_inner(),
                        P["tierod_outer"], P["tierod_inner"]))
        res.append(self.t[2] - travel)
        return ca.vertcat(*res)

    def branch_indicators(self):
        """Quantities whose signs fix the assembly mode; a sign change along a sweep
        means the solver would have jumped to another branch (or passed a dead point)."""
        P = self.P
        lo = self.lca_outer()
        ind = [_arm_side(P["lca_front"], P["lca_rear"], lo)]
        if self.kind == "double_wishbone":
            ind.append(_arm_side(P["uca_front"], P["uca_rear"], self.knuckle(P["uca_outer"])))
        else:
            axis = self.R @ unit(P["strut_top"] - P["strut_lower"])
            ind.append(ca.dot(P["strut_top"] - self.knuckle(P["strut_lower"]), axis))
        lo_, up_ = self.steering_axis()
        u = unit(up_ - lo_)
        to = self.knuckle(P["tierod_outer"])
        ind.append(ca.dot(ca.cross(u, to - lo_), to - self.tierod_inner()))
        return ca.vertcat(*ind)


def _arm_side(fa, fb, outer):
    """Signed distance of the outer joint across the vertical plane through the arm axis."""
    a = unit(fb - fa)
    n = unit(ca.cross(a, EZ))
    return ca.dot(outer - fa, n)
