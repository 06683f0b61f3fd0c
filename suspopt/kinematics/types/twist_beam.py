"""Twist beam: two trailing arms, each on one body bushing (``arm_pivot``), joined by a
crossbeam that twists about its shear-centre axis, the transverse line through
``twist_center``. Both corners move together: the closure involves the other wheel's
travel (the model's input ``w``, the other wheel's travel minus this one's).

Assumptions (the rigid-beam idealisation):

* the arms and the beam are rigid in bending; the beam is torsionally free about its
  twist axis; a bushing at ``arm_pivot`` (:mod:`..compliance`) translates the arm, its
  rotation stays the rigid beam's;
* symmetric travel turns both arms about the bushing line (through both ``arm_pivot``
  points, transverse for a symmetric axle): no camber or toe change to the body;
* opposite travel turns each arm about its own line from its bushing to the point T0
  where the twist axis crosses the centre plane, (twist_center.x, 0, twist_center.z);
* a combination is one rotation about the bushing whose Cayley vector is the sum of the
  two parts, ``beta_s * e_bushing + beta_a * e_twist``: exact for purely symmetric and
  purely opposite travel, the superposition of the two to first order in between; the
  other arm's is ``beta_s * e_bushing - beta_a * e_twist`` (this one's mirror image).

Not steered: no steering axis. The roll centre is the front-view pole of the roll
(opposite-travel) motion: the kinematic one from both corners' opposite-travel
contact-point velocities, the geometric one from the twist lines pierced at the wheel
centre.
"""

from __future__ import annotations

import casadi as ca

from ...geometry.layouts import TWIST_BEAM
from ..primitives import EY, cayley, unit
from .base import SuspensionType, arm_angle_indicator, axis_pierce


def twist_point(P):
    """T0: where the twist axis (transverse, through twist_center) meets y = 0."""
    tc = P["twist_center"]
    return ca.vertcat(tc[0], 0.0, tc[2])


class TwistBeam(SuspensionType):
    layout = TWIST_BEAM
    branch_names = ("trailing arm",)
    steered = False
    coupled = True
    has_steering_axis = False

    @property
    def undefined(self):
        why = ("symmetric travel turns the arm about the transverse bushing line: no "
               "front-view rotation (instant centre at infinity)")
        return {**super().undefined, "fvsa_mm": why, "fvic_height_mm": why}

    def axes(self, P):
        """(bushing-line direction, twist-line direction, their common normal)."""
        e_s = EY
        e_a = unit(twist_point(P) - P["arm_pivot"])
        return e_s, e_a, unit(ca.cross(e_s, e_a))

    def closure(self, C):
        P = C.P
        B = P["arm_pivot"]
        e_s, e_a, n = self.axes(P)
        fixed = C.knuckle(B) - C.body("arm_pivot")   # the arm turns about its bushing
        arm = ca.norm_2(C.c - B)                     # scales the rotation rows to mm
        # the rotation's parts along the bushing and twist lines (Gram system)
        k = ca.dot(e_s, e_a)
        gs, ga = ca.dot(C.g, e_s), ca.dot(C.g, e_a)
        beta_s, beta_a = (gs - k * ga) / (1 - k * k), (ga - k * gs) / (1 - k * k)
        # the other arm, as this corner's mirror image: opposite part reversed
        R_other = cayley(beta_s * e_s - beta_a * e_a)
        t_other = (B - C.c) - R_other @ (B - C.c)
        return [fixed[0], fixed[1], fixed[2],
                arm * ca.dot(C.g, n),                 # no rotation outside the two lines
                t_other[2] - (C.t[2] + C.w)]          # the other wheel's travel

    def moving_points(self, C):
        return {"beam_outer": C.knuckle(C.P["beam_outer"])}

    def part_rotation(self, C, joint):
        return C.R                               # the arm is the wheel carrier

    def bushing_axis(self, P, joint):
        return self.axes(P)[0]                   # the bushing line

    def branch_indicators(self, C):
        return [arm_angle_indicator(C, C.P["arm_pivot"])]

    def front_view_pole(self, C, G, Rphi, x_w):
        # the opposite-travel (roll) line of this arm, as it lies at C's pose
        B = C.P["arm_pivot"]
        T = C.knuckle(twist_point(C.P))
        return axis_pierce(G(B), G(T), x_w)
