"""Vector math every suspension type and the corner template share: unit vectors, the
skew matrix, rotations (Cayley and Rodrigues), the link-length residual.

Every function takes CasADi SX (or numbers) and returns SX, so the same expressions serve
the numeric solver and, with hardpoints as decision variables, the optimiser. It imports
nothing of suspopt: the types (:mod:`.types`) and the template (:mod:`.templates`) both
build on it.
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


def frame_of(a, b, c):
    """Orthonormal frame (columns) of the triangle a, b, c: along a-b, then toward c."""
    e1 = unit(b - a)
    r = c - a
    e2 = unit(r - ca.dot(r, e1) * e1)
    return ca.horzcat(e1, e2, ca.cross(e1, e2))


def triangle_rotation(a0, b0, c0, a, b, c):
    """Rotation carrying the rigid triangle a0, b0, c0 to a, b, c."""
    return frame_of(a, b, c) @ frame_of(a0, b0, c0).T


def rotation_vector(R):
    """Small-angle rotation vector of R: twice its Cayley vector, vee(R - R^T)/(1 + tr R),
    the angle-times-axis to third order (2 tan(theta/2) for theta), rational in R."""
    return 2.0 * ca.vertcat(R[2, 1] - R[1, 2], R[0, 2] - R[2, 0],
                            R[1, 0] - R[0, 1]) / (1.0 + R[0, 0] + R[1, 1] + R[2, 2])
