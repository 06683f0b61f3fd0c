"""The design report as files: ``report.html`` (one self-contained file: inline CSS and
SVG, nothing fetched) and ``report.pdf`` (the same content, paginated), from a result
folder's ``results.json`` and ``report_data.json``.

The PDF renderer is ReportLab (pure Python, wheels with no system libraries: a fresh
``pip install`` produces PDFs anywhere; WeasyPrint would need the OS's pango). Its
figures are matplotlib's own PDF output, placed with pypdf at the places ReportLab
reserved for them, so the PDF's figures are the HTML's, vector, with the same fonts.

Drawing the figures is most of a report's time: each is drawn once for both formats
(:mod:`.figure_files`), by forked worker processes that a run starts before it solves
(:func:`start_workers`; their imports overlap the solve) and that start on the figures
as soon as the report data exists (:func:`draw_ahead`), while the run writes its other
files. matplotlib is imported by the workers only (or here, with one worker).
"""

from __future__ import annotations

import hashlib
import json
import multiprocessing
import os
import sys
from collections import OrderedDict
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path

import jinja2
from pydantic import BaseModel

from .contents import build, load
from .document import Document, Figure

HTML, PDF = "report.html", "report.pdf"
TEMPLATES = Path(__file__).parent / "templates"
#: the report's text in its figures (the PDF's and the HTML's font)
REPORT_RC = {"font.family": "DejaVu Sans", "font.size": 8, "axes.titlesize": 8}
#: drawn figures, (SVG, PDF), by (key, function, data): a report redrawn from the same
#: data in one process (`run`, then `report`; a batch of runs) reuses them
_DRAWN: OrderedDict = OrderedDict()
_DRAWN_MAX = 64
#: figures being drawn by the workers: cache key -> (future, svg wanted, pdf wanted)
_PENDING: dict = {}
_POOL: list = []                 # the figure workers, once started


def _cache_key(b: Figure) -> str:
    f = b.draw
    blob = json.dumps([b.key, f.func.__module__, f.func.__qualname__, f.args],
                      sort_keys=True, default=_plain)
    return hashlib.sha256(blob.encode()).hexdigest()


def _plain(node):
    return node.model_dump() if isinstance(node, BaseModel) else str(node)


def _has(drawn, want_svg: bool, want_pdf: bool) -> bool:
    return drawn is not None and (not want_svg or drawn[0] is not None) and (
        not want_pdf or drawn[1] is not None)


def _remember(key: str, value) -> None:
    _DRAWN[key] = value
    while len(_DRAWN) > _DRAWN_MAX:
        _DRAWN.popitem(last=False)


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


def _warm() -> None:
    """A worker's start: matplotlib and the figure modules imported, the fonts' caches
    filled (the first text drawn costs a few tenths of a second), in the worker, while
    the process that forked it goes on (solving)."""
    import matplotlib

    from . import contents  # noqa: F401  (every section's figure module)
    from .figure_files import save
    from .figures import _fig

    with matplotlib.rc_context(REPORT_RC):
        fig = _fig(1.0, 1.0)
        fig.add_subplot(projection="3d").set_title("±→μ 0.5")
        save(fig, "warm", True, True)


def start_workers() -> None:
    """Fork the figure workers now (at most once): call it before the solve, so their
    imports and font set-up overlap it. Nothing happens with one worker."""
    n = report_workers()
    if _POOL or n <= 1:
        return
    pool = ProcessPoolExecutor(n, mp_context=multiprocessing.get_context("fork"),
                               initializer=_warm)
    pool.submit(int)                      # forks every worker (fork: all at once)
    _POOL.append(pool)


def stop_workers(wait: bool = True) -> None:
    """Stop the figure workers (idle ones exit at once; queued figures are dropped)."""
    if _POOL:
        _POOL.pop().shutdown(wait=wait, cancel_futures=True)


def _draw(b: Figure, want_svg: bool, want_pdf: bool) -> tuple[str | None, bytes | None]:
    """One figure as (SVG text, PDF bytes), each None when not wanted; (None, None)
    when it has nothing to draw. Here or in a worker (the block arrives pickled)."""
    import matplotlib

    from .figure_files import save

    with matplotlib.rc_context(REPORT_RC):
        fig = b.draw()
        if fig is None:
            return None, None
        return save(fig, b.key, want_svg, want_pdf)


def _submit(b: Figure, key: str, want_svg: bool, want_pdf: bool) -> None:
    _PENDING[key] = (_POOL[0].submit(_draw, b, want_svg, want_pdf), want_svg, want_pdf)


def _drawables(doc: Document):
    for s in doc.sections:
        for b in s.blocks:
            if isinstance(b, Figure) and b.draw is not None:
                yield b, _cache_key(b)


def draw_ahead(results, data, result_dir=None, formats=(HTML, PDF)) -> None:
    """Start drawing the report's figures in the workers (when they run) and return:
    :func:`render` of the same documents picks them up. The caller goes on meanwhile
    (the K&C tables, results.json). A figure whose data then changes is drawn anew."""
    if not _POOL:
        return
    want_svg, want_pdf = HTML in formats, PDF in formats
    for b, key in _drawables(build(results, data, None)):
        pending = _PENDING.get(key)
        if not _has(_DRAWN.get(key), want_svg, want_pdf) and not (
                pending and pending[1] >= want_svg and pending[2] >= want_pdf):
            _submit(b, key, want_svg, want_pdf)


def _collect(key: str):
    """A pending figure's drawing, or None when its worker died (drawn here then)."""
    future = _PENDING.pop(key)[0]
    try:
        drawn = future.result()
    except BrokenProcessPool:             # a worker died (memory): the rest drawn here
        stop_workers(wait=False)
        return None
    _remember(key, drawn)
    return drawn


def _figures(doc: Document, want_svg: bool, want_pdf: bool, progress=None
             ) -> tuple[dict, dict]:
    """Every figure of the document, saved as SVG and/or PDF: from this process's
    cache, from the workers (:func:`draw_ahead`, or submitted now), or drawn here.
    ``progress(what, done, total)`` before the first and after each."""
    svgs, pdfs, todo = {}, {}, []
    for b in (b for s in doc.sections for b in s.blocks):
        if isinstance(b, Figure) and b.draw is None:       # ready-made (sweep plots)
            svgs[b.key], pdfs[b.key] = b.svg or "", b.pdf
    drawables = list(_drawables(doc))
    if sum(not _has(_DRAWN.get(k), want_svg, want_pdf) for _, k in drawables) > 1:
        start_workers()                   # `suspopt report`: the workers start here
    for b, key in drawables:
        if not _has(_DRAWN.get(key), want_svg, want_pdf):
            pending = _PENDING.get(key)
            if pending and not (pending[1] >= want_svg and pending[2] >= want_pdf):
                _PENDING.pop(key)
            if _POOL and key not in _PENDING:
                _submit(b, key, want_svg, want_pdf)
        todo.append((b, key))
    if progress is not None:
        progress("drawing the report's figures", 0, len(todo))
    for done, (b, key) in enumerate(todo, 1):
        drawn = _DRAWN.get(key)
        if not _has(drawn, want_svg, want_pdf):
            drawn = _collect(key) if key in _PENDING else None
        if not _has(drawn, want_svg, want_pdf):
            drawn = _draw(b, want_svg, want_pdf)
            _remember(key, drawn)
        svgs[b.key], pdfs[b.key] = drawn
        if progress is not None:
            progress("drawing the report's figures", done, len(todo))
    return svgs, pdfs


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
           warn=_warn, progress=None) -> dict:
    """{file name: bytes} of the requested report files from the two documents
    (:class:`~suspopt.documents.results.Results`, :class:`~suspopt.documents.
    report_data.ReportData`). A sweep plot that cannot be
    embedded is left out with ``warn(reason)`` (by default a warning line on stderr).
    ``progress(what, done, total)`` hears of each figure drawn, then of the PDF's
    layout (``done`` and ``total`` None: not counted)."""
    doc = build(results, data, result_dir, warn)
    svgs, pdfs = _figures(doc, HTML in formats, PDF in formats, progress)
    _drop_missing(doc, svgs if HTML in formats else pdfs)
    out = {}
    if HTML in formats:
        out[HTML] = html(doc, svgs).encode("utf-8")
    if PDF in formats:
        from .pdf import pdf
        if progress is not None:
            progress("laying out report.pdf", None, None)
        out[PDF] = pdf(doc, pdfs)
    return out


def render_folder(result_dir, formats=(HTML, PDF), progress=None) -> dict:
    results, data = load(result_dir)
    return render(results, data, result_dir, formats, progress=progress)

