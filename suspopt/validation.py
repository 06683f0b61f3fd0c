"""Shared rules for input tables: strict pydantic models and one-line error messages.

Every table a user writes (hardpoint files, study files) is a :class:`Strict` model:
unknown keys are refused, strings are never coerced into numbers, ``inf``/``nan`` are
refused, and a number outside the plausible range of its field (:data:`PLAUSIBLE`, by
field name, so one name means one thing everywhere) is an error that says which typo it
probably is. :func:`parse_model` turns a validation failure into one
:class:`~suspopt.errors.InputError` line naming the file, the dotted key and the reason.
"""

from __future__ import annotations

import difflib
from typing import Annotated

from pydantic import AfterValidator, BaseModel, ConfigDict, ValidationError, field_validator

from .errors import InputError

#: field name -> (lowest, highest plausible value, what a value outside usually is)
PLAUSIBLE: dict[str, tuple[float, float, str]] = {
    # [wheel], [spring], [vehicle] of hardpoint files; the same names in study files
    "loaded_radius_mm": (100.0, 800.0, "a loaded tyre radius (mm)"),
    "tyre_rate_N_per_mm": (20.0, 2000.0, "a tyre vertical rate (N/mm)"),
    "rate_N_per_mm": (1.0, 1000.0, "a coil-spring rate (N/mm)"),
    "spring_rate_N_per_mm": (1.0, 1000.0, "a coil-spring rate (N/mm)"),
    "free_length_mm": (20.0, 1500.0, "a spring free length (mm)"),
    "wheelbase_mm": (1000.0, 8000.0, "a wheelbase (mm)"),
    "cg_height_mm": (100.0, 3000.0, "a centre-of-gravity height (mm)"),
    "c_factor_mm_per_rev": (10.0, 200.0, "a rack travel per steering-wheel turn (mm/rev)"),
    # study files (DESIGN.md, "Study files")
    "mass_kg": (50.0, 60000.0, "a vehicle mass (kg)"),
    "unsprung_mass_kg": (1.0, 500.0, "an unsprung corner mass (kg)"),
    "damping_N_s_per_m": (10.0, 100000.0, "a wheel damping coefficient (N s/m)"),
    "arb_N_m_per_deg": (0.0, 20000.0, "an anti-roll-bar roll stiffness (N m/deg)"),
    "front_fraction": (0.0, 1.0, "a share of the weight (0 to 1)"),
    "front_share": (0.0, 1.0, "a share of the braking force (0 to 1)"),
    "speed_kmh": (1.0, 500.0, "a vehicle speed (km/h)"),
    "mu": (0.05, 3.0, "a tyre-road friction coefficient"),
    "reaction_time_s": (0.0, 10.0, "a driver reaction time (s)"),
    "build_up_time_s": (0.0, 10.0, "a brake build-up time (s)"),
    "ax_g": (-5.0, 5.0, "a longitudinal acceleration (g)"),
    "ay_g": (-5.0, 5.0, "a lateral acceleration (g)"),
    "vertical_factor": (0.0, 10.0, "a vertical load factor"),
    "overall_length_mm": (1000.0, 25000.0, "a vehicle length (mm)"),
    "roof_height_mm": (500.0, 5000.0, "a vehicle (roof) height (mm)"),
    "lever_mm": (20.0, 1000.0, "an anti-roll-bar lever arm (mm)"),
    "diameter_mm": (1.0, 200.0, "a diameter (mm)"),
    "active_length_mm": (50.0, 3000.0, "an anti-roll-bar active length (mm)"),
    "piston_radius_mm": (5.0, 150.0, "a cylinder bore radius (mm)"),
    "rod_radius_mm": (1.0, 100.0, "a piston-rod radius (mm)"),
    "accumulator_volume_l": (0.01, 50.0, "an accumulator volume (litres)"),
    "precharge_bar": (0.5, 500.0, "a gas precharge pressure (bar)"),
}


def check_plausible(name: str, value: float) -> None:
    """Raise ``ValueError`` if ``value`` is outside the plausible range of field ``name``."""
    if name not in PLAUSIBLE or value is None:
        return
    lo, hi, what = PLAUSIBLE[name]
    if not lo <= value <= hi:
        hint = ""
        if value < lo and lo <= value * 1000 <= hi:
            hint = " (in metres? suspopt reads millimetres)" if name.endswith("_mm") else \
                " (a unit typo?)"
        elif value > hi and lo <= value / 1000 <= hi:
            hint = " (in N/m? suspopt reads N/mm)" if name.endswith("_N_per_mm") else \
                " (a unit typo?)"
        raise ValueError(f"{value:g} is not plausible for {what}: expected "
                         f"{lo:g} to {hi:g}{hint}")


#: the longest name a user may give (a target's name, an input path, a quantity)
MAX_LABEL = 200


def one_line_label(v: str) -> str:
    """A name that the tables, the report and one-line errors can hold: one line of
    printable text (no newline, tab or control character), at most :data:`MAX_LABEL`."""
    if not v.strip():
        raise ValueError("must not be empty")
    bad = next((c for c in v if not c.isprintable()), None)
    if bad is not None:
        raise ValueError(f"must be one line of printable text (it holds {repr(bad)})")
    if len(v) > MAX_LABEL:
        raise ValueError(f"is {len(v)} characters long: at most {MAX_LABEL}")
    return v


#: a user-given name: non-empty, one printable line, at most MAX_LABEL characters
Label = Annotated[str, AfterValidator(one_line_label)]


class Strict(BaseModel):
    """Base of every user-written table."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True, allow_inf_nan=False)

    @field_validator("*")
    @classmethod
    def _plausible(cls, v, info):
        if isinstance(v, (int, float)) and not isinstance(v, bool):
            check_plausible(info.field_name, v)
        return v


def parse_model(model: type[BaseModel], data, key: str, file: str | None):
    """``model(**data)``, or one :class:`InputError` naming ``file``, ``key.field`` and why."""
    if not isinstance(data, dict):
        raise InputError("must be a table", file=file, key=key)
    try:
        return model(**data)
    except ValidationError as err:
        raise validation_error(err, model, key, file) from None


def validation_error(err: ValidationError, model, key: str, file: str | None) -> InputError:
    """The first, most telling error of a pydantic failure, as one InputError line."""
    # an unknown key explains a "missing" one next to it (a unit typo): report it first
    errors = sorted(err.errors(), key=lambda e: e["type"] != "extra_forbidden")
    e = errors[0]
    loc = dotted(([key] if key else []) + list(e["loc"]))
    msg = e["msg"]
    if e["type"] == "extra_forbidden":
        fields = _fields_at(model, e["loc"][:-1])
        close = difflib.get_close_matches(str(e["loc"][-1]), fields, n=1)
        hint = f"did you mean {close[0]!r}?" if close else f"allowed: {', '.join(fields)}"
        msg = f"unknown key ({hint})"
    elif e["type"] == "missing":
        msg = "missing key"
    elif e["type"] == "value_error":
        msg = msg.removeprefix("Value error, ")
    elif e["type"] in ("float_type", "int_type"):
        msg = _not_a_number(e.get("input"), msg)
    elif e["type"] == "finite_number":
        msg = "must be a finite number"
    return InputError(msg, file=file, key=loc)


def _not_a_number(value, msg: str) -> str:
    """Why ``value`` is not the number a field wants, in the user's terms."""
    if isinstance(value, str):
        return f"{value!r} is text, not a number"
    if isinstance(value, bool):
        return f"{str(value).lower()} is not a number"
    if isinstance(value, int):          # strict float refuses ints too large for a float
        return f"a {len(str(abs(value)))}-digit integer is too large for a number"
    if isinstance(value, (list, dict)):
        return f"expected a number, got a {'list' if isinstance(value, list) else 'table'}"
    return msg


def dotted(parts) -> str:
    """A location as the user writes it: ``targets[2].min``, ``axle.front.hardpoints``."""
    out = ""
    for p in parts:
        if p == "[key]":                    # pydantic's marker for a bad dict key
            continue
        out += f"[{p}]" if isinstance(p, int) else (f".{p}" if out else str(p))
    return out


def _fields_at(model, loc) -> list[str]:
    """Field names of the (nested) model at ``loc`` (best effort, for typo hints)."""
    for part in loc:
        field = getattr(model, "model_fields", {}).get(part)
        if field is None:
            break
        ann = field.annotation
        sub = [a for a in getattr(ann, "__args__", (ann,)) if isinstance(a, type)
               and issubclass(a, BaseModel)]
        if not sub:
            break
        model = sub[0]
    return list(getattr(model, "model_fields", {}))
