"""The report's content as one model that both the HTML and the PDF render: sections
of paragraphs, tables and figures (built by :mod:`.contents`), and the few texts more
than one section writes.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

from ..optimise.targets import target_kind


@dataclass
class Table:
    caption: str
    columns: list[str]
    rows: list[list[str]]
    numeric: list[bool] | None = None       # right-aligned columns
    row_class: list[str] | None = None      # "pass" / "fail" / ""
    number: int = 0


@dataclass
class Figure:
    key: str
    caption: str
    draw: Callable | None = None            # partial(figure function, its data)
    svg: str | None = None                  # a ready SVG (sweep plots)
    pdf: bytes | None = None
    number: int = 0


@dataclass
class Section:
    id: str
    title: str
    blocks: list = field(default_factory=list)


@dataclass
class Document:
    title: dict
    summary: list[str]
    sections: list[Section]


def _goal(t) -> str:
    """The goal as the study file gives it (its digits, not a table's)."""
    return target_kind(t.kind).goal_text(t.goal, t.tolerance)


def _where(t) -> str:
    o = t.over_travel_mm
    if not o:
        return "design"
    return f"±{o[1]:g} mm" if o[0] == -o[1] else f"{o[0]:g} to {o[1]:g} mm"


def status_label(results) -> str:
    """The status as a reader should read it: an analyse-mode run solved nothing, so it
    is "analysed" (``results.json`` keeps the solver's ``optimal``, docs/getting-started.md)."""
    if results.mode == "analyse" and results.status == "optimal":
        return "analysed"
    return results.status
