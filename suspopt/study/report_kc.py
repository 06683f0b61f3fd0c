"""The report's K&C section (``report_data.json``'s ``kc``): for each bushed corner,
each rig test swept over its load by the nonlinear rig, and the linear compliance (the
NLP's) over wheel travel. A corner without bushings has no part; a study without any
has no section. The K&C quantities at the design position (:func:`kc_names`) are in
the corner's K&C summary (:func:`.report_data.collect`), the optimised ones as the
verification computed them.
"""

from __future__ import annotations

import numpy as np

from ..documents.report_data import KC as SECTION
from ..errors import KinematicsError, SuspoptError
from ..kinematics.compliance import (KC, KN, KN_M, RESPONSES, TESTS, compliance_function,
                                     joints_of, kc_values, load_directions, rate_values)
from ..kinematics.rig import Rig
from ..optimise.quantity_sets.strut import DIRECTIONS, case_names
from .traces import trace

FORCE_KN = np.linspace(-3.0, 3.0, 13)          # the force tests' sweep
MOMENT_KN_M = np.linspace(-1.0, 1.0, 13)       # the aligning test's
TRAVEL_MM = 50.0
TRAVEL_STATIONS = 21
#: the wheel-centre response along each force test's load (sign: along it)
WC_ALONG = {"lateral": ("wc_inboard", 1.0), "braking": ("wc_x", -1.0),
            "traction": ("wc_x", 1.0)}


def kc_names(axle: str, values) -> list[str]:
    """The axle's K&C quantities: the rig's eight, then the toe and camber under each
    load case (inner and outer wheel of a turning one)."""
    names = case_names(values)
    # a turning case as its two wheels (the case alone is its outer wheel again)
    cases = [c for c in names if c.partition(".")[2] in DIRECTIONS or f"{c}.inner" not in names]
    return [f"{axle}.kc.{k}" for k in KC] + [f"{axle}.{a}.{c}" for c in cases
                                            for a in ("toe_deg", "camber_deg")]


@SECTION.producer
def _kc(ctxs, vals, problem, study) -> dict | None:
    axles = {}
    s0 = problem.states[0]
    for axle in problem.axles:
        if not any(ctx.hardpoints[axle].bushings for ctx in ctxs.values()):
            continue
        part = {"tests": {}, "over_travel": {}}
        for d, ctx in ctxs.items():
            rig, q0 = _rig(ctx, axle, s0)
            part["tests"][d] = {t: _sweep(rig, q0, t) for t in TESTS}
            zs, kc = _over_travel(ctx, axle, s0)
            part["travel_mm"] = trace(zs)
            part["over_travel"][d] = {k: trace(v) for k, v in kc.items()}
        axles[axle] = part
    return {"axles": axles} if axles else None


def _rig(ctx, axle, state):
    hp = ctx.hardpoints[axle]
    joints = joints_of(hp)
    s = ctx.solver(axle, state)
    rig = Rig(s.model, joints, s.p, rate_values(hp, joints), what=f"{axle} corner")
    return rig, ctx.poses(axle, np.array([0.0]), state)[:, 0]


def _sweep(rig: Rig, q0, test: str) -> dict:
    """The nonlinear rig under the test's load from 0 outward both ways (each
    equilibrium started from its neighbour's); a load it cannot carry ends that side."""
    moment = TESTS[test] == "moment"
    sizes = MOMENT_KN_M if moment else FORCE_KN
    unit = load_directions(rig.model.options.side_sign)[test]
    rest = rig.equilibrium(q0)
    out = np.full((sizes.size, len(RESPONSES)), np.nan)
    i0 = int(np.argmin(np.abs(sizes)))
    for step in (1, -1):
        start = rest["y"]
        for i in range(i0, sizes.size if step > 0 else -1, step):
            load = sizes[i] * (KN_M if moment else KN) * unit
            args = {"moment": {"m_z": load[2]}, "cp": {"f_cp": load},
                    "wc": {"f_wc": load}}[TESTS[test]]
            try:
                eq = rig.equilibrium(q0, start=start, **args)
            except SuspoptError:
                break
            out[i], start = eq["responses"] - rest["responses"], eq["y"]
    col = {r: out[:, k] for k, r in enumerate(RESPONSES)}
    part = {"load": trace(sizes), "toe_deg": trace(col["toe"]),
            "camber_deg": trace(col["camber"])}
    if test in WC_ALONG:
        r, sign = WC_ALONG[test]
        part["wc_mm"] = trace(sign * col[r])
    return part


def _over_travel(ctx, axle, state):
    """The linear compliance's K&C quantities at stations over +-TRAVEL_MM (a shorter
    range where the full one is out of reach)."""
    hp = ctx.hardpoints[axle]
    joints = joints_of(hp)
    s = ctx.solver(axle, state)
    for scale in (1.0, 0.6, 0.3):
        zs = np.linspace(-scale * TRAVEL_MM, scale * TRAVEL_MM, TRAVEL_STATIONS)
        try:
            q = ctx.poses(axle, zs, state)
            break
        except KinematicsError:
            continue
    else:
        return np.zeros(0), {k: [] for k in KC}
    F = compliance_function(s.model, joints).map(zs.size)
    C = np.asarray(F(q, np.tile(np.asarray(s.p, float).reshape(-1, 1), zs.size),
                     np.tile(rate_values(hp, joints).reshape(-1, 1), zs.size)))
    blocks = [C[:, k * len(TESTS):(k + 1) * len(TESTS)] for k in range(zs.size)]
    rows = [kc_values(b) for b in blocks]
    return zs, {k: np.array([float(r[k]) for r in rows]) for k in KC}
