"""``[[choose]]``: a study made once per combination of the chosen values, each one
validated and its problem built before anything is solved."""

from __future__ import annotations

import copy
import itertools
from typing import Callable

from ..errors import InputError
from ..validation import parse_model
from .schema.study import Choices


def alternatives(file: str, data: dict, choose, study: Callable[[dict], object]) -> list:
    """Every alternative as (the values set, its study), the first one first; ``study``
    makes a study of a variant of the file's data (errors name the value that made
    them)."""
    spec = parse_model(Choices, {"choose": choose}, "", file)   # the key may be unset
    for k, c in enumerate(spec.choose):
        if not _settable(data, c.key):
            raise InputError(f"{c.key!r} is not a value of a table the study has",
                             file=file, key=f"choose[{k}].key")
    try:                     # the file as written (a chosen key may be left out of it)
        study(data).problem()
    except InputError as err:
        if not (err.reason == "missing key" and err.key in {c.key for c in spec.choose}):
            raise
    first = {c.key: c.values[0] for c in spec.choose}
    for i, c in enumerate(spec.choose):              # each value alone first: exact keys
        for j, v in enumerate(c.values):
            try:
                study(_with(data, first | {c.key: v})).problem()
            except InputError as err:
                raise InputError(f"with {c.key} = {v!r}: {err.key + ': ' if err.key else ''}"
                                 f"{err.reason}", file=file,
                                 key=f"choose[{i}].values[{j}]") from None
    alts = []
    for combo in itertools.product(*(c.values for c in spec.choose)):
        over = dict(zip((c.key for c in spec.choose), combo))
        try:
            alt = study(_with(data, over))
            alt.problem()
        except InputError as err:
            what = ", ".join(f"{k} = {v!r}" for k, v in over.items())
            raise InputError(f"with {what}: {err.key + ': ' if err.key else ''}{err.reason}",
                             file=file, key="choose") from None
        alts.append((over, alt))
    return alts


def _settable(data: dict, key) -> bool:
    """Whether a dotted key names a value in a table of ``data`` (existing or not)."""
    node = data
    for part in key.split(".")[:-1]:
        node = node.get(part) if isinstance(node, dict) else None
    return isinstance(node, dict)


def _with(data: dict, over: dict) -> dict:
    """A copy of the study data with dotted keys set."""
    out = copy.deepcopy(data)
    for key, value in over.items():
        node = out
        *head, leaf = key.split(".")
        for part in head:
            node = node[part]
        node[leaf] = value
    return out
