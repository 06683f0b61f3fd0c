"""The report's model sections, registered once: a section's typed part of
``report_data.json``, the study's producer that computes it and the report's builder
that turns it into tables and figures are joined here by one :func:`register` call
(the producer and the builder attach themselves to it where they live: the producer
in the study, which may run the models, the builder in the report, which draws).

A section is produced only when the study evaluates the model it draws: when ``needs``
(a quantity name) has a value, and when its producer returns something.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from .base import Document


@dataclass(eq=False)
class Section:
    key: str                               # its part of report_data.json
    model: type[Document]                  # that part's type
    needs: str | None = None               # made only when this quantity has a value
    produce: Callable | None = None        # produce(ctxs, vals, problem, study) -> dict | None
    build: Callable | None = None          # build(results, data, part) -> report section

    def producer(self, fn: Callable) -> Callable:
        self.produce = fn
        return fn

    def builder(self, fn: Callable) -> Callable:
        self.build = fn
        return fn


#: every model section, in the report's order
SECTIONS: dict[str, Section] = {}


def register(key: str, model: type[Document], needs: str | None = None) -> Section:
    if key in SECTIONS:
        raise ValueError(f"report section {key!r} registered twice")
    SECTIONS[key] = Section(key, model, needs)
    return SECTIONS[key]

