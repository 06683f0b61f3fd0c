"""Strut loads of a corner over wheel travel and load cases: one compiled function.

:func:`strut_function` builds ``f(q, z, p, a)``: the strut balance of
:mod:`.strut` at knuckle pose ``q`` (wheel travel ``z``, zero rack) of a kinematic
model with parameters ``p``, for the load case and vehicle data ``a``
(:data:`CASE_INPUTS`, then :data:`ROD_INPUTS` when rod outputs are asked for). The
optimiser evaluates it on its pose variables, :func:`side_load_table` (and the
verification) on the continuation solver's poses, vectorised with ``map`` over
stations x load cases.
"""

from __future__ import annotations

import casadi as ca
import numpy as np
import pandas as pd

from ..errors import InputError
from ..geometry.layouts import MACPHERSON
from ..kinematics.batched import evaluate
from ..kinematics.compiled import compiled
from ..kinematics.solver import CornerSolver
from .corner_loads import model_corner_forces
from .strut import (corner_positions, guide_piston_spacing, rod_friction, rod_reactions,
                    strut_balance)

#: the load case and vehicle entries of ``a``, in order
CASE_INPUTS = ("ax_g", "ay_g", "vertical_factor", "mass_kg", "front_fraction",
               "unsprung_mass_kg")
#: then, for the rod-guide and piston outputs
ROD_INPUTS = ("guide_below_top_mm", "guide_spacing_mm", "friction_coefficient")
#: the side load's magnitude is smoothed at zero, sqrt(|F|^2 + eps^2), so that its
#: derivatives exist everywhere (an optimum may drive it to zero); it exceeds |F| by
#: eps at zero and by eps^2 / (2 |F|) elsewhere
SIDE_LOAD_EPS_N = 0.1

OUTPUTS = {
    "side_load_N": ("N", "damper-rod side load at the top mount, |F_D| (normal to the strut)"),
    "side_load_lateral_N": ("N", "side load along the front-view normal, + outboard"),
    "side_load_longitudinal_N": ("N", "side load along u x e1 (about rearward on a left corner)"),
    "spring_force_N": ("N", "spring compression force along its axis"),
    "tierod_force_N": ("N", "tie-rod tension"),
    "ball_joint_force_N": ("N", "lower ball-joint force magnitude"),
    "top_mount_x_N": ("N", "top-mount force on the strut and spring, x"),
    "top_mount_y_N": ("N", "top-mount force on the strut and spring, y"),
    "top_mount_z_N": ("N", "top-mount force on the strut and spring, z"),
    "tyre_load_N": ("N", "tyre vertical load"),
    "balance_residual_N": ("N", "largest force/moment imbalance (moments per 1000 mm)"),
    "guide_reaction_N": ("N", "rod-guide reaction on the rod, magnitude"),
    "piston_reaction_N": ("N", "piston reaction on the rod, magnitude"),
    "friction_N": ("N", "sliding friction of guide and piston, mu (|R_A| + |R_B|)"),
}
ROD_OUTPUTS = ("guide_reaction_N", "piston_reaction_N", "friction_N")


def smooth_norm(v, eps=SIDE_LOAD_EPS_N):
    return ca.sqrt(ca.sumsqr(v) + eps ** 2)


def strut_function(model, outputs=tuple(OUTPUTS), mirror: bool = False) -> ca.Function:
    """``f(q, z, p, a)`` -> the named :data:`OUTPUTS` (a column), for kinematic model
    ``model`` (a MacPherson corner). ``a`` holds :data:`CASE_INPUTS` (accelerations in
    g, vehicle mass kg, static front share, unsprung corner mass kg), then
    :data:`ROD_INPUTS` (mm, mm, -) if a rod output is asked for. ``mirror``: the load
    case's lateral acceleration is applied reversed (the turn the other way)."""
    if model.type.layout is not MACPHERSON:
        raise InputError("the strut balance needs a MacPherson corner",
                         key="suspension.type")
    rod = any(o in ROD_OUTPUTS for o in outputs)
    na = len(CASE_INPUTS) + (len(ROD_INPUTS) if rod else 0)
    q, z = ca.SX.sym("q", 6), ca.SX.sym("z")
    p, a = ca.SX.sym("p", len(model.layout)), ca.SX.sym("a", na)
    P, _ = model.layout.unpack(p)
    s = model.side_sign
    pts = corner_positions(model, q, p)
    F_cp, F_wc, Fz = model_corner_forces(model, p, a[:len(CASE_INPUTS)], mirror)
    b = strut_balance(pts, F_cp, F_wc, s)
    side = smooth_norm(b["rod_top"])
    val = {"side_load_N": side,
           "side_load_lateral_N": b["side_load_lateral_N"],
           "side_load_longitudinal_N": b["side_load_longitudinal_N"],
           "spring_force_N": b["spring_compression_N"],
           "tierod_force_N": b["tierod_tension_N"],
           "ball_joint_force_N": ca.norm_2(b["ball_joint"]),
           "top_mount_x_N": b["top_mount"][0], "top_mount_y_N": b["top_mount"][1],
           "top_mount_z_N": b["top_mount"][2], "tyre_load_N": Fz,
           "balance_residual_N": ca.norm_inf(b["residual"])}
    if rod:
        L = ca.norm_2(P["strut_top"] - pts["strut_lower"])
        L0 = ca.norm_2(P["strut_top"] - P["strut_lower"])
        l1, l2 = guide_piston_spacing(L, L0, a[6], a[7])
        R_A, R_B = rod_reactions(side, l1, l2)
        # undefined (NaN) where the guide would pass the top mount or the piston the
        # guide: the strut is beyond its stroke
        ok = ca.logic_and(l1 > 0, l2 > 0)
        nan = ca.DM(float("nan"))
        val["guide_reaction_N"] = ca.if_else(ok, -R_A, nan)
        val["piston_reaction_N"] = ca.if_else(ok, R_B, nan)
        val["friction_N"] = ca.if_else(ok, rod_friction(side, l1, l2, a[8]), nan)
    return ca.Function("strut_loads_mirrored" if mirror else "strut_loads", [q, z, p, a],
                       [ca.vertcat(*(val[k] for k in outputs))], ["q", "z", "p", "a"],
                       ["out"], {"cse": True})


_COMPILED: dict = {}      # (model options, outputs)[, n] -> compiled strut function[, mapped]
#: a load case's entries when not given (as in a study's [[load_cases]])
CASE_DEFAULTS = {"ax_g": 0.0, "ay_g": 0.0, "vertical_factor": 1.0}


def _number(table: dict, key: str, where: str, file=None) -> float:
    """``table[key]`` as a finite float, or an InputError naming ``where.key``."""
    if key not in table or table[key] is None:
        raise InputError("missing: the strut loads need it", file=file, key=f"{where}.{key}")
    try:
        v = float(table[key])
    except (TypeError, ValueError):
        raise InputError(f"{table[key]!r} is not a number", file=file,
                         key=f"{where}.{key}") from None
    if not np.isfinite(v):
        raise InputError(f"{v} is not a finite number", file=file, key=f"{where}.{key}")
    return v


def checked_inputs(hp, cases: dict, vehicle: dict, rod: dict | None = None):
    """The inputs of :func:`side_load_table` as numbers, every one checked: a missing or
    non-finite value (the hardpoint set's CG height or wheelbase, a vehicle or rod entry,
    a case's acceleration) is an :class:`InputError` naming it, never NaN loads.
    Returns ``(case rows, vehicle row, rod row)``."""
    if hp.layout is not MACPHERSON:
        raise InputError(f"the strut loads need a MacPherson corner (this is a {hp.type})",
                         file=hp.file, key="suspension.type")
    for k in ("cg_height_mm", "wheelbase_mm"):
        _number(hp.vehicle.model_dump(), k, "vehicle", hp.file)
    if not cases:
        raise InputError("no load cases given", key="cases")
    rows = {}
    for name, c in cases.items():
        c = {**CASE_DEFAULTS, **c}
        unknown = sorted(set(c) - set(CASE_DEFAULTS))
        if unknown:
            raise InputError(f"unknown entry {unknown[0]!r} (a case has "
                             f"{', '.join(CASE_DEFAULTS)})", key=f"cases.{name}")
        rows[name] = [_number(c, k, f"cases.{name}") for k in CASE_INPUTS[:3]]
    veh = [_number(vehicle, k, "vehicle") for k in CASE_INPUTS[3:]]
    r = [_number(rod, k, "rod") for k in ROD_INPUTS] if rod is not None else []
    return rows, veh, r


def both_directions(cases: dict, side_sign: int = 1) -> dict:
    """The load cases with each one of ``ay_g`` != 0 applied as given and mirrored, named
    ``<case>.inner`` and ``<case>.outer`` for a corner on ``side_sign`` (+1 left: a
    left-hand turn, ``ay_g`` > 0, makes it the inner wheel); the others unchanged."""
    out = {}
    for name, c in cases.items():
        c = {**CASE_DEFAULTS, **c}
        ay = c["ay_g"]
        if ay == 0:
            out[name] = c
            continue
        inner = abs(ay) if side_sign > 0 else -abs(ay)
        out[f"{name}.inner"] = {**c, "ay_g": inner}
        out[f"{name}.outer"] = {**c, "ay_g": -inner}
    return out


def side_load_table(hp, cases: dict, vehicle: dict, travel_mm, rod: dict | None = None,
                    outputs=None) -> pd.DataFrame:
    """Strut loads per load case over wheel travel: one row per (case, travel).

    ``cases``: name -> {"ax_g", "ay_g", "vertical_factor"} (defaults 0, 0, 1; each case
    as given: :func:`both_directions` adds the mirrored turn); ``vehicle``: {"mass_kg",
    "front_fraction", "unsprung_mass_kg"} (the CG height and wheelbase are the hardpoint
    set's); ``rod``: {"guide_below_top_mm", "guide_spacing_mm", "friction_coefficient"}
    for the guide/piston reactions and friction. A missing input is an InputError naming
    it (:func:`checked_inputs`). Poses from the continuation solver; every (case, travel)
    pair in one mapped call."""
    case_rows, veh, rod_row = checked_inputs(hp, cases, vehicle, rod)
    outputs = tuple(outputs or (o for o in OUTPUTS if rod is not None or o not in ROD_OUTPUTS))
    solver = CornerSolver(hp)
    z = np.asarray(travel_mm, float).ravel()
    q = solver.solve(z).q
    key = (solver.model.options, outputs)
    if key not in _COMPILED:
        _COMPILED[key] = compiled(strut_function(solver.model, outputs))
    f = _COMPILED[key]
    n = z.size * len(cases)
    if (key, n) not in _COMPILED:
        _COMPILED[key, n] = f.map(n)
    names = list(cases)
    rows = [case_rows[c] + veh + rod_row for c in names]
    A = np.repeat(np.array(rows, float).T, z.size, axis=1)
    out, = evaluate(_COMPILED[key, n], np.tile(q, len(names)), np.tile(z, len(names)),
                    solver.p, A)
    df = pd.DataFrame(out.T, columns=outputs)
    df.insert(0, "travel_mm", np.tile(z, len(names)))
    df.insert(0, "case", np.repeat(names, z.size))
    return df


def inclination_sweep(hp, cases: dict, vehicle: dict, betas_deg=range(-20, 21),
                      offset_mm: float = 0.0, travel_mm=0.0, clearance: dict | None = None
                      ) -> pd.DataFrame:
    """Side load against the spring-axis inclination (seed 003's sweep: -20 to +20 deg in
    1 deg steps by default): the seats generated about the top mount
    (:func:`.spring_axis.inclined_spring_seats`, the hardpoint set's seat-to-seat
    distance), the strut loads per load case at the given travel(s); with ``clearance``
    ({"spring_inner_diameter_mm", "damper_body_diameter_mm", "guide_below_top_mm"}) the
    coil/damper clearance too. One row per (inclination, case, travel)."""
    from .spring_axis import inclined_spring_seats, spring_clearance

    checked_inputs(hp, cases, vehicle)               # before any solve
    offset_mm = _number({"offset_mm": offset_mm}, "offset_mm", "inclination_sweep")
    if clearance is not None:
        clearance = {k: _number(clearance, k, "clearance") for k in
                     ("spring_inner_diameter_mm", "damper_body_diameter_mm",
                      "guide_below_top_mm")}
    P = hp.points
    top, low = ca.DM(P["strut_top"]), ca.DM(P["strut_lower"])
    length = float(np.linalg.norm(P["spring_lower"] - P["spring_upper"]))
    frames = []
    for beta in betas_deg:
        up, lo = inclined_spring_seats(top, low, hp.side_sign, float(beta), offset_mm, length)
        h = hp.replace({"spring_upper": np.array(up).ravel(),
                        "spring_lower": np.array(lo).ravel()})
        df = side_load_table(h, cases, vehicle, np.atleast_1d(travel_mm),
                             outputs=("side_load_N", "side_load_lateral_N",
                                      "side_load_longitudinal_N", "spring_force_N"))
        if clearance is not None:
            c = spring_clearance(top, low, up, lo, hp.side_sign,
                                 clearance["spring_inner_diameter_mm"],
                                 clearance["damper_body_diameter_mm"],
                                 clearance["guide_below_top_mm"])
            df["clearance_mm"] = min(float(v) for v in c)
        df.insert(0, "inclination_deg", float(beta))
        frames.append(df)
    return pd.concat(frames, ignore_index=True)
