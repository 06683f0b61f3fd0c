"""The report's contents, in a fixed order: the results' sections, the corners', each
registered model section the study has (:mod:`suspopt.documents.sections`), the
solver's and the sweep plots. Built from ``results.json`` and ``report_data.json``
alone, read through their models (a report never solves); a section whose model the
study does not use is not built at all.
"""

from __future__ import annotations

from pathlib import Path

from ..documents.report_data import ReportData
from ..documents.results import Results
from ..documents.sections import SECTIONS
from .document import Document, Figure, Table, status_label
from .sections import (corners, design, handling, kc, members, models,  # noqa: F401
                       steering, summary)
from .sweeps import sweeps



def load(result_dir) -> tuple[Results, ReportData]:
    """(results, report data) of a result folder, typed: an InputError in one line
    (file, key, why) when they are not suspopt's."""
    return Results.read(result_dir), ReportData.read(result_dir)


def build(results: Results, data: ReportData, result_dir=None, warn=None) -> Document:
    """The document; ``warn(reason)`` hears of a sweep plot left out (the caller says
    whether that is a warning or an error)."""
    title = {"study": results.study, "description": results.description or "",
             "vehicle": data.vehicle, "date": data.date, "version": results.suspopt_version,
             "sha256": results.study_sha256, "status": results.status,
             "label": status_label(results), "study_file": data.study_file}
    sections = [summary.summary(results, data), summary.variables(results),
                summary.targets(results, data), corners.hardpoints(data),
                corners.geometry(data), corners.kinematics(results, data),
                design.kc_summary(results, data), steering.steering(data)]
    for key, s in SECTIONS.items():
        part = data.section(key)
        if part is not None and s.build is not None:
            sections.append(s.build(results, data, part))
    sections.append(summary.solver(results))
    if result_dir is not None:
        sections.append(sweeps(Path(result_dir), warn or (lambda reason: None)))
    sections = [s for s in sections if s is not None and s.blocks]
    nt = nf = 0
    for s in sections:
        for b in s.blocks:
            if isinstance(b, Table):
                nt += 1
                b.number = nt
            elif isinstance(b, Figure):
                nf += 1
                b.number = nf
    return Document(title, [], sections)
