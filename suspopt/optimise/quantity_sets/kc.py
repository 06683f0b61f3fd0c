"""K&C quantities (DESIGN.md, "Bushings and K&C"): the rig's compliances
``<axle>.kc.*`` and the toe and camber of the corner under each load case
``<axle>.toe_deg.<case>``, ``<axle>.camber_deg.<case>``.

The NLP's value is the linear compliance of :mod:`suspopt.kinematics.compliance` (the
KKT system at the station's pose, exact derivatives through it) as a station function;
the verification is the nonlinear rig of :mod:`suspopt.kinematics.rig` on the written
file's corner: the full equilibrium at +-1 kN (+-1 kN m), central difference, and at
the load case's finite forces.

Under a load case the corner is on the rig at the station's position (the contact
point's height held, so the tyre's vertical load is the rig's): the case's tyre forces
at the contact point and the unsprung mass's at the wheel centre (inner and outer wheel
as for the strut loads) deflect the bushings; travel and body roll under the case are
not in it (the kinematic toe and camber at the station are). ``<case>`` alone is the
laden (outer) wheel of a turning case, the corner itself of a straight one.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from ...dynamics.corner_loads import model_corner_forces
from ...geometry.bushings import RATES
from ...kinematics.compliance import (DEG, KC, KC_UNITS, RESPONSES, joints_of, kc_values,
                                      load_compliance_function, compliance_function,
                                      rate_values, split_loads)
from ...kinematics.metrics import wheel_angles
from ...kinematics.primitives import unit
from ...kinematics.rig import Rig
from ...kinematics.templates import Corner
from ..paths import paths
from ..quantities import Quantity, register
from ..stations import StationFunction
from .strut import DIRECTIONS, _case_paths, case_names, parts

_STATIONS: dict = {}
#: predicted (linear) and verified (nonlinear, +-1 kN) agree within this: the central
#: difference's error at a finite load of a strongly steering corner
KC_MODEL_TOL = 0.05


def _joints(ctx, axle):
    """The bushed joints of the axle's corner (the written file's when verifying)."""
    hps = getattr(ctx, "hardpoints", None)
    return joints_of(hps[axle] if hps else ctx.problem.axles[axle].hardpoints)


def _rate_paths(axle, joints):
    return [paths.axle(axle).bushings[j.name][r] for j in joints for r in RATES]


def _kc_station(joints) -> StationFunction:
    """The rig's K&C quantities (:data:`~suspopt.kinematics.compliance.KC` order) at a
    station: ``f(q, z, p, rates)``."""
    key = ("kc", joints)
    if key not in _STATIONS:
        def build(model):
            F = compliance_function(model, joints)
            q, z = ca.SX.sym("q", 6), ca.SX.sym("z")
            p = ca.SX.sym("p", len(model.layout))
            a = ca.SX.sym("a", len(RATES) * len(joints))
            vals = kc_values(F(q, p, a))
            return ca.Function("kc", [q, z, p, a], [ca.vertcat(*vals.values())],
                               {"cse": True})
        _STATIONS[key] = StationFunction("kc_" + "_".join(j.name for j in joints),
                                         len(KC), build)
    return _STATIONS[key]


def _kc(key):
    i = list(KC).index(key)

    def value(ctx, axle, state, z):
        joints = _joints(ctx, axle)
        out = ctx.station(axle, _kc_station(joints), z, state, _rate_paths(axle, joints))
        return out[i]

    def verify(ctx, axle, state, z):
        zs = np.atleast_1d(np.asarray(z, float))
        rows = ctx.memo(("kc_rig", axle, state, zs.tobytes()),
                        lambda: _rig_kc(ctx, axle, state, zs))
        col = np.array([r[key] for r in rows])
        return float(col[0]) if np.ndim(z) == 0 else col
    return value, verify


def _rig(ctx, axle, state):
    hp = ctx.hardpoints[axle]
    joints = joints_of(hp)
    s = ctx.solver(axle, state)
    return Rig(s.model, joints, s.p, rate_values(hp, joints), what=f"{axle} corner")


def _rig_kc(ctx, axle, state, zs):
    hp = ctx.hardpoints[axle]
    if not hp.bushings:
        return [dict.fromkeys(KC, 0.0) for _ in zs]
    rig = _rig(ctx, axle, state)
    q = ctx.poses(axle, zs, state)
    return [rig.kc(q[:, k]) for k in range(zs.size)]


for _key, (_test, _resp, _) in KC.items():
    _fn, _verify = _kc(_key)
    _what = {"toe": "toe change", "camber": "camber change",
             "wc_inboard": "wheel-centre displacement toward the centre",
             "wc_x": "wheel-centre rearward displacement"}[_resp]
    _per = "kN m of moment about the vertical" if _test == "aligning" else \
        f"kN of {_test} force"
    register(Quantity(
        "{axle}.kc." + _key, KC_UNITS[_key],
        f"K&C rig: {_what} per {_per} (body, rack and contact-point height held; the "
        "linear compliance of the bushed corner); verified by the nonlinear equilibrium "
        "at +-1 kN (kN m), central difference; 0 without bushings",
        _fn, over_travel=True, verify=_verify, model_rel_tol=KC_MODEL_TOL))


# -- the corner under a load case ------------------------------------------------------
def case_forces(model, p, a, mirror: bool):
    """The load case's forces on the corner over :data:`~suspopt.kinematics.compliance.
    LOADS` (contact point, wheel centre, no moment), ``a`` the strut loads' case inputs."""
    F_cp, F_wc, _ = model_corner_forces(model, p, a, mirror)
    return ca.vertcat(F_cp, F_wc, 0.0)


def _case_station(joints, mirror: bool) -> StationFunction:
    """(toe, camber) in deg under a load case: the station's kinematic angles plus the
    linear compliance times the case's forces; ``a`` = case inputs, then rates."""
    key = ("case", joints, mirror)
    if key not in _STATIONS:
        def build(model):
            F = load_compliance_function(model, joints)
            q, z = ca.SX.sym("q", 6), ca.SX.sym("z")
            p = ca.SX.sym("p", len(model.layout))
            a = ca.SX.sym("a", 6 + len(RATES) * len(joints))
            P, _ = model.layout.unpack(p)
            C = Corner(model.type, P, q, 0.0, model.side_sign)
            camber, toe = wheel_angles(C.R @ unit(P["spindle"] - P["wheel_center"]),
                                       model.side_sign)
            d = F(q, p, a[6:]) @ case_forces(model, p, a[:6], mirror)
            out = ca.vertcat(toe * DEG + d[RESPONSES.index("toe")],
                             camber * DEG + d[RESPONSES.index("camber")])
            return ca.Function("kc_case", [q, z, p, a], [out], {"cse": True})
        _STATIONS[key] = StationFunction(
            "kc_case_" + "_".join(j.name for j in joints) + ("_mirrored" if mirror else ""),
            2, build)
    return _STATIONS[key]


def _wheel_part(ctx, axle, state, case):
    """(case, mirrored) of ``<case>`` (the laden, outer wheel of a turn), ``<case>.inner``
    or ``.outer``: the strut loads' parts, one direction."""
    c, _, side = case.partition(".")
    (_, c, mirror), = parts(ctx, axle, state, case if side else f"{c}.outer")
    return c, mirror


def _under_case(k):
    def value(ctx, axle, state, z, case):
        joints = _joints(ctx, axle)
        st = ctx.problem.state(state)
        c, mirror = _wheel_part(ctx, axle, st, case)
        out = ctx.station(axle, _case_station(joints, mirror), z, state,
                          _case_paths(axle, st, c) + _rate_paths(axle, joints))
        return out[k]

    def verify(ctx, axle, state, z, case):
        zs = np.atleast_1d(np.asarray(z, float))
        st = ctx.problem.state(state)
        c, mirror = _wheel_part(ctx, axle, st, case)
        rows = ctx.memo(("kc_case", axle, st, c, mirror, zs.tobytes()),
                        lambda: _rig_case(ctx, axle, st, c, mirror, zs))
        col = rows[:, k]
        return float(col[0]) if np.ndim(z) == 0 else col
    return value, verify


def _rig_case(ctx, axle, state, case, mirror, zs):
    s = ctx.solver(axle, state)
    a = np.array([ctx.input(p) for p in _case_paths(axle, state, case)], float)
    load = np.asarray(case_forces(s.model, ca.DM(s.p), ca.DM(a), mirror), float).ravel()
    rig = _rig(ctx, axle, state)
    q = ctx.poses(axle, zs, state)
    out = []
    for k in range(zs.size):
        r = rig.equilibrium(q[:, k], *split_loads(load))["responses"]
        out.append([r[RESPONSES.index("toe")], r[RESPONSES.index("camber")]])
    return np.array(out)


def _case_names(values):
    return [c for c in case_names(values) if c.partition(".")[2] in ("",) + DIRECTIONS]


def _needs_case(axle, state, case):
    c, _, side = case.partition(".")
    return [paths.vehicle.wheelbase_mm, paths.load_state(state).cg_height_mm,
            paths.load_state(state).mass_kg, paths.axle(axle).unsprung_mass_kg,
            paths.load_case(c if side in ("",) + DIRECTIONS else case).ax_g]


for _k, _name in enumerate(("toe_deg", "camber_deg")):
    _fn, _verify = _under_case(_k)
    register(Quantity(
        "{axle}." + _name + ".{case}", "deg",
        f"{_name.split('_')[0]} of the corner under a load case on the K&C rig (contact-"
        "point height held): the kinematic angle plus the bushings' linear compliance "
        "times the case's tyre and wheel-centre forces; <case> the laden (outer) wheel, "
        ".inner / .outer each; verified by the nonlinear equilibrium at those forces",
        _fn, over_travel=True, verify=_verify, needs=_needs_case, cases=_case_names,
        model_rel_tol=KC_MODEL_TOL))
