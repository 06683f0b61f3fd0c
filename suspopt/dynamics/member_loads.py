"""Member loads: the force in every link, joint, bushing and the spring of a corner in the
vehicle under a load case, at the design position (OptimumK's force table).

The corner is :class:`~suspopt.kinematics.compliance.CompliantCorner` with the spring
holding it (``hold="spring"``: its last row keeps the spring at its design length, so the
spring carries the vertical load) and solved by the nonlinear rig
(:class:`~suspopt.kinematics.rig.Rig`) under the load case's tyre and wheel-centre forces
(:func:`~.corner_loads.corner_forces`). Without bushings the pose stays the design one and
the solve is the linear one of the multipliers; with bushings the knuckle moves on them.
Each constraint row's multiplier is its force (a link row's: the tension, N), and a
row's gradient in the knuckle pose, turned into a wrench (force, moment about the wheel
centre), is what it puts on the knuckle; the rows of one joint (an A-arm's ball joint,
the strut's top mount, an arm's pivot) add up to that joint's force.

The table's convention (ISO 8855 body axes, N and N m):

* ``Fx, Fy, Fz``: the force the member exerts on the part named in ``on`` at the point
  ``at``: on the **body** at a body-side point (a link's inner end, an arm pivot, the top
  mount, the spring's upper seat, a bushing), on the **knuckle** at a ball joint.
* ``axial_N``: a link's tension (+) along it; the spring's compression (+, its load); an
  arm pivot's or a bushing's force along its axis (the pivot line; the bushing's axis);
  the top mount's along the strut axis (zero: the damper carries nothing at rest).
  ``radial_N``: the part normal to that axis (the top mount's: the side load).
* a bushing's ``deflection_mm`` (|d|, the joint's displacement from its body point) and
  its axial and radial parts; ``Mx, My, Mz``: the moment its conical and torsional rates
  put on the body, the twist beam's crossbeam moment on the arm (about ``at``), and on a
  five-link link that carries the spring seat the torque about its own axis that its body
  end takes (the seat's model fixes the link's spin, :mod:`~suspopt.kinematics.types.
  five_link`; its bushings react it).

Assumptions: the damper carries nothing (quasi-static); the anti-roll bar is left out,
so the spring carries the whole vertical load (the bar's share depends on the roll). The
two rigid pivots of one part (an A-arm, a trailing arm) share the load along their line
equally: their split is statically indeterminate (the bushings' axial rates decide it),
and the minimum-norm split is the equal one, as :mod:`.strut_bodies` takes; a bushed
pivot's force is its bushing's K d. A twist beam corner holds the other wheel at its
travel (the per-corner model): its crossbeam row is what the beam transmits then.
"""

from __future__ import annotations

from functools import lru_cache

import casadi as ca
import numpy as np

from ..axles import AxleName
from ..geometry.layouts import FIVE_LINKS
from ..kinematics.compliance import CompliantCorner, joints_of, rate_values
from ..kinematics.primitives import rotation_vector, skew
from ..kinematics.rig import Rig
from ..kinematics.templates import Corner
from .corner_loads import corner_forces
from .strut_bodies import contact_point

#: the table's columns, in order
COLUMNS = ("case", "wheel", "member", "kind", "at", "on", "Fx", "Fy", "Fz", "F", "axial_N",
           "radial_N", "Mx", "My", "Mz", "deflection_mm", "deflection_axial_mm",
           "deflection_radial_mm")
KINDS = ("link", "joint", "bushing", "spring", "beam")
N_M = 1e-3                        # N m per N mm
#: singular values below this share of the largest count as zero (the free axial split)
RCOND = 1e-10
#: A-arms of the types that have them: arm -> (front pivot, rear pivot, ball joint)
ARMS = {"double_wishbone": {"lca": ("lca_front", "lca_rear", "lca_outer"),
                            "uca": ("uca_front", "uca_rear", "uca_outer")},
        "macpherson": {"lca": ("lca_front", "lca_rear", "lca_outer")}}
ARM_NAMES = {"lca": "lower", "uca": "upper"}
#: the arm of each closure row of an A-arm type (its legs; None: the tie rod, the strut)
ARM_ROWS = {"double_wishbone": ("lca", "lca", "uca", "uca", None),
            "macpherson": ("lca", "lca", None, None, None)}


def _vee(S):
    return ca.vertcat(S[2, 1], S[0, 2], S[1, 0])


def _wrench_map(C):
    """(3x3) W with the knuckle's angular velocity = W dg/dt (Cayley rates)."""
    R = C.R
    J = ca.jacobian(ca.vec(R), C.g)
    return ca.horzcat(*(_vee(ca.reshape(J[:, k], 3, 3) @ R.T) for k in range(3)))


def _to_wrench(Q, W):
    """A generalised force on the knuckle pose (t, g) as (force, moment about the current
    wheel centre): Q_t = F, Q_g = W^T M."""
    return ca.vertcat(Q[0:3], ca.solve(W.T, Q[3:6]))


@lru_cache(maxsize=32)
def _function(model, joints) -> tuple[ca.Function, list[str], list[str]]:
    """The corner's pieces at a solved state y = (x, nu): each row's wrench on the knuckle
    per unit multiplier (6 x m), each rotational bushing's wrench on the knuckle and its
    moment on the body, the current points, the bushings' axes."""
    cc = CompliantCorner(model, joints, "spring")
    o, typ = model.options, model.options.type
    C = Corner(typ, cc.P, cc.q, 0.0, o.side_sign, o.spring_lower_body, 0.0, cc.d)
    W = _wrench_map(C)
    Aq = ca.jacobian(cc.c, cc.q)
    rows = ca.horzcat(*(_to_wrench(-Aq[i, :].T, W) for i in range(cc.c.numel())))
    rot_names, rot_knuckle, rot_body = [], [], []
    w = ca.SX.sym("w", 3)
    for (v, K), name in zip(cc.rotational, [j.name for j in joints
                                            if typ.part_rotation(C, j.name) is not None]):
        U = 0.5 * ca.dot(v, K @ v)
        rot_names.append(name)
        rot_knuckle.append(_to_wrench(-ca.gradient(U, cc.q), W))
        R = typ.part_rotation(C, name)
        th = rotation_vector((ca.DM.eye(3) + skew(w)) @ R)
        Jw = ca.substitute(ca.jacobian(th, w), w, ca.DM.zeros(3))
        rot_body.append(Jw.T @ K @ v)            # the bushing's moment on the body, N mm
    P = cc.P
    names = sorted(set(typ.layout.knuckle) | {"wheel_center"})
    pts = {n: C.knuckle(P[n]) for n in names if n in P}
    pts.update({n: C.body(n) for n in typ.layout.body})
    pts["spring_upper"], pts["spring_lower"] = C.spring_ends()
    pts["contact_point"] = cc.cp
    point_names = list(pts)
    axes = [typ.bushing_axis(P, j.name) if j.axis is None else ca.DM(j.axis) for j in joints]
    nu = ca.SX.sym("nu", cc.c.numel())
    f = ca.Function("member_pieces", [cc.x, nu, cc.q0, cc.p, cc.rates],
                    [rows, ca.horzcat(ca.DM.zeros(6, 0), *rot_knuckle),
                     ca.horzcat(ca.DM.zeros(3, 0), *rot_body),
                     ca.horzcat(*pts.values()), ca.horzcat(ca.DM.zeros(3, 0), *axes)],
                    {"cse": True})
    return f, point_names, rot_names


def _np(a):
    return np.asarray(a, float)


def _unit(v):
    return _np(v) / np.linalg.norm(v)


def _row(member, kind, at, on, F, axis=None, M=None, d=None, axial=None, radial=None):
    F = _np(F)
    r = {"member": member, "kind": kind, "at": at, "on": on, "Fx": float(F[0]),
         "Fy": float(F[1]), "Fz": float(F[2]), "F": float(np.linalg.norm(F)),
         "axial_N": None if axial is None else float(axial),
         "radial_N": None if radial is None else float(radial),
         "Mx": None, "My": None, "Mz": None, "deflection_mm": None,
         "deflection_axial_mm": None, "deflection_radial_mm": None}
    if axis is not None:
        e = _np(axis)
        r["axial_N"] = float(F @ e)
        r["radial_N"] = float(np.linalg.norm(F - (F @ e) * e))
    if M is not None:
        r["Mx"], r["My"], r["Mz"] = (float(m) for m in _np(M) * N_M)
    if d is not None:
        e = _np(axis)
        r["deflection_mm"] = float(np.linalg.norm(d))
        r["deflection_axial_mm"] = float(d @ e)
        r["deflection_radial_mm"] = float(np.linalg.norm(d - (d @ e) * e))
    return r


def _cross_cols(pts):
    """The moment rows (about the origin) of unit forces at ``pts``: 3 x 3k."""
    return np.hstack([np.array([[0.0, -p[2], p[1]], [p[2], 0.0, -p[0]], [-p[1], p[0], 0.0]])
                      for p in pts])


def _solve_unknown_forces(known_F, known_M, at):
    """Forces at the points ``at`` (3 each) that balance a known force and moment (about
    the origin, N mm), least squares with the minimum norm."""
    if not at:
        return []
    A = np.vstack([np.hstack([np.eye(3)] * len(at)), _cross_cols(at)])
    b = -np.concatenate([known_F, known_M])
    scale = np.concatenate([np.ones(3), np.full(3, 1e-3)])     # moments per metre
    x = np.linalg.lstsq(A * scale[:, None], b * scale, rcond=RCOND)[0]
    return [x[3 * k:3 * k + 3] for k in range(len(at))]


def corner_member_loads(model, joints, p, rates, f_cp, f_wc, what="corner") -> list[dict]:
    """The member-load rows (without ``case`` and ``wheel``) of the corner ``model``
    with bushings ``joints`` (rates ``rates``, parameters ``p``) under the forces
    ``f_cp`` at the contact point and ``f_wc`` at the wheel centre (N) at the design
    position."""
    rig = Rig(model, joints, p, rates, what=what, hold="spring")
    eq = rig.equilibrium(np.zeros(6), f_cp, f_wc, 0.0)
    x, nu = eq["x"], eq["multipliers"]
    fn, names, rot_names = _function(model, joints)
    Wrow, Wrot, Mrot, pts, axes = (_np(v) for v in fn(x, nu, np.zeros(6), p, rates))
    at = {n: pts[:, k] for k, n in enumerate(names)}
    jn = [j.name for j in joints]
    axis = {j: axes[:, k] for k, j in enumerate(jn)}
    d = {j: x[6 + 3 * k:9 + 3 * k] for k, j in enumerate(jn)}
    kd = dict(zip(jn, eq["bushing_forces"]))
    m_body = {n: Mrot[:, k] for k, n in enumerate(rot_names)}
    w_rot = {n: Wrot[:, k] for k, n in enumerate(rot_names)}
    o = model.options
    typ, carrier = o.type.name, o.type.layout.carrier(o.spring_lower_body)
    wrench = Wrow * nu[None, :]                     # each row's (F, M) on the knuckle
    spring = wrench[:, -1]
    C_s = nu[-1]                                    # the spring's compression, N
    s_hat = _unit(at["spring_upper"] - at["spring_lower"])
    out = []

    def bushing(j, F_body, member=None):
        out.append(_row(member or f"{j} bushing", "bushing", j, "body", F_body, axis[j],
                        m_body.get(j), d[j]))

    def link_rows(member, row, inner, outer, extra=None):
        # force on the knuckle at the outer end; with a spring seat on the link, the
        # link's balance gives its inner end's
        F_k = wrench[0:3, row] + (0 if extra is None else extra)
        u = _unit(at[outer] - at[inner])
        M = None
        if extra is None:
            F_b = -F_k
        else:           # the link's balance: the knuckle's -F_k, the spring's, the body's
            F_b = -F_k - C_s * s_hat
            # and the torque about its own axis that holds its spin (the seat's model)
            M = -np.cross(at[outer] - at[inner], F_k) \
                - C_s * np.cross(at["spring_lower"] - at[inner], s_hat)
        out.append(_row(member, "link", inner, "body", F_b, M=M, axial=float(F_b @ u)))
        if inner in kd:
            bushing(inner, kd[inner])

    if typ in ARMS:
        for arm, (f, r, bj) in ARMS[typ].items():
            rows = [k for k, a in enumerate(ARM_ROWS[typ]) if a == arm]
            F_bj = wrench[0:3, rows].sum(axis=1)
            for j in (f, r):
                if j in w_rot:
                    F_bj = F_bj + w_rot[j][0:3]
            if carrier == arm:
                F_bj = F_bj + spring[0:3]
            out.append(_row(f"{ARM_NAMES[arm]} ball joint", "joint", bj, "knuckle", F_bj))
            # the arm's balance: the knuckle's -F_bj, the spring's, the bushings', and the
            # rigid pivots' reactions
            e = _unit(at[r] - at[f])
            kF = -F_bj
            kM = np.cross(at[bj], -F_bj)
            if carrier == arm:
                Fs = -C_s * s_hat
                kF, kM = kF + Fs, kM + np.cross(at["spring_lower"], Fs)
            for j in (f, r):
                if j in kd:
                    kF, kM = kF - kd[j], kM - np.cross(at[j], kd[j]) - m_body.get(j, 0.0)
            rigid = [j for j in (f, r) if j not in kd]
            name = {j: f"{ARM_NAMES[arm]} arm {k} pivot" for j, k in ((f, "front"), (r, "rear"))}
            for j, R_arm in zip(rigid, _solve_unknown_forces(kF, kM, [at[j] for j in rigid])):
                out.append(_row(name[j], "joint", j, "body", -R_arm, e))
            for j in (f, r):
                if j in kd:
                    bushing(j, kd[j], name[j])
        link_rows("tie rod", 4, "tierod_inner", "tierod_outer")
        if typ == "macpherson":
            if "strut_top" in kd:
                bushing("strut_top", kd["strut_top"], "top mount")
            else:               # the strut rows: the top mount's force normal to the axis
                out.append(_row("top mount", "joint", "strut_top", "body",
                                -wrench[0:3, 2:4].sum(axis=1),
                                _unit(at["strut_top"] - at["strut_lower"])))
    elif typ == "five_link":
        for k, (member, (inner, outer)) in enumerate(FIVE_LINKS.items()):
            link_rows(member, k, inner, outer, spring[0:3] if carrier == member else None)
    elif typ in ("trailing_arm", "semi_trailing_arm"):
        a, b = "arm_pivot_inner", "arm_pivot_outer"
        e = _unit(at[b] - at[a])
        n_out = 3 if b in kd else 2
        F = {a: -wrench[0:3, 0:3].sum(axis=1), b: -wrench[0:3, 3:3 + n_out].sum(axis=1)}
        if a not in kd and b not in kd:          # the inner takes the axial load: share it
            A = (F[a] + F[b]) @ e
            F = {j: F[j] - (F[j] @ e) * e + 0.5 * A * e for j in (a, b)}
        for j in (a, b):
            if j in kd:
                bushing(j, kd[j], f"arm {j.split('_')[-1]} pivot")
            else:
                out.append(_row(f"arm {j.split('_')[-1]} pivot", "joint", j, "body", F[j], e))
    elif typ == "twist_beam":
        j = "arm_pivot"
        if j in kd:
            bushing(j, kd[j], "arm pivot")
        else:
            out.append(_row("arm pivot", "joint", j, "body", -wrench[0:3, 0:3].sum(axis=1),
                            axis.get(j, np.array([0.0, 1.0, 0.0]))))
        Wb = wrench[:, 3:5].sum(axis=1)            # the crossbeam's on the arm
        M_at = Wb[3:6] + np.cross(at["wheel_center"] - at["beam_outer"], Wb[0:3])
        out.append(_row("crossbeam", "beam", "beam_outer", "knuckle", Wb[0:3], M=M_at))
    else:                                          # a type this table does not know
        raise ValueError(f"no member table for a {typ} corner")
    out.append(_row("spring", "spring", "spring_upper", "body", C_s * s_hat, axial=C_s))
    return out


def directions(ay_g: float, side_sign: float) -> list[tuple[str, float]]:
    """(wheel, ay_g applied) of a case: ``-`` for no lateral acceleration, else the case as
    given and mirrored, named by which wheel the corner then is (the inner one when the
    turn is toward its side, ``side_sign * ay_g > 0``)."""
    if ay_g == 0.0:
        return [("-", 0.0)]
    given = "inner" if side_sign * ay_g > 0 else "outer"
    other = "outer" if given == "inner" else "inner"
    return sorted([(given, ay_g), (other, -ay_g)], key=lambda w: w[0])


def member_loads(solver, cases: dict[str, dict]) -> list[dict]:
    """The member-load table of the corner of ``solver`` (a
    :class:`~suspopt.kinematics.solver.CornerSolver`: its hardpoints with bushings and
    vehicle data) under each load case of ``cases`` (name -> ``ax_g``, ``ay_g``,
    ``vertical_factor``, ``mass_kg``, ``front_fraction``, ``unsprung_mass_kg``), each
    with ``ay_g`` != 0 as the inner and the outer wheel: rows of :data:`COLUMNS`."""
    m, hp = solver.model, solver.hp
    p = np.asarray(solver.p, float).ravel()
    joints = joints_of(hp)
    rates = rate_values(hp, joints)
    P, V = m.layout.unpack(p)
    V = {k: float(v) for k, v in V.items()}
    P = {k: np.asarray(v, float).ravel() for k, v in P.items()}
    s = m.options.side_sign
    track = 2 * s * contact_point(P["wheel_center"], P["spindle"], V["loaded_radius_mm"])[1]
    rows = []
    for name, c in cases.items():
        for wheel, ay in directions(float(c["ay_g"]), s):
            F_cp, F_wc, _ = (np.array(v, float).ravel() for v in corner_forces(
                c["ax_g"], ay, c["vertical_factor"], c["mass_kg"], c["front_fraction"],
                V["cg_height_mm"], V["wheelbase_mm"], track, V["brake_front_fraction"],
                V["drive_front_fraction"], c["unsprung_mass_kg"], s,
                front=m.options.axle == AxleName.FRONT,
                brakes_inboard=m.options.brakes == "inboard"))
            for r in corner_member_loads(m, joints, rates=rates, p=p, f_cp=F_cp, f_wc=F_wc,
                                         what=f"{hp.type} corner under load case {name}"):
                rows.append({"case": name, "wheel": wheel, **r})
    return rows
