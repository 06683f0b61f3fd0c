"""Shared rules for input tables: strict pydantic models and one-line error messages.

Every table a user writes (hardpoint files, study files) is a :class:`Strict` model:
unknown keys are refused, strings are never coerced into numbers, ``inf``/``nan`` are
refused, and a number outside the plausible range of its field (its :class:`InputMeta`)
is an error that says which typo it probably is. :func:`parse_model` turns a validation
failure into one :class:`~suspopt.errors.InputError` line naming the file, the dotted
key and the reason.
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass, replace
from typing import Annotated

from pydantic import AfterValidator, BaseModel, ConfigDict, ValidationError, field_validator

from .errors import InputError

@dataclass(frozen=True)
class InputMeta:
    """What a field of an input table is, declared on the field itself
    (``Annotated[float | None, InputMeta("N/mm", "coil spring rate", ...)]``): the study
    input registry, the plausibility check, the reference pages and the corner model's
    parameter layout are generated from it.

    ``what``: the one-line description ``suspopt check --inputs`` shows (``{name}``: the
    key of its table, a load state's or load case's name); ``plausible``: (lowest,
    highest plausible value, what a value outside usually is); ``corner``: the corner
    file's ``table.field`` that gives the value when the study does not (the one of its
    axle, or the one all corner files agree on) and that the corner model reads;
    ``param``: on a corner-file field, the corner model's parameter it is; ``rate``: a
    variable the convex rate layer can move; ``integer``: what it counts (a variable
    cannot move it); ``when``: the input exists only when that other field is given;
    ``default``: its value when the field is not given; ``name``: the path's last part
    for an input computed by a method (decorate the method with the InputMeta: it
    returns the value, :data:`ABSENT`, a table of inputs, or for ``many`` a list of
    (path, value, description)); ``registered`` False: a checked field that feeds
    another input rather than being one.
    """

    unit: str = "-"
    what: str = ""
    plausible: tuple[float, float, str] | None = None
    corner: str | None = None
    param: str | None = None
    rate: bool = False
    integer: str | None = None
    when: str | None = None
    default: float | None = None
    name: str | None = None
    many: bool = False
    registered: bool = True

    def __call__(self, method):
        method.input_meta = replace(self, name=self.name or method.__name__)
        return method


#: what an input-computing method returns when the study has no such input
ABSENT = object()


def input_meta(field) -> InputMeta | None:
    """The :class:`InputMeta` of a pydantic field, if it has one."""
    return next((m for m in field.metadata if isinstance(m, InputMeta)), None)


def check_plausible(meta: InputMeta | None, name: str, value: float) -> None:
    """Raise ``ValueError`` if ``value`` is outside the plausible range ``meta`` gives
    field ``name``."""
    if meta is None or meta.plausible is None or value is None:
        return
    lo, hi, what = meta.plausible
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
            check_plausible(input_meta(cls.model_fields[info.field_name]), info.field_name, v)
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
    keyed = False
    for part in loc:
        if keyed:                    # a table of tables: this part is its key
            keyed = False
            continue
        field = getattr(model, "model_fields", {}).get(part)
        if field is None:
            break
        ann = field.annotation
        sub = [a for a in getattr(ann, "__args__", (ann,)) if isinstance(a, type)
               and issubclass(a, BaseModel)]
        if not sub:
            break
        model = sub[0]
        keyed = getattr(ann, "__origin__", None) is dict
    return list(getattr(model, "model_fields", {}))
