"""A study's inputs, generated from the schema: every field declared an input
(:class:`~suspopt.validation.InputMeta`) gives one, at its table path and key.

A declared field's value is the study's, else its declared ``default``, else its
corner file's (``corner``: the one of its axle in an ``[axle.<axle>]`` table, the one
all corner files agree on elsewhere), else NaN. A method decorated with an InputMeta
computes an input (a method with a field's name gives that field's input); a ClassVar
InputMeta is an input the study does not set (a corner file's). :func:`param_source`
says which input feeds each parameter of the corner model, from the same declarations.
"""

from __future__ import annotations

import typing
from dataclasses import dataclass, replace
from functools import cache

from pydantic import BaseModel

from ..errors import InputError
from ..geometry import HardpointSet
from ..geometry.hardpoints import PARAM_TABLES
from ..optimise.inputs import Input
from ..optimise.paths import paths
from ..validation import ABSENT, InputMeta, input_meta
from .schema.study import StudyFile


@dataclass(frozen=True)
class Context:
    """What an input's value may come from besides its own table."""

    spec: StudyFile
    hps: dict[str, HardpointSet]           # the corner files, by axle
    file: str
    key: str | None = None                 # the table's key (an axle, a state, a case)
    hp: HardpointSet | None = None         # an [axle.<axle>] table's corner file

    def corner(self, attr: str, path: str):
        """The corner files' value of ``attr`` (``table.field``) for the input ``path``:
        this axle's, else the one they all agree on."""
        table, field = attr.split(".")
        if self.hp is not None:
            return getattr(getattr(self.hp, table), field)
        vals = {getattr(getattr(hp, table), field) for hp in self.hps.values()} - {None}
        if len(vals) > 1:
            raise InputError(f"the hardpoint files disagree ({', '.join(map(str, vals))}): "
                             "give it in the study", file=self.file, key=path)
        return vals.pop() if vals else None


def study_inputs(spec: StudyFile, hps: dict[str, HardpointSet], file: str) -> list[Input]:
    """Every numeric input of a study, in the schema's order."""
    out: list[Input] = []
    _walk(spec, "", Context(spec, hps, file), out)
    return out


@cache
def _declared(cls) -> tuple[tuple[str, InputMeta, bool], ...]:
    """The inputs a model class declares besides its fields: (attribute, meta, whether
    a method computes it)."""
    out = []
    for klass in reversed(cls.__mro__):
        for attr, v in vars(klass).items():
            if isinstance(v, InputMeta):
                out.append((attr, replace(v, name=v.name or attr), False))
            elif isinstance(getattr(v, "input_meta", None), InputMeta):
                out.append((attr, v.input_meta, True))
    return tuple(out)


def _walk(model: BaseModel, prefix: str, ctx: Context, out: list[Input]) -> None:
    cls = type(model)
    computed = {m.name for _, m, method in _declared(cls) if method}
    for name, field in cls.model_fields.items():
        if name in computed:
            continue
        value, meta = getattr(model, name), input_meta(field)
        if meta is not None:
            if meta.registered and (meta.when is None or getattr(model, meta.when) is not None):
                _add(out, prefix + name, value, meta, ctx, model, field.description)
        else:
            _children(value, prefix + name, ctx, out)
    for attr, meta, method in _declared(cls):
        if not method:                                  # a corner file's alone
            _add(out, prefix + meta.name, None, meta, ctx, model, None)
            continue
        member = getattr(cls, attr)
        value = member(model, ctx)
        if value is ABSENT:
            continue
        if meta.many:                           # (path, value, what[, its own meta])
            for p, v, what, *own in value:
                m = own[0] if own else meta
                out.append(Input(str(p), _number(v), m.unit, what, m))
        elif isinstance(value, BaseModel):
            _walk(value, f"{prefix}{meta.name}.", ctx, out)
        else:
            _add(out, prefix + meta.name, value, meta, ctx, model, member.__doc__)


def _children(value, path: str, ctx: Context, out: list[Input]) -> None:
    """The inputs of a nested table (or of each entry of a table of tables)."""
    if isinstance(value, BaseModel):
        prefix = value.input_prefix(ctx) if hasattr(value, "input_prefix") else path
        if prefix is not None:
            _walk(value, prefix + ".", ctx, out)
    elif isinstance(value, dict):
        for key, v in value.items():
            if isinstance(v, BaseModel) and _has_inputs(type(v)):
                hp = ctx.hps.get(key) if getattr(v, "keyed_by_corner", False) else None
                _walk(v, f"{path}.{key}.", replace(ctx, key=key, hp=hp), out)
    elif isinstance(value, list):
        for v in value:
            if isinstance(v, BaseModel) and _has_inputs(type(v)):
                _walk(v, f"{path}.{v.name}.", replace(ctx, key=v.name), out)


def _add(out, path, value, meta: InputMeta, ctx: Context, model, description) -> None:
    if value is None and meta.default is not None:
        value = meta.default
    if value is None and meta.corner is not None:
        value = ctx.corner(meta.corner, path)
    what = meta.what.format(name=ctx.key, model=model, description=description or "")
    out.append(Input(path, _number(value), meta.unit, what, meta))


def _number(value) -> float:
    return float("nan") if value is None else float(value)


# -- the declarations by class: patterns and the corner model's parameters --------------
@cache
def _has_inputs(cls) -> bool:
    return any(p for p in _patterns(cls, ""))


def _models(annotation) -> tuple[type[BaseModel] | None, bool]:
    """The model a field leads to, and whether a key (dict key, list entry's name) comes
    first in its paths."""
    origin, args = typing.get_origin(annotation), typing.get_args(annotation)
    if origin in (dict, list):
        inner = args[-1] if args else None
        return (inner if isinstance(inner, type) and issubclass(inner, BaseModel) else None,
                True)
    for a in args or (annotation,):
        if isinstance(a, type) and issubclass(a, BaseModel):
            return a, False
    return None, False


def _patterns(cls, prefix: str) -> list[tuple[str, InputMeta, object]]:
    """(path pattern with ``*`` for each key, meta, the field or None) of every input a
    model class declares."""
    if prefix and hasattr(cls, "input_pattern"):      # a table whose inputs live elsewhere
        prefix = cls.input_pattern + "."
    out = []
    for name, field in cls.model_fields.items():
        meta = input_meta(field)
        if meta is not None:
            if meta.registered:
                out.append((prefix + name, meta, field))
            continue
        sub, keyed = _models(field.annotation)
        if sub is not None:
            out += _patterns(sub, f"{prefix}{name}.{'*.' if keyed else ''}")
    for _, meta, _ in _declared(cls):
        field = cls.model_fields.get(meta.name)
        if not meta.many and (field is None or _models(field.annotation)[0] is None):
            out.append((prefix + meta.name, meta, field))
    return out


@cache
def patterns() -> tuple[tuple[str, InputMeta, object], ...]:
    """Every input path a study can have, as a pattern (``axle.*.spring_rate_N_per_mm``):
    with its declaration and the schema field that carries its range (None for a
    computed one)."""
    return tuple(_patterns(StudyFile, ""))


def declaration(path: str) -> tuple[InputMeta, object] | None:
    """The declaration of the input at ``path`` (and its field), or None."""
    parts = path.split(".")
    for pattern, meta, field in patterns():
        pp = pattern.split(".")
        if len(pp) == len(parts) and all(a in ("*", b) for a, b in zip(pp, parts)):
            return meta, field
    return None


@cache
def _param_patterns() -> dict[str, str]:
    """Corner model parameter -> the pattern of the input that feeds it."""
    attr_param = {f"{t}.{n}": m.param for t, model in PARAM_TABLES.items()
                  for n, f in model.model_fields.items()
                  if (m := input_meta(f)) is not None and m.param}
    out = {}
    for pattern, meta, _ in patterns():
        if meta.corner in attr_param:
            out.setdefault(attr_param[meta.corner], pattern)
    return out


def param_source(axle: str, param: str, state: str) -> str:
    """The input path that feeds entry ``param`` of an axle model's parameter vector at
    load state ``state``: a hardpoint coordinate ``<point>.<x|y|z>``, or the input
    declared with the corner-file field of the parameter."""
    if "." in param:
        point, axis = param.split(".")
        return str(paths.axle(axle).hardpoint(point).axis(axis))
    pattern = _param_patterns()[param].split(".")
    keys = iter((axle,) if pattern[0] == "axle" else (state,))
    return ".".join(next(keys) if p == "*" else p for p in pattern)

