"""Trailing arm: the wheel carrier is one arm turning on a revolute pivot axis through
two body bushings, ``arm_pivot_inner`` and ``arm_pivot_outer``; the axis' inclination
(plan-view sweep, rear-view slope) is whatever those points give. A pure trailing arm
has it transverse: the wheel then keeps its camber and toe to the body in bump, and its
camber to the ground follows body roll.

Assumptions: rigid arm, ideal revolute joint (bushings: :mod:`..compliance`, where a
bushed outer pivot holds the arm in all three directions); the spring,
damper and anti-roll-bar seats are on the arm. Not steered: no steering axis.
"""

from __future__ import annotations

import casadi as ca

from ...geometry.layouts import TRAILING_ARM
from ..primitives import perpendicular_pair, unit
from .base import SuspensionType, arm_angle_indicator, axis_pierce


class TrailingArm(SuspensionType):
    layout = TRAILING_ARM
    branch_names = ("trailing arm",)
    steered = False
    has_steering_axis = False

    @property
    def undefined(self):
        why = ("the pivot axis is transverse: bump turns the arm without front-view "
               "rotation (instant centre at infinity)")
        return {**super().undefined, "fvsa_mm": why, "fvic_height_mm": why}

    def closure(self, C):
        P = C.P
        a, b = P["arm_pivot_inner"], P["arm_pivot_outer"]
        e1, e2 = perpendicular_pair(unit(b - a))
        fixed = C.knuckle(a) - C.body("arm_pivot_inner")   # the inner bushing stays put ...
        slide = C.knuckle(b) - C.body("arm_pivot_outer")   # ... the outer on the axis
        if C.bushed("arm_pivot_outer"):                          # a bushing holds it in all three
            return [fixed[0], fixed[1], fixed[2], slide[0], slide[1], slide[2]]
        return [fixed[0], fixed[1], fixed[2], ca.dot(slide, e1), ca.dot(slide, e2)]

    def moving_points(self, C):
        return {}

    def part_rotation(self, C, joint):
        return C.R                               # the arm is the wheel carrier

    def bushing_axis(self, P, joint):
        return unit(P["arm_pivot_outer"] - P["arm_pivot_inner"])

    def branch_indicators(self, C):
        return [arm_angle_indicator(C, C.P["arm_pivot_inner"])]

    def front_view_pole(self, C, G, Rphi, x_w):
        return axis_pierce(G(C.P["arm_pivot_inner"]), G(C.P["arm_pivot_outer"]), x_w)
