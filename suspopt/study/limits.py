"""Limits on what a study file may ask for, beyond each field's own range.

A value a chassis engineer could write passes; one that would overflow the scaled NLP
(``equal = 1e308``), ask for more precision than a double and the verification resolve
(``tolerance = 1e-300``), let a variable leave the range its input is accepted in
(``range = [-1e308, 1e308]``), or allocate memory without bound (``verify_spacing_mm =
1e-9``) is refused with one :class:`~suspopt.errors.InputError` line. The rules (README,
"Study files"):

- a target's ``equal``, ``min``, ``max``, ``tolerance`` and ``margin`` lie within
  :data:`MAX_MAGNITUDE` times the nominal scale of the quantity's unit
  (:data:`~suspopt.optimise.quantities.UNIT_SCALE`: mm 10, deg 1, N 100 ...), and a
  tolerance is at least :data:`MIN_TOLERANCE` times it;
- a variable's bounds (and those its ties move to) lie where its input is accepted: a
  hardpoint coordinate within 100 m of the origin, a field's own range and plausible range
  (its field's :class:`~suspopt.validation.InputMeta`), else within :data:`MAX_MAGNITUDE` times the unit's
  scale;
- a target makes at most :data:`MAX_NLP_STATIONS` NLP stations and
  :data:`MAX_VERIFY_STATIONS` verification stations from ``[solver]`` spacings;
- target names are unique: a quantity targeted more than once without names is numbered
  ``<quantity>#2``, ``#3`` ...; a given name may not be another target's quantity, with or
  without such a number.
"""

from __future__ import annotations

import math
import re

import annotated_types as at

from ..errors import InputError
from ..geometry.hardpoints import MAX_COORDINATE_MM
from ..optimise.quantities import UNIT_SCALE
from .registry import declaration

MAX_MAGNITUDE = 1e6       # x the unit's nominal scale: mm 10 km, deg 1e6, N 1e8 N
MIN_TOLERANCE = 1e-6      # x the scale: the bound slack the verification judges with
MAX_NLP_STATIONS = 1001   # per target from station_spacing_mm (explicit stations: 200)
MAX_VERIFY_STATIONS = 10001   # per target from verify_spacing_mm: 1000 mm at 0.1 mm


def _scale(unit: str) -> float:
    return UNIT_SCALE.get(unit, 1.0)


def check_target_values(t, ref, *, file: str, key: str) -> None:
    """A target's numbers against its quantity's unit scale."""
    unit = ref.quantity.unit
    scale = _scale(unit)
    limit = MAX_MAGNITUDE * scale
    for fld in ("equal", "min", "max", "tolerance", "margin"):
        v = getattr(t, fld)
        if v is not None and abs(v) > limit:
            raise InputError(f"{v:g} {unit} is not a plausible value of {ref.name}: at most "
                             f"{limit:g} {unit} in magnitude ({MAX_MAGNITUDE:g} x the "
                             f"unit's scale {scale:g})", file=file, key=f"{key}.{fld}")
    floor = MIN_TOLERANCE * scale
    if t.tolerance is not None and t.tolerance < floor:
        raise InputError(f"{t.tolerance:g} {unit} is finer than the verification resolves: "
                         f"at least {floor:g} {unit} ({MIN_TOLERANCE:g} x the unit's scale "
                         f"{scale:g})", file=file, key=f"{key}.tolerance")


def station_count(a: float, b: float, step: float, *, limit: int, what: str, target_key: str,
                  file: str, key: str) -> None:
    """Refuse a spacing that would make more than ``limit`` stations over [a, b]."""
    n = (b - a) / step + 1            # a float: inf or huge is compared, never allocated
    if not n <= limit:
        raise InputError(f"{step:g} mm over the {b - a:g} mm of travel of {target_key} "
                         f"makes {n:.3g} {what} stations, more than {limit}: give a larger "
                         "spacing", file=file, key=key)


# -- variables --------------------------------------------------------------------------
def input_domain(path: str, unit: str) -> tuple[float, float, bool, bool, str]:
    """Where the input ``path`` is accepted: (low, high, low open, high open, why)."""
    parts = path.split(".")
    if parts[0] == "axle" and len(parts) == 5 and parts[2] == "hardpoints":
        return (-MAX_COORDINATE_MM, MAX_COORDINATE_MM, False, False,
                f"a hardpoint lies within {MAX_COORDINATE_MM / 1e3:g} m of the origin")
    limit = MAX_MAGNITUDE * _scale(unit)
    lo, hi, lo_open, hi_open, why = -limit, limit, False, False, \
        f"{MAX_MAGNITUDE:g} x the scale of {unit}"
    meta, field = declaration(path) or (None, None)
    for m in field.metadata if field is not None else ():
        if isinstance(m, (at.Gt, at.Ge)):
            v = float(m.gt if isinstance(m, at.Gt) else m.ge)
            if v >= lo:
                lo, lo_open, why = v, isinstance(m, at.Gt), "the study file's range"
        elif isinstance(m, (at.Lt, at.Le)):
            v = float(m.lt if isinstance(m, at.Lt) else m.le)
            if v <= hi:
                hi, hi_open, why = v, isinstance(m, at.Lt), "the study file's range"
    if meta is not None and meta.plausible is not None:
        plo, phi, what = meta.plausible
        if plo > lo:
            lo, lo_open, why = plo, False, f"plausible for {what}"
        if phi < hi:
            hi, hi_open, why = phi, False, f"plausible for {what}"
    return lo, hi, lo_open, hi_open, why


def check_variable_bounds(path: str, unit: str, lo: float, hi: float, *, file: str,
                          key: str | tuple[str, str]) -> None:
    """A variable's bounds (absolute) inside its input's domain (``key``: where each
    bound was written, one for both or (lower's, upper's))."""
    dlo, dhi, lo_open, hi_open, why = input_domain(path, unit)
    keys = (key, key) if isinstance(key, str) else key
    for v, key in zip((lo, hi), keys):
        below = v < dlo or (lo_open and v == dlo)
        above = v > dhi or (hi_open and v == dhi)
        if below or above or not math.isfinite(v):
            span = f"{'(' if lo_open else '['}{dlo:g}, {dhi:g}{')' if hi_open else ']'}"
            raise InputError(f"{path} would reach {v:g} {unit}, outside {span} ({why})",
                             file=file, key=key)


# -- names --------------------------------------------------------------------------------
NUMBERED = re.compile(r"#\d+$")


def target_names(targets, limits: list[str], *, file: str) -> list[str]:
    """Unique names of the ``[[targets]]`` then of the ``[adjuster.limits]`` targets
    (``limits``: their quantities): see the module's rules."""
    automatic: dict[str, str] = {}              # quantity -> the first target naming it
    for k, t in enumerate(targets):
        if t.name is None:
            automatic.setdefault(t.quantity, f"targets[{k}]")
    for q in limits:
        automatic.setdefault(q, f"the [adjuster.limits] {q.split('.', 1)[-1]} target")
    given: dict[str, int] = {}
    for k, t in enumerate(targets):
        if t.name is None:
            continue
        if t.name in given:
            raise InputError(f"{t.name!r} names targets[{given[t.name]}] already: target "
                             "names must be unique", file=file, key=f"targets[{k}].name")
        base = NUMBERED.sub("", t.name)
        owner = automatic.get(base)
        if owner is not None:
            raise InputError(f"{t.name!r} is the automatic name of {owner} (its quantity, "
                             "numbered #2, #3 ... when repeated): give another name",
                             file=file, key=f"targets[{k}].name")
        given[t.name] = k
    taken = set(given)
    out = []
    for t in list(targets) + [None] * len(limits):
        name = t.name if t is not None and t.name is not None else None
        if name is None:
            base = t.quantity if t is not None else limits[len(out) - len(targets)]
            name, n = base, 1
            while name in taken:
                n += 1
                name = f"{base}#{n}"
        taken.add(name)
        out.append(name)
    return out
