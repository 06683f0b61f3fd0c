"""The design report as files: ``report.html`` (one self-contained file: inline CSS and
SVG, nothing fetched) and ``report.pdf`` (the same content, paginated), from a result
folder's ``results.json`` and ``report_data.json``.

The PDF renderer is ReportLab (pure Python, wheels with no system libraries: a fresh
``pip install`` produces PDFs anywhere; WeasyPrint would need the OS's pango). Its
figures are matplotlib's own PDF output, merged as vector page content with pypdf at
the places ReportLab reserved for them, so the PDF's figures are the HTML's, vector,
with the same fonts.
"""

from __future__ import annotations

import hashlib
import io
import json
import multiprocessing
import os
import sys
from collections import OrderedDict
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import jinja2  # noqa: E402

from pydantic import BaseModel  # noqa: E402

from .contents import build, load  # noqa: E402
from .document import Document, Figure  # noqa: E402

HTML, PDF = "report.html", "report.pdf"
TEMPLATES = Path(__file__).parent / "templates"
#: drawn figures by (function, data, format): a report redrawn from the same data in one
#: process (`run`, then `report`; a batch of runs) reuses them
_DRAWN: OrderedDict = OrderedDict()
_DRAWN_MAX = 64


def _cache_key(b: Figure, fmt: str) -> str:
    f = b.draw
    blob = json.dumps([b.key, f.func.__qualname__, f.args, fmt], sort_keys=True,
                      default=_plain)
    return hashlib.sha256(blob.encode()).hexdigest()


def _plain(node):
    return node.model_dump() if isinstance(node, BaseModel) else str(node)


def _remember(key: str, value):
    _DRAWN[key] = value
    while len(_DRAWN) > _DRAWN_MAX:
        _DRAWN.popitem(last=False)


def _figures(doc: Document, want_svg: bool, want_pdf: bool) -> tuple[dict, dict]:
    """Every figure of the document drawn once, saved as SVG and/or PDF; the ones not
    drawn before in this process are drawn by :func:`_draw_all` (in parallel)."""
    svgs, pdfs, jobs = {}, {}, []
    for s in doc.sections:
        for b in s.blocks:
            if not isinstance(b, Figure):
                continue
            if b.draw is None:                     # ready-made (sweep plots)
                svgs[b.key], pdfs[b.key] = b.svg or "", b.pdf
                continue
            keys = {fmt: _cache_key(b, fmt) for fmt, on in (("svg", want_svg),
                                                              ("pdf", want_pdf)) if on}
            if all(k in _DRAWN for k in keys.values()):
                if want_svg:
                    svgs[b.key] = _DRAWN[keys["svg"]]
                if want_pdf:
                    pdfs[b.key] = _DRAWN[keys["pdf"]]
                continue
            jobs.append((b, keys))
    for (b, keys), (svg, pdf) in zip(jobs, _draw_all([b for b, _ in jobs], want_svg,
                                                     want_pdf)):
        if svg is None and pdf is None:
            continue
        if want_pdf:
            pdfs[b.key] = pdf
            _remember(keys["pdf"], pdf)
        if want_svg:
            svgs[b.key] = svg
            _remember(keys["svg"], svg)
    return svgs, pdfs


def _draw(b: Figure, want_svg: bool, want_pdf: bool) -> tuple[str | None, bytes | None]:
    """One figure as (SVG text, PDF bytes), each None when not wanted; (None, None)
    when it has nothing to draw."""
    fig = b.draw()
    if fig is None:
        return None, None
    pdf = svg = None
    if want_pdf:
        with matplotlib.rc_context({"pdf.fonttype": 3}):
            buf = io.BytesIO()
            fig.savefig(buf, format="pdf", metadata={"CreationDate": None})
        pdf = buf.getvalue()
    if want_svg:
        with matplotlib.rc_context({"svg.fonttype": "none", "svg.hashsalt": b.key}):
            buf = io.StringIO()
            fig.savefig(buf, format="svg", metadata={"Date": None})
        text = buf.getvalue()
        svg = text[text.index("<svg"):]          # no XML prolog inside HTML
    return svg, pdf


#: the figures a pool's forked workers draw, by index (set before the pool forks: the
#: draw functions and their data are inherited, nothing is pickled but the results)
_JOBS: list = []


def _draw_job(i: int):
    b, want_svg, want_pdf = _JOBS[i]
    return _draw(b, want_svg, want_pdf)


def report_workers() -> int:
    """Processes that draw a report's figures: ``SUSPOPT_REPORT_WORKERS``, or the
    machine's cores (at most 4); 1 draws in this process. Forked workers only (where
    the platform has no fork, 1)."""
    env = os.environ.get("SUSPOPT_REPORT_WORKERS")
    if env is not None:
        try:
            return max(1, int(env))
        except ValueError:
            return 1
    if "fork" not in multiprocessing.get_all_start_methods():
        return 1
    return max(1, min(os.cpu_count() or 1, 4))


def _draw_all(figures: list[Figure], want_svg: bool, want_pdf: bool) -> list:
    """Each figure's (SVG, PDF), in order: across :func:`report_workers` forked
    processes when there are several figures, else here. Matplotlib spends most of a
    report's time in savefig, one figure at a time and single-threaded; the workers
    inherit this process's rcParams (the report's fonts) with the fork."""
    n = min(report_workers(), len(figures))
    if n <= 1:
        return [_draw(b, want_svg, want_pdf) for b in figures]
    global _JOBS
    _JOBS = [(b, want_svg, want_pdf) for b in figures]
    try:
        with ProcessPoolExecutor(n, mp_context=multiprocessing.get_context("fork")) as ex:
            return list(ex.map(_draw_job, range(len(figures))))
    except BrokenProcessPool:                   # a worker died (memory): draw here
        return [_draw(b, want_svg, want_pdf) for b in figures]
    finally:
        _JOBS = []


def _drop_missing(doc: Document, have: dict) -> None:
    for s in doc.sections:
        s.blocks = [b for b in s.blocks if not isinstance(b, Figure) or have.get(b.key)]


def html(doc: Document, svgs: dict) -> str:
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(TEMPLATES),
                             autoescape=jinja2.select_autoescape(["html", "j2"]),
                             trim_blocks=True, lstrip_blocks=True)
    ok = doc.title["status"] == "optimal" and all(
        "fail" not in (b.row_class or []) for s in doc.sections if s.id == "summary"
        for b in s.blocks if hasattr(b, "row_class"))
    return env.get_template("report.html.j2").render(
        title=doc.title, sections=doc.sections, svgs=svgs, ok=ok,
        css=(TEMPLATES / "report.css").read_text())


def _warn(reason: str) -> None:
    print(f"suspopt: warning: {reason}", file=sys.stderr)


def render(results, data, result_dir=None, formats=(HTML, PDF),
           warn=_warn) -> dict:
    """{file name: bytes} of the requested report files from the two documents
    (:class:`~suspopt.documents.results.Results`, :class:`~suspopt.documents.
    report_data.ReportData`). A sweep plot that cannot be
    embedded is left out with ``warn(reason)`` (by default a warning line on stderr)."""
    doc = build(results, data, result_dir, warn)
    with matplotlib.rc_context({"font.family": "DejaVu Sans", "font.size": 8,
                                "axes.titlesize": 8}):
        svgs, pdfs = _figures(doc, HTML in formats, PDF in formats)
    _drop_missing(doc, svgs if HTML in formats else pdfs)
    out = {}
    if HTML in formats:
        out[HTML] = html(doc, svgs).encode("utf-8")
    if PDF in formats:
        from .pdf import pdf
        out[PDF] = pdf(doc, pdfs)
    return out


def render_folder(result_dir, formats=(HTML, PDF)) -> dict:
    results, data = load(result_dir)
    return render(results, data, result_dir, formats)

