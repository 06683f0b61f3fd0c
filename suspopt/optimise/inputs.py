"""The input registry: every numeric study input by its dotted path, and where the
corner models read it.

A path names one number (``axle.front.hardpoints.uca_front.z``, ISO 8855 mm whatever
the hardpoint file's frame; ``axle.front.spring_rate_N_per_mm``; ``brakes.front_share``;
``load_states.laden.cg_height_mm``; built with :data:`suspopt.optimise.paths.paths`).
The study layer makes them from its schema's declarations (:mod:`suspopt.study.registry`),
including which path feeds each entry of an axle model's parameter vector, so the
optimiser and the numeric evaluation build ``p`` the same way; a variable is any input,
moved by the optimiser.
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass

from ..errors import InputError
from ..validation import InputMeta


@dataclass(frozen=True)
class Input:
    path: str
    value: float          # the study's (baseline) value
    unit: str
    description: str
    meta: InputMeta | None = None   # its declaration (range, role), see suspopt.validation

    @property
    def rate(self) -> bool:
        """A spring rate or bar stiffness: a variable of the convex rate layer."""
        return self.meta is not None and self.meta.rate


class InputSet:
    """Every numeric input of a study, by path (ordered as declared)."""

    def __init__(self, inputs: list[Input]):
        self._by_path = {i.path: i for i in inputs}

    def __contains__(self, path: str) -> bool:
        return path in self._by_path

    def __iter__(self):
        return iter(self._by_path.values())

    def __len__(self) -> int:
        return len(self._by_path)

    def paths(self) -> list[str]:
        return list(self._by_path)

    def get(self, path: str, *, file: str | None = None, key: str | None = None) -> Input:
        """The input at ``path``, or an InputError with the nearest known paths."""
        if path in self._by_path:
            return self._by_path[path]
        close = difflib.get_close_matches(path, self._by_path, n=1, cutoff=0.8)
        if close:
            hint = f"did you mean {close[0]!r}?"
        else:
            head = path.rsplit(".", 1)[0]
            # the names one level below head (a hardpoint's x, y, z once, as its point)
            same = list(dict.fromkeys(p[len(head) + 1:].split(".")[0] for p in self._by_path
                                      if p.startswith(head + ".")))
            hint = f"known under {head}: {', '.join(same[:16])}" \
                if same else "see `suspopt check --inputs`"
        raise InputError(f"unknown input path {path!r} ({hint})", file=file, key=key)
