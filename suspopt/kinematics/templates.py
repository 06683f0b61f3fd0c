"""The corner template: the knuckle pose and the pieces every type's constraints use
(the per-type parts are in :mod:`.types`).

The knuckle is a rigid body with pose q = (t, g): translation t of the wheel centre (mm)
and Cayley (Gibbs) rotation parameters g, so that a knuckle point X (design position)
moves to ``c + t + R(g) (X - c)`` with c the design wheel centre. Cayley parameters are
rational in g (no trigonometry, smooth through zero), singular only at a half turn.

Everything here takes CasADi SX (or numbers) and returns SX: the same expressions
serve the numeric solver and, with hardpoints as decision variables, the optimiser. The
shared vector math is in :mod:`.primitives`.
"""

from __future__ import annotations

import casadi as ca

from .primitives import EY, cayley


class Corner:
    """Positions of every moving point of one corner, for pose q, rack travel and
    hardpoints P (a dict name -> SX 3-vector, ISO 8855, design position). What differs
    by type is asked of its type ``stype`` (a :class:`~.types.SuspensionType`); ``w`` is
    the other wheel's travel minus this one's (mm), which only a coupled type (twist
    beam) uses. ``offsets`` (joint -> SX 3-vector, mm) displaces bushed body-side joints
    from their body points (the compliant corner of :mod:`.compliance`); the closure
    reads a body point's current position through :meth:`body`."""

    def __init__(self, stype, P: dict, q, rack, side_sign: float,
                 spring_lower_body: str = "lca", w=0.0, offsets: dict | None = None):
        self.type = stype
        self.P = P
        self.s = side_sign
        self.t = q[0:3]
        self.g = q[3:6]
        self.R = cayley(self.g)
        self.c = P["wheel_center"]
        self.rack = rack
        self.w = w
        self.offsets = offsets or {}
        self.spring_lower_body = self.type.layout.carrier(spring_lower_body)

    def knuckle(self, X):
        return self.c + self.t + self.R @ (X - self.c)

    # moving points -------------------------------------------------------------------
    def lca_outer(self):
        """The lower ball joint (types with a lower arm: double wishbone, MacPherson)."""
        return self.knuckle(self.P["lca_outer"])

    def body(self, name: str):
        """Current position of the body-side joint ``name``: its body point, displaced
        by its bushing's deflection when it has one."""
        d = self.offsets.get(name)
        return self.P[name] if d is None else self.P[name] + d

    def bushed(self, name: str) -> bool:
        return name in self.offsets

    def tierod_inner(self):
        return self.body("tierod_inner") + self.rack * EY

    def steering_axis(self):
        """(lower point, upper point) of the steering axis, current position (None on
        a type without one)."""
        return self.type.steering_axis(self)

    def carried(self, X, body: str):
        """Current position of design point X carried by ``body``."""
        return self.type.carried(self, X, body)

    def moving_points(self) -> dict:
        """Current positions of the points that move (for drawings and checks)."""
        P = self.P
        out = {"wheel_center": self.knuckle(P["wheel_center"]),
               "spindle": self.knuckle(P["spindle"])}
        if self.type.steered:
            out["tierod_outer"] = self.knuckle(P["tierod_outer"])
            out["tierod_inner"] = self.tierod_inner()
        out["spring_lower"] = self.spring_ends()[1]
        out["damper_lower"] = self.damper_ends()[1]
        out.update(self.type.moving_points(self))
        return out

    def spring_ends(self):
        return self.P["spring_upper"], self.carried(self.P["spring_lower"], self.spring_lower_body)

    def damper_ends(self):
        return self.type.damper_ends(self)

    # closure ---------------------------------------------------------------------------
    def closure(self, travel):
        """Six residuals (mm): five linkage closures and the wheel-centre travel."""
        return ca.vertcat(*self.type.closure(self), self.t[2] - travel)

    def branch_indicators(self):
        """Quantities whose signs fix the assembly mode; a sign change along a sweep
        means the solver would have jumped to another branch (or passed a dead point)."""
        return ca.vertcat(*self.type.branch_indicators(self))
