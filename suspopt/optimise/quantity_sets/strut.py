"""MacPherson strut quantities: the damper-rod side load per load case and its largest,
the rod friction, and the spring axis' inclination, offset and packaging clearance.

The side load is the 3D strut balance of :mod:`suspopt.dynamics.strut` at the knuckle
pose of a travel station, as a station function: in the NLP it is an expression of the
station's pose variables and the parameters (hardpoints, spring seats, load case),
in the verification it is evaluated on the continuation solver's poses of the
read-back optimised file, at every load case over the target's travel.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from ...dynamics.spring_axis import spring_axis_angles, spring_clearance
from ...dynamics.strut_loads import strut_function
from ...kinematics.model import AXES
from ..inputs import point_path
from ..quantities import Quantity, register
from ..stations import StationFunction

SIDE_LOAD = StationFunction("strut_side_load", 1,
                            lambda m: strut_function(m, ("side_load_N",)))
FRICTION = StationFunction("strut_friction", 1, lambda m: strut_function(m, ("friction_N",)))
ROD = ("guide_below_top_mm", "guide_spacing_mm", "friction_coefficient")


def load_cases(values) -> list[str]:
    """The study's load-case names (from its inputs ``load_cases.<name>.ax_g``)."""
    return [p.split(".")[1] for p in values if p.startswith("load_cases.")
            and p.endswith(".ax_g")]


def _case_paths(axle, state, case, rod=False):
    paths = [f"load_cases.{case}.ax_g", f"load_cases.{case}.ay_g",
             f"load_cases.{case}.vertical_factor", f"load_states.{state}.mass_kg",
             f"load_states.{state}.front_fraction", f"axle.{axle}.unsprung_mass_kg"]
    return paths + ([f"axle.{axle}.strut.{k}" for k in ROD] if rod else [])


def _stack(vals):
    if isinstance(vals[0], (ca.MX, ca.SX)):
        return ca.vertcat(*vals)
    return np.concatenate([np.atleast_1d(v) for v in vals], axis=0)


def _per_case(fn, rod):
    def value(ctx, axle, state, z, case=None):
        st = ctx.problem.state(state)
        cases = [case] if case is not None else load_cases(ctx.problem.inputs.paths())
        vals = _stack([ctx.station(axle, fn, z, st, _case_paths(axle, st, c, rod))
                       for c in cases])
        return vals[0] if case is not None else vals
    return value


def _macpherson(axle):
    # only a MacPherson corner has a top mount: elsewhere this path does not exist
    return [point_path(axle, "strut_top", "x")]


def _vehicle(axle, state):
    return _macpherson(axle) + ["vehicle.wheelbase_mm", f"load_states.{state}.cg_height_mm",
                                f"load_states.{state}.mass_kg", f"axle.{axle}.unsprung_mass_kg"]


def _needs_cases(rod):
    def needs(axle, state, case=None):
        out = _vehicle(axle, state) + ([f"axle.{axle}.strut.{k}" for k in ROD] if rod else [])
        return out + [f"load_cases.{'*' if case is None else case}.ax_g"]
    return needs


def _point(ctx, axle, name):
    return ca.vertcat(*(ctx.input(point_path(axle, name, a)) for a in AXES))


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
    pre = f"axle.{axle}.strut."
    pts = [_point(ctx, axle, n) for n in
           ("strut_top", "strut_lower", "spring_upper", "spring_lower")]
    lo, gd = spring_clearance(*pts, _side_sign(ctx, axle),
                              ctx.input(pre + "spring_inner_diameter_mm"),
                              ctx.input(pre + "damper_body_diameter_mm"),
                              ctx.input(pre + "guide_below_top_mm"))
    return _numeric(ca.vertcat(lo, gd))


# each load-case quantity: the largest over the cases, and one per case
for _name, _what, _part, _friction in (
        ("strut_side_load_N", "damper-rod side load at the top mount (normal to the strut "
         "axis)", SIDE_LOAD, False),
        ("strut_friction_N", "rod guide and piston sliding friction", FRICTION, True)):
    register(Quantity("{axle}." + _name, "N", f"{_what}, largest over the load cases",
                      _per_case(_part, _friction), over_travel=True, parts="largest",
                      needs=_needs_cases(_friction)))
    register(Quantity("{axle}." + _name + ".{case}", "N", f"{_what} in one load case",
                      _per_case(_part, _friction), over_travel=True,
                      needs=_needs_cases(_friction), cases=load_cases))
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
        f"axle.{axle}.strut.{k}" for k in ("spring_inner_diameter_mm",
                                           "damper_body_diameter_mm",
                                           "guide_below_top_mm")]))
