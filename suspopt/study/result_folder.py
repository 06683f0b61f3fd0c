"""A run's result folder, the run's recorder (:class:`suspopt.documents.recorder.
Recorder`): checked before any solving, then the one case -- the optimised hardpoint
files, their K&C tables (``<axle>_kc.csv``, ``<axle>_kc.xlsx``), ``results.json``,
``report_data.json`` and the reports -- written together, or nothing. The folder is replaced as a whole (the files in it that suspopt did not write
are carried over); one that holds another study's results is refused unless forced.
"""

from __future__ import annotations

import json
from pathlib import Path

# the runner first: the quantity registry is in the order its modules are imported,
# and results.json lists the quantities in that order
from .runner import StudyResult  # noqa: I001
from ..atomic import OutputSet
from ..axles import AXLES
from ..documents.base import parse
from ..documents.report_curves import CURVES, csv_text
from ..documents.report_data import REPORT_DATA, ReportData
from ..documents.results import RESULTS, Results
from ..errors import InputError, SuspoptError
from ..kinematics.kc_tables import kc_tables, require_xlsx
from .loader import Study
from .report_data import collect

REPORTS = ("report.html", "report.pdf")      # drawn by suspopt.report (a layer above)
KC_FILES = ("{axle}_kc.csv", "{axle}_kc.xlsx")   # the optimised corner's K&C tables
MAX_RESULTS_BYTES = 64 << 20


class ResultFolder:
    """``render(results, data, folder) -> {file name: bytes}`` draws the reports from the
    two documents as written (without it, or with ``reports=False``, none are);
    ``draw_ahead(results, data)``, when given, is told of them as soon as they exist,
    before the K&C tables are made (it may start drawing meanwhile)."""

    def __init__(self, study: Study, out_dir, *, reports: bool = True, force: bool = False,
                 render=None, draw_ahead=None):
        self.study, self.render = study, render if reports else None
        self.draw_ahead = draw_ahead if reports else None
        outs = OutputSet(inputs=[study.file] + [f for hp in study.hardpoints.values()
                                                for f in hp.sources])
        folder = outs.add_folder(out_dir, key="out", whole=True)
        earlier = _earlier(study, folder, force)
        files = {RESULTS: outs.add(folder / RESULTS, key="out"),
                 REPORT_DATA: outs.add(folder / REPORT_DATA, key="out"),
                 CURVES: outs.add(folder / CURVES, key="out")}
        for name in REPORTS if reports else ():
            files[name] = outs.add(folder / name, key="out")
        for axle, hp in study.hardpoints.items():
            name = f"{axle}_{Path(hp.file).stem}_optimised.toml"
            files[axle] = outs.add(folder / name, key="out")
            require_xlsx()
            for pattern in KC_FILES:
                kc = pattern.format(axle=axle)
                files[kc] = outs.add(folder / kc, key="out")
        written = {p.name for p in files.values()}
        for name in [*REPORTS, *earlier]:        # an earlier run's, not this one's: not kept
            if name not in written:
                outs.discard(folder / name)
        self.outs, self.files, self.folder = outs, files, folder

    def record(self, result: StudyResult, phase=None) -> None:
        """The hardpoint files, results.json, report_data.json, its curves as CSV and
        the reports; ``phase(text)`` hears what is being made."""
        files = self.files
        phase = phase or (lambda text: None)
        result.hardpoint_files = {a: files[a].name for a in result.hardpoint_texts}
        data = report_data(result).text()
        # the curves and the reports from the documents as a reader will find them
        read = ReportData.of(json.loads(data), files[REPORT_DATA])
        if self.draw_ahead:              # the figures need the report data, not the tables
            self.draw_ahead(parse(Results, json.loads(result.document().text()),
                                  files[RESULTS]), read)
        if result.hardpoint_texts:
            phase("making the K&C tables of the optimised corners")
        tables = kc_blobs(result)
        for axle in result.hardpoint_texts:         # none this time: an earlier run's go
            for name in (p.format(axle=axle) for p in KC_FILES):
                if name not in tables:
                    self.outs.discard(files[name])
        text = result.document().text()          # with the tables' warnings
        curves = csv_text(read)
        reports = {}
        if self.render:
            reports = self.render(parse(Results, json.loads(text), files[RESULTS]), read,
                                  self.folder)
        with self.outs.transaction() as tx:
            for axle, hp_text in result.hardpoint_texts.items():
                tx.write_text(files[axle], hp_text)
            for name, blob in tables.items():
                tx.write_bytes(files[name], blob)
            tx.write_text(files[RESULTS], text)
            tx.write_text(files[REPORT_DATA], data)
            tx.write_text(files[CURVES], curves)
            for name, blob in reports.items():
                tx.write_bytes(files[name], blob)

    def close(self) -> None:
        """Nothing is held between the check and the write (the folder is swapped in
        whole by :meth:`record`)."""


def kc_blobs(result: StudyResult) -> dict[str, bytes]:
    """The K&C tables of each optimised corner, on the files as written and read back
    (the verification's context), by file name. A corner the tables cannot be made of
    (a failed design that does not close over travel, a rig without equilibrium) gets
    none, and a warning saying why; a default range narrowed to close is a warning too."""
    out = {}
    for axle in result.hardpoint_texts:
        try:
            t = kc_tables(result.context.hardpoints[axle])
            csv, xlsx = t.csv_bytes(), t.xlsx_bytes()
        except SuspoptError as err:
            result.warnings.append(f"{axle}: K&C tables not written: {err.reason}")
            continue
        result.warnings += [f"{axle}: K&C tables: {note}" for note in t.notes]
        csv_name, xlsx_name = (p.format(axle=axle) for p in KC_FILES)
        out[csv_name], out[xlsx_name] = csv, xlsx
    return out


def report_data(result: StudyResult) -> ReportData:
    """What the report draws (:mod:`.report_data`)."""
    return collect(result.problem, result.study, result.nlp.values, result.context,
                   result.quantities)


def _earlier(study: Study, folder: Path, force: bool) -> list[str]:
    """The optimised hardpoint files (and their K&C tables) an earlier run of this study
    wrote in ``folder``;
    InputError when the folder holds another study's results (unless ``force``)."""
    path = folder / RESULTS
    if not path.is_file():
        return []
    try:
        if path.stat().st_size > MAX_RESULTS_BYTES:
            raise ValueError("too large")
        doc = json.loads(path.read_text(encoding="utf-8"))
        name, sha = doc["study"], doc.get("study_sha256")
        hp = doc.get("hardpoint_files") or {}
        if not isinstance(name, str) or not isinstance(hp, dict):
            raise ValueError("not a suspopt result")
    except (OSError, ValueError, KeyError, TypeError, RecursionError):
        if force:
            return []
        raise InputError("holds a results.json that is not a suspopt result; refusing "
                         "to replace the folder (--force replaces it)", file=str(folder),
                         key="out") from None
    stale = [v for v in hp.values() if isinstance(v, str) and v == Path(v).name
             and v.endswith("_optimised.toml")]
    stale += [p.format(axle=a) for a in hp if a in AXLES for p in KC_FILES]
    same = name == study.name and (sha == study.sha256 or _same_file(folder, study.file))
    if same or force:
        return stale
    other = name if name != study.name else f"{name}, from another study file"
    raise InputError(f"holds the results of another study ({other}); refusing to "
                     f"replace them (--force replaces them, or give another --out)",
                     file=str(folder), key="out")


def _same_file(folder: Path, study_file) -> bool:
    """Whether the folder's results came from ``study_file`` (report_data.json names it,
    as given on the command line: absolute, or relative to where the run started)."""
    try:
        path = folder / REPORT_DATA
        if path.stat().st_size > MAX_RESULTS_BYTES:
            return False
        given = json.loads(path.read_text(encoding="utf-8")).get("study_file")
        return isinstance(given, str) and bool(given) and Path(given).is_file() and \
            Path(given).samefile(study_file)
    except (OSError, ValueError, AttributeError, RecursionError):
        return False
