"""MacPherson strut force balance (3D) at a solved kinematic position.

The free body is the strut assembly: knuckle, wheel, strut tube and damper rod, with
the unsprung mass lumped at the wheel centre. Forces on it (ISO 8855 axes, N, points
in mm):

* the tyre at the contact point (``F_cp``: vertical load, cornering force, braking
  force of outboard brakes) and at the wheel centre (``F_wc``: drive force, braking
  force of inboard brakes, the unsprung weight and its d'Alembert inertia force);
* the lower ball joint ``F_B``: the lower arm is massless, carries no spring and
  pivots on the body about its two inner points, so its moment about the pivot axis is
  zero and ``F_B`` lies in the plane of the pivot axis and the ball joint (2 unknowns);
* the tie rod, a two-force member: tension ``f_T`` along it (1 unknown);
* the coil spring along its own axis, from the upper seat (on the body) to the lower
  seat (on the strut tube): compression ``f_S`` (1 unknown). The seats may be offset
  and inclined from the strut axis;
* the top mount, a spherical joint at ``strut_top`` carrying the damper rod. At rest
  the damper force is zero, so the rod's load at the top mount is normal to the strut
  axis: ``F_D = d1 e1 + d2 e2`` (2 unknowns), ``e1`` the front-view normal pointing
  outboard, ``e2 = u x e1``. This is the **side load** of the damper rod: the top-mount
  force normal to the strut axis less the spring's share.

Six unknowns, six equations (forces and moments): one linear solve, written in CasADi
so the side load is differentiable in the hardpoints, the spring seats and the pose.
The rod is then a beam loaded by ``F_D`` at the top mount and held at the rod guide
(distance ``l1`` below the top mount) and at the piston (``l2`` below the guide):
``R_A = -F_D (l1 + l2) / l2`` at the guide, ``R_B = F_D l1 / l2`` at the piston, and the
sliding friction they cause is ``mu (|R_A| + |R_B|)`` (:func:`rod_reactions`).

The axial load of the lower arm's pivot axis is shared by its two pivots in a ratio
that rigid pivots leave undetermined (the bushings' axial rates decide it); it is
split equally here, the components normal to the axis are exact.
"""

from __future__ import annotations

import casadi as ca

from ..kinematics.metrics import contact_point
from ..kinematics.primitives import EY, unit

#: moment rows are divided by this lever (mm) so that both halves of the system are in N
MOMENT_SCALE_MM = 1000.0
#: names of the six unknowns, in the order of the linear system
UNKNOWNS = ("ball_in_axis_N", "ball_in_plane_N", "tierod_tension_N",
            "spring_compression_N", "side_load_lateral_N", "side_load_longitudinal_N")


def strut_frame(strut_top, strut_lower, side_sign):
    """Unit vectors (u, e1, e2): u along the strut axis up to the top mount, e1 normal
    to it in the front-view plane pointing outboard, e2 = u x e1 (about rearward on a
    left corner, forward on a right one)."""
    u = unit(strut_top - strut_lower)
    out = side_sign * EY
    e1 = unit(out - ca.dot(out, u) * u)
    return u, e1, ca.cross(u, e1)


def _wrench(force, at, ref):
    return ca.vertcat(force, ca.cross(at - ref, force) / MOMENT_SCALE_MM)


def strut_balance(pts: dict, F_cp, F_wc, side_sign) -> dict:
    """Solve the strut assembly's static equilibrium.

    ``pts`` holds current positions (mm, ISO 8855) of ``contact_point``,
    ``wheel_center``, ``lca_outer``, ``lca_front``, ``lca_rear``, ``tierod_outer``,
    ``tierod_inner``, ``spring_upper``, ``spring_lower``, ``strut_top`` and
    ``strut_lower``; ``F_cp`` and ``F_wc`` (N) the external forces at the contact point
    and the wheel centre; ``side_sign`` +1 for a left corner, -1 for a right one.

    Returns a dict of CasADi expressions: the unknowns (:data:`UNKNOWNS`), and the
    force vectors (N, on the strut assembly unless said otherwise) ``ball_joint``,
    ``tierod``, ``spring``, ``rod_top`` (= F_D, the side load vector), ``top_mount``
    (everything the body gives the strut and spring at the tower: F_D plus the spring's
    force on its upper seat), ``lca_front_pivot``, ``lca_rear_pivot`` (on the arm from
    the body), and ``residual`` (6: the equilibrium of every force, for checks).
    """
    B, Af, Ar = pts["lca_outer"], pts["lca_front"], pts["lca_rear"]
    a = unit(Ar - Af)
    rB = B - Af
    r_hat = unit(rB - ca.dot(rB, a) * a)
    t_hat = unit(pts["tierod_inner"] - pts["tierod_outer"])
    s_hat = unit(pts["spring_lower"] - pts["spring_upper"])
    u, e1, e2 = strut_frame(pts["strut_top"], pts["strut_lower"], side_sign)
    D = pts["strut_top"]
    ref = B
    cols = [_wrench(a, B, ref), _wrench(r_hat, B, ref),
            _wrench(t_hat, pts["tierod_outer"], ref),
            _wrench(s_hat, pts["spring_lower"], ref),
            _wrench(e1, D, ref), _wrench(e2, D, ref)]
    A = ca.horzcat(*cols)
    w_ext = _wrench(F_cp, pts["contact_point"], ref) + _wrench(F_wc, pts["wheel_center"], ref)
    x = ca.solve(A, -w_ext)
    b1, b2, fT, fS, d1, d2 = (x[i] for i in range(6))
    F_B = b1 * a + b2 * r_hat
    F_D = d1 * e1 + d2 * e2
    F_T = fT * t_hat
    F_S = fS * s_hat
    # the lower arm: -F_B at the ball joint, pivot reactions from the body
    M = ca.cross(rB, F_B)                           # = (Ar - Af) x R_rear_normal
    L = ca.norm_2(Ar - Af)
    R_rear_n = ca.cross(M, a) / L
    R_front_n = (F_B - ca.dot(F_B, a) * a) - R_rear_n
    axial = 0.5 * ca.dot(F_B, a) * a
    out = {name: x[i] for i, name in enumerate(UNKNOWNS)}
    out.update({
        "ball_joint": F_B, "tierod": F_T, "spring": F_S, "rod_top": F_D,
        "top_mount": F_D + F_S, "lca_front_pivot": R_front_n + axial,
        "lca_rear_pivot": R_rear_n + axial, "strut_axis": u,
        "residual": A @ x + w_ext,
    })
    return out


def rod_reactions(F_D, l1, l2):
    """Rod guide and piston reactions on the rod (N): ``(R_A, R_B)``.

    ``F_D`` (N, normal to the rod: a vector, or its magnitude) acts at the top mount;
    the guide is ``l1`` (mm) below it, the piston ``l2`` (mm) below the guide. Force and
    moment balance of the rod: ``R_A = -F_D (l1 + l2) / l2``, ``R_B = F_D l1 / l2``."""
    return -F_D * (l1 + l2) / l2, F_D * l1 / l2


def rod_friction(side_load, l1, l2, mu):
    """Sliding friction (N) of guide and piston, ``mu (|R_A| + |R_B|)``, for a side load
    magnitude (N) and spacings ``0 < l1, l2`` (mm): ``mu F (2 l1 + l2) / l2``."""
    R_A, R_B = rod_reactions(side_load, l1, l2)
    return mu * (R_B - R_A)


def guide_piston_spacing(damper_length, damper_length_design, guide_below_top_design,
                         guide_spacing_design):
    """(l1, l2) in mm at a damper length (mm, top mount to ``strut_lower``).

    The guide is fixed to the tube and the piston to the rod: a compression c of the
    strut moves the guide c closer to the top mount and c farther from the piston."""
    c = damper_length_design - damper_length
    return guide_below_top_design - c, guide_spacing_design + c


def corner_positions(model, q, p) -> dict:
    """Current positions (mm) of the points :func:`strut_balance` needs, from the
    kinematic model at pose ``q`` (zero rack) with parameters ``p``; the contact point
    is the wheel centre plus the loaded radius down the wheel plane."""
    P, V = model.layout.unpack(p)
    mv = model.moving_points_expr(q, 0.0, p)
    wc = mv["wheel_center"]
    cp = contact_point(wc, unit(mv["spindle"] - wc), V["loaded_radius_mm"])
    return {"contact_point": cp, "wheel_center": wc, "lca_outer": mv["lca_outer"],
            "lca_front": P["lca_front"], "lca_rear": P["lca_rear"],
            "tierod_outer": mv["tierod_outer"], "tierod_inner": mv["tierod_inner"],
            "spring_upper": P["spring_upper"], "spring_lower": mv["spring_lower"],
            "strut_top": P["strut_top"], "strut_lower": mv["strut_lower"]}
