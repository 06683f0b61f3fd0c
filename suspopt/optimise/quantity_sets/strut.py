"""MacPherson strut quantities: the damper-rod side load per load case, turn direction
and load state and its largest, the rod friction, and the spring axis' inclination,
offset and packaging clearance.

The side load is the condensed 3D strut balance of :mod:`suspopt.dynamics.strut` at the
knuckle pose of a travel station, as a station function of the station's pose
variables and the parameters (hardpoints, spring seats, load case) in the NLP. The
verification is another formulation: the equilibrium of the separate bodies (lower arm,
tie rod, knuckle with the strut tube, damper rod) with every joint reaction solved by
least squares (:mod:`suspopt.dynamics.strut_bodies`), on the continuation solver's poses
of the read-back optimised file, at every load case over the target's travel.

Parts: a load case with ``ay_g`` != 0 is applied as given and mirrored, so the corner
is once the inner and once the outer wheel; a name without ``@state`` covers every load
state. ``<axle>.strut_side_load_N`` is the largest over cases, directions and states,
``.<case>`` over a case's directions and the states, ``.<case>.inner`` / ``.outer`` one
direction. The NLP holds every part at every station to the target.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from ...dynamics.spring_axis import spring_axis_angles, spring_clearance
from ...dynamics.strut_bodies import body_loads
from ...dynamics.strut_loads import strut_function
from ...kinematics.model import AXES
from ..paths import paths
from ..quantities import Quantity, register
from ..stations import StationFunction


def _station(name, output, mirror):
    return StationFunction(name + ("_mirrored" if mirror else ""), 1,
                           lambda m: strut_function(m, (output,), mirror=mirror))


#: (as given, mirrored) station functions of the side load and the friction
SIDE_LOAD = tuple(_station("strut_side_load", "side_load_N", m) for m in (False, True))
FRICTION = tuple(_station("strut_friction", "friction_N", m) for m in (False, True))
ROD = ("guide_below_top_mm", "guide_spacing_mm", "friction_coefficient")
DIRECTIONS = ("inner", "outer")


def load_cases(values) -> list[str]:
    """The study's load-case names (from its inputs ``load_cases.<name>.ax_g``)."""
    return [p.split(".")[1] for p in values if p.startswith("load_cases.")
            and p.endswith(".ax_g")]


def case_names(values) -> list[str]:
    """What fills ``{case}``: each load case, and for one with ``ay_g`` != 0 its inner
    and outer wheel (``<case>.inner``, ``<case>.outer``)."""
    out = []
    for c in load_cases(values):
        out.append(c)
        if values.get(paths.load_case(c).ay_g, 0.0) not in (0.0, None):
            out += [f"{c}.{d}" for d in DIRECTIONS]
    return out


def _case_paths(axle, state, case, rod=False):
    out = [paths.load_case(case).ax_g, paths.load_case(case).ay_g,
           paths.load_case(case).vertical_factor, paths.load_state(state).mass_kg,
           paths.load_state(state).front_fraction, paths.axle(axle).unsprung_mass_kg]
    return out + ([paths.axle(axle).strut[k] for k in ROD] if rod else [])


def parts(ctx, axle, state, case=None) -> list[tuple[str, str, bool]]:
    """(load state, load case, mirrored) of every part of a side-load name. Whether a
    case has two directions is decided by the study's value of its ``ay_g``; as given,
    the corner is the inner wheel when the turn is toward its side."""
    pr = ctx.problem
    states = [pr.state(state)] if state else list(pr.states)
    if case is None:
        picks = [(c, None) for c in load_cases(pr.inputs.paths())]
    else:
        c, _, side = case.partition(".")
        picks = [(c, side or None)]
    sign = pr.axles[axle].hardpoints.side_sign
    out = []
    for st in states:
        for c, side in picks:
            ay = pr.inputs.get(paths.load_case(c).ay_g).value
            if ay == 0.0:
                out.append((st, c, False))
                continue
            inner_mirrored = sign * ay < 0
            if side is None:
                out += [(st, c, False), (st, c, True)]
            else:
                out.append((st, c, inner_mirrored if side == "inner" else not inner_mirrored))
    return out


def _stack(vals):
    if isinstance(vals[0], (ca.MX, ca.SX)):
        return ca.vertcat(*vals)
    return np.concatenate([np.atleast_1d(v) for v in vals], axis=0)


def _per_case(fns, rod):
    def value(ctx, axle, state, z, case=None):
        return _stack([ctx.station(axle, fns[m], z, st, _case_paths(axle, st, c, rod))
                       for st, c, m in parts(ctx, axle, state, case)])
    return value


def _by_bodies(output, rod):
    """The verification: :func:`~suspopt.dynamics.strut_bodies.body_loads` on the
    continuation solver's poses, one row per part."""
    def verify(ctx, axle, state, z, case=None):
        zs = np.atleast_1d(np.asarray(z, float))
        rows = []
        for st, c, m in parts(ctx, axle, state, case):
            def solve(st=st, c=c, m=m):
                v = dict(zip(("ax_g", "ay_g", "vertical_factor", "mass_kg", "front_fraction",
                              "unsprung_mass_kg"),
                             (ctx.input(p) for p in _case_paths(axle, st, c))))
                v["ay_g"] = -v["ay_g"] if m else v["ay_g"]
                r = {k: ctx.input(paths.axle(axle).strut[k]) for k in ROD} if rod else None
                return body_loads(ctx.solver(axle, st), ctx.poses(axle, zs, st), [v], r)
            b = ctx.memo(("strut_bodies", axle, st, c, m, rod, zs.tobytes()), solve)
            rows.append(b[output][0])
        out = np.vstack(rows)
        return out[:, 0] if np.ndim(z) == 0 else out
    return verify


def _macpherson(axle):
    # only a MacPherson corner has a top mount: elsewhere this path does not exist
    return [paths.axle(axle).hardpoint("strut_top").x]


def _vehicle(axle, state):
    return _macpherson(axle) + [paths.vehicle.wheelbase_mm, paths.load_state(state).cg_height_mm,
                                paths.load_state(state).mass_kg, paths.axle(axle).unsprung_mass_kg]


def _needs_cases(rod):
    def needs(axle, state, case=None):
        out = _vehicle(axle, state) + ([paths.axle(axle).strut[k] for k in ROD] if rod else [])
        if case is None:
            return out + ["load_cases.*.ax_g"]
        c, _, side = case.partition(".")
        # an unknown direction names a path no study has
        return out + [paths.load_case(c if side in ('',) + DIRECTIONS else case).ax_g]
    return needs


def _point(ctx, axle, name):
    return ca.vertcat(*(ctx.input(paths.axle(axle).hardpoint(name).axis(a)) for a in AXES))


def _side_sign(ctx, axle):
    return ctx.problem.axles[axle].hardpoints.side_sign


def _numeric(v):
    """A CasADi number (numeric context) as float or array; expressions unchanged."""
    if isinstance(v, ca.DM):
        a = np.array(v, float).ravel()
        return float(a[0]) if a.size == 1 else a
    return v


def _angles(ctx, axle):
    return spring_axis_angles(*(_point(ctx, axle, n) for n in
                                ("strut_top", "strut_lower", "spring_upper", "spring_lower")),
                              _side_sign(ctx, axle))


def _clearance(ctx, axle, state, z):
    pre = paths.axle(axle).strut
    pts = [_point(ctx, axle, n) for n in
           ("strut_top", "strut_lower", "spring_upper", "spring_lower")]
    lo, gd = spring_clearance(*pts, _side_sign(ctx, axle),
                              ctx.input(pre.spring_inner_diameter_mm),
                              ctx.input(pre.damper_body_diameter_mm),
                              ctx.input(pre.guide_below_top_mm))
    return _numeric(ca.vertcat(lo, gd))


# each load-case quantity: the largest over the cases, and one per case and direction
_HOW = ("; every load state unless @state; verified by each body's equilibrium (arm, tie "
        "rod, knuckle, rod) on the re-solved poses")
for _name, _what, _fns, _out, _friction in (
        ("strut_side_load_N", "damper-rod side load at the top mount (normal to the strut "
         "axis)", SIDE_LOAD, "side_load_N", False),
        ("strut_friction_N", "rod guide and piston sliding friction", FRICTION, "friction_N",
         True)):
    register(Quantity("{axle}." + _name, "N", f"{_what}, largest over the load cases and both turn "
                      f"directions{_HOW}",
                      _per_case(_fns, _friction), over_travel=True, parts="largest",
                      verify=_by_bodies(_out, _friction), needs=_needs_cases(_friction)))
    register(Quantity("{axle}." + _name + ".{case}", "N",
                      f"{_what} in one load case, the larger of its two turn directions "
                      f"(.inner / .outer: one){_HOW}",
                      _per_case(_fns, _friction), over_travel=True, parts="largest",
                      verify=_by_bodies(_out, _friction), needs=_needs_cases(_friction),
                      cases=case_names))
register(Quantity(
    "{axle}.spring_inclination_deg", "deg",
    "spring axis to strut axis in the strut's front view, + lower seat outboard",
    lambda ctx, axle, state, z: _numeric(_angles(ctx, axle)[0]),
    needs=lambda axle, state: _macpherson(axle)))
register(Quantity(
    "{axle}.spring_offset_mm", "mm",
    "spring upper seat from the top-mount pivot along the outboard front-view normal",
    lambda ctx, axle, state, z: _numeric(_angles(ctx, axle)[1]),
    needs=lambda axle, state: _macpherson(axle)))
register(Quantity(
    "{axle}.spring_clearance_mm", "mm",
    "radial room between the coil's inside and the damper body, smallest of the lower "
    "seat and the rod guide (negative: they clash)", _clearance, parts="smallest",
    needs=lambda axle, state: _macpherson(axle) + [
        paths.axle(axle).strut[k] for k in ("spring_inner_diameter_mm",
                                           "damper_body_diameter_mm",
                                           "guide_below_top_mm")]))
