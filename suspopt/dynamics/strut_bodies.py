"""The MacPherson strut's loads by the equilibrium of its separate bodies (numpy).

The verification's model of the strut loads, written apart from the condensed balance
of :mod:`.strut` (one free body, six unknowns, a CasADi solve that the NLP
differentiates) so that the two can disagree. Four bodies, each in equilibrium on its
own (six equations each, moments about the origin, N and N m):

* the **lower arm**: from the body at its two pivots (``R_f``, ``R_r``, 3 each, rigid
  spherical joints whose line is the pivot axis) and from the knuckle at the ball joint
  (``F_B``, 3);
* the **tie rod**: from the body at its inner joint and from the knuckle at its outer
  one (3 each);
* the **knuckle** with the wheel and the strut tube: the tyre and wheel-centre loads,
  the reactions of the arm and the tie rod, the spring at its lower seat (its
  compression along the seat-to-seat axis, 1), and the damper rod's contact forces at
  the rod guide (fixed to the tube) and at the piston (fixed to the rod), normal to the
  strut axis (2 each);
* the **damper rod**: from the body at the top mount (``F_top``, 3: the side load) and
  from the tube at the guide and the piston (the same forces, opposite). At rest the
  damper carries no axial force.

23 unknowns, 24 equations. Two rows are dependent (the tie rod and the damper rod are
free to spin about their own axes, so their moment about the axis is identically zero)
and one combination of unknowns is free (the rigid pivots' axial split, which the
bushings' axial rates decide): the system is solved by least squares with its minimum
norm (an SVD pseudo-inverse per position, shared by the load cases), which splits the
axial load equally, as the condensed model does; the residual and the rank are
returned so that a caller can see the solution is exact. Nothing of
:mod:`.strut` is used: no condensation of the arm into a two-component force, no
two-force assumption for the tie rod, the rod's guide and piston reactions solved as
unknowns rather than from the beam formula.
"""

from __future__ import annotations

import numpy as np

from ..axles import AxleName
from ..errors import InputError
from ..geometry.layouts import MACPHERSON

#: the unknowns, in the order of the linear system, with their sizes
UNKNOWNS = (("lca_front_pivot", 3), ("lca_rear_pivot", 3), ("ball_joint", 3),
            ("tierod_inner", 3), ("tierod_outer", 3), ("spring_compression_N", 1),
            ("guide", 2), ("piston", 2), ("top_mount", 3))
N_UNKNOWNS = sum(n for _, n in UNKNOWNS)
#: independent equations: 24 less the two rods' spin about their own axes
RANK = 22
#: moments per this lever (mm), so that the rows compare with the force rows
MOMENT_SCALE_MM = 1000.0


def _unit(v):
    return v / np.linalg.norm(v)


def _skew(r):
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])


def _cols(force, at):
    """The wrench (6) of a unit force at a point, per unknown component (6 x k): the
    force's columns over their moments ``at x f`` (a cross product as a skew matrix)."""
    F = np.atleast_2d(force).T
    return np.vstack([F, _skew(at) @ F / MOMENT_SCALE_MM])


def contact_point(wheel_center, spindle, loaded_radius_mm):
    """Wheel centre plus the loaded radius down the wheel plane (numpy)."""
    a = _unit(spindle - wheel_center)
    down = _unit(-(np.array([0.0, 0.0, 1.0]) - a[2] * a))
    return wheel_center + loaded_radius_mm * down


def body_system(pts: dict, guide, piston):
    """The bodies' equilibrium matrix at one position (24 rows: arm, tie rod, knuckle,
    rod; columns :data:`UNKNOWNS`), its minimum-norm least-squares inverse and rank, and
    the strut axis' two normals (rows of ``N``): ``(A, pinv, rank, N)``. It depends on
    the position alone, so one serves every load case there."""
    u = _unit(pts["strut_top"] - pts["strut_lower"])
    n1 = _unit(np.cross(u, [1.0, 0.0, 0.0]) if abs(u[0]) < 0.9 else np.cross(u, [0, 1.0, 0]))
    N = np.vstack([n1, np.cross(u, n1)])             # the two normals of the strut axis
    s_hat = _unit(pts["spring_lower"] - pts["spring_upper"])
    eye = np.eye(3)
    A = np.zeros((24, N_UNKNOWNS))
    arm, rod, knuckle, top = slice(0, 6), slice(6, 12), slice(12, 18), slice(18, 24)
    # columns: the force each unknown puts on each body
    c = 0
    A[arm, c:c + 3] = _cols(eye, pts["lca_front"]); c += 3                   # R_f on arm
    A[arm, c:c + 3] = _cols(eye, pts["lca_rear"]); c += 3                    # R_r on arm
    A[arm, c:c + 3] = _cols(eye, pts["lca_outer"])                           # F_B on arm
    A[knuckle, c:c + 3] = -_cols(eye, pts["lca_outer"]); c += 3              # -F_B
    A[rod, c:c + 3] = _cols(eye, pts["tierod_inner"]); c += 3                # body on tie rod
    A[rod, c:c + 3] = _cols(eye, pts["tierod_outer"])                        # knuckle on tie rod
    A[knuckle, c:c + 3] = -_cols(eye, pts["tierod_outer"]); c += 3
    A[knuckle, c] = _cols(s_hat, pts["spring_lower"])[:, 0]; c += 1          # spring on tube
    A[top, c:c + 2] = _cols(N, guide)                                        # tube on rod
    A[knuckle, c:c + 2] = -_cols(N, guide); c += 2
    A[top, c:c + 2] = _cols(N, piston)
    A[knuckle, c:c + 2] = -_cols(N, piston); c += 2
    A[top, c:c + 3] = _cols(eye, pts["strut_top"]); c += 3                   # body on rod
    U, S, Vt = np.linalg.svd(A, full_matrices=False)
    rank = int(np.sum(S > RCOND * S[0]))
    pinv = (Vt[:rank].T / S[:rank]) @ U[:, :rank].T
    return A, pinv, rank, N


#: singular values below this share of the largest count as zero (the free spins and
#: the axial split give exact zeros, ~1e-16)
RCOND = 1e-10


def solve_bodies(pts: dict, F_cp, F_wc, guide=None, piston=None, system=None) -> dict:
    """Each body's equilibrium at one position.

    ``pts``: current positions (mm, numpy 3-vectors) of ``contact_point``,
    ``wheel_center``, ``lca_front``, ``lca_rear``, ``lca_outer``, ``tierod_inner``,
    ``tierod_outer``, ``spring_upper``, ``spring_lower``, ``strut_top`` and
    ``strut_lower``; ``F_cp``, ``F_wc`` (N) the loads at the contact point and the wheel
    centre; ``guide`` and ``piston`` the points (mm, on the strut axis) where the rod
    touches the tube (or ``system``, :func:`body_system` of the position). Returns the
    reactions by name (:data:`UNKNOWNS`; each force on the named body's partner as
    listed in the module text, ``top_mount`` the body's force on the rod,
    ``guide``/``piston`` the tube's force on the rod as 3-vectors), ``side_load_N``
    (|F_top|), ``residual_N`` (largest imbalance) and ``rank``."""
    A, pinv, rank, N = system or body_system(pts, guide, piston)
    b = np.zeros(24)
    b[12:18] = -(_cols(F_cp, pts["contact_point"])[:, 0]
                 + _cols(F_wc, pts["wheel_center"])[:, 0])
    x = pinv @ b
    out, c = {}, 0
    for name, n in UNKNOWNS:
        out[name] = x[c] if n == 1 else x[c:c + n]
        c += n
    out["guide"] = out["guide"] @ N
    out["piston"] = out["piston"] @ N
    out["side_load_N"] = float(np.linalg.norm(out["top_mount"]))
    out["residual_N"] = float(np.max(np.abs(A @ x - b)))
    out["rank"] = rank
    return out


def _finite(value, key, file=None):
    v = float(value)
    if not np.isfinite(v):
        raise InputError("is missing (the strut loads need it)", file=file, key=key)
    return v


def corner_state(solver) -> dict:
    """The fixed points and vehicle data of a solved corner (numpy), checked: a missing
    wheelbase or CG height is an :class:`InputError` naming it."""
    m = solver.model
    if m.type.layout is not MACPHERSON:
        raise InputError("the strut loads need a MacPherson corner", file=solver.hp.file,
                         key="suspension.type")
    P, V = m.layout.unpack(np.asarray(solver.p, float).ravel())
    V = {k: float(v) for k, v in V.items()}
    for k in ("wheelbase_mm", "cg_height_mm"):
        _finite(V[k], f"vehicle.{k}", solver.hp.file)
    P = {k: np.asarray(v, float) for k, v in P.items()}
    cp0 = contact_point(P["wheel_center"], P["spindle"], V["loaded_radius_mm"])
    return {"P": P, "V": V, "half_track_mm": m.side_sign * cp0[1], "side_sign": m.side_sign,
            "front": m.options.axle == AxleName.FRONT, "inboard": m.options.brakes == "inboard",
            "damper_length_mm": float(np.linalg.norm(P["strut_top"] - P["strut_lower"]))}


def positions(solver, q) -> list[dict]:
    """Current positions (numpy) at each pose (columns of q) of a corner solver."""
    st = corner_state(solver)
    P, r = st["P"], st["V"]["loaded_radius_mm"]
    out = []
    for k in range(q.shape[1]):
        pts = dict(P)
        pts.update(solver.points(q[:, k]))
        pts["contact_point"] = contact_point(pts["wheel_center"], pts["spindle"], r)
        out.append(pts)
    return out


def rod_points(pts, damper_length_design_mm, guide_below_top_mm, guide_spacing_mm):
    """(guide, piston) at a position: the guide fixed on the tube (its distance from
    ``strut_lower`` kept), the piston on the rod (its distance from ``strut_top``)."""
    u = _unit(pts["strut_top"] - pts["strut_lower"])
    guide = pts["strut_lower"] + (damper_length_design_mm - guide_below_top_mm) * u
    piston = pts["strut_top"] - (guide_below_top_mm + guide_spacing_mm) * u
    return guide, piston


#: where the rod touches the tube when the study gives no rod data: the side load does
#: not depend on it (only the guide and piston reactions do)
DEFAULT_ROD_FRACTION = 1.0 / 3.0


def body_loads(solver, q, cases, rod: dict | None = None) -> dict[str, np.ndarray]:
    """The strut loads by :func:`solve_bodies` at the poses ``q`` (6 x n, from the
    continuation solver ``solver``) for each load case of ``cases`` (dicts with
    ``ax_g``, ``ay_g``, ``vertical_factor``, ``mass_kg``, ``front_fraction``,
    ``unsprung_mass_kg``). ``rod``: ``guide_below_top_mm``, ``guide_spacing_mm`` and
    ``friction_coefficient`` for the guide and piston reactions and the friction
    (without it those are NaN). Returns arrays (cases x stations): ``side_load_N``,
    ``side_load_lateral_N``, ``spring_force_N``, ``tierod_force_N``,
    ``ball_joint_force_N``, ``guide_reaction_N``, ``piston_reaction_N``, ``friction_N``,
    ``residual_N``; a rank short of :data:`RANK` (a singular structure) gives NaN."""
    from .corner_loads import corner_forces

    st = corner_state(solver)
    V, s = st["V"], st["side_sign"]
    L0 = st["damper_length_mm"]
    if rod is None:
        l1, l2, mu = DEFAULT_ROD_FRACTION * L0, DEFAULT_ROD_FRACTION * L0, float("nan")
    else:
        l1, l2, mu = (_finite(rod[k], f"strut.{k}") for k in
                      ("guide_below_top_mm", "guide_spacing_mm", "friction_coefficient"))
    pts_all = positions(solver, np.atleast_2d(q))
    keys = ("side_load_N", "side_load_lateral_N", "spring_force_N", "tierod_force_N",
            "ball_joint_force_N", "guide_reaction_N", "piston_reaction_N", "friction_N",
            "residual_N")
    out = {k: np.full((len(cases), len(pts_all)), np.nan) for k in keys}
    rods = [rod_points(pts, L0, l1, l2) for pts in pts_all]
    systems = [body_system(pts, *r) for pts, r in zip(pts_all, rods)]
    for i, c in enumerate(cases):
        vals = {k: _finite(c[k], k) for k in ("ax_g", "ay_g", "vertical_factor", "mass_kg",
                                              "front_fraction", "unsprung_mass_kg")}
        F_cp, F_wc, _ = (np.array(v, float).ravel() for v in corner_forces(
            vals["ax_g"], vals["ay_g"], vals["vertical_factor"], vals["mass_kg"],
            vals["front_fraction"], V["cg_height_mm"], V["wheelbase_mm"],
            2 * st["half_track_mm"], V["brake_front_fraction"], V["drive_front_fraction"],
            vals["unsprung_mass_kg"], s, front=st["front"], brakes_inboard=st["inboard"]))
        for k, pts in enumerate(pts_all):
            guide, piston = rods[k]
            r = solve_bodies(pts, F_cp, F_wc, system=systems[k])
            if r["rank"] < RANK:
                continue
            u = _unit(pts["strut_top"] - pts["strut_lower"])
            e1 = _unit(s * np.array([0.0, 1.0, 0.0]) - u[1] * s * u)
            out["side_load_N"][i, k] = r["side_load_N"]
            out["side_load_lateral_N"][i, k] = r["top_mount"] @ e1
            out["spring_force_N"][i, k] = r["spring_compression_N"]
            # tension: the knuckle pulls the tie rod's outer end away from its inner one
            t_hat = _unit(pts["tierod_outer"] - pts["tierod_inner"])
            out["tierod_force_N"][i, k] = r["tierod_outer"] @ t_hat
            out["ball_joint_force_N"][i, k] = np.linalg.norm(r["ball_joint"])
            out["residual_N"][i, k] = r["residual_N"]
            if (pts["strut_top"] - guide) @ u > 0 and (guide - piston) @ u > 0:
                gA, gB = np.linalg.norm(r["guide"]), np.linalg.norm(r["piston"])
                out["guide_reaction_N"][i, k] = gA
                out["piston_reaction_N"][i, k] = gB
                out["friction_N"][i, k] = mu * (gA + gB)
    return out
