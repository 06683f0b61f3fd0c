"""The sweep plots in the report: ``suspopt sweep`` on the same study leaves a plot
index beside its results, and the report embeds the plots it names, reading only the
files the sweep wrote (no path, no link, a size cap, the format checked)."""

from __future__ import annotations

import json
import os
import stat
from pathlib import Path
from typing import Callable

from .document import Figure, Section

SWEEP_INDEX = "plots.json"           # the sweep command's plot index
MAX_PLOT_BYTES = 32 << 20           # one sweep plot (a 3025-point Pareto SVG: ~2 MB)
MAX_INDEX_BYTES = 4 << 20
PLOT_SUFFIX = {"svg": ".svg", "pdf": ".pdf"}


class PlotRefused(ValueError):
    """A sweep plot the report does not embed (the reason is the message)."""


def _plot_file(where: Path, name, fmt: str) -> bytes:
    """The bytes of a plot the sweep wrote: a plain file name in its folder (no path,
    no link), a regular file, of the format's suffix and at most MAX_PLOT_BYTES."""
    if not isinstance(name, str) or not name or name in (".", "..") or "/" in name \
            or "\\" in name or "\0" in name or os.path.isabs(name):
        raise PlotRefused(f"{fmt} file {str(name)[:80]!r} is not a file name in the "
                          f"sweep's folder")
    if not name.lower().endswith(PLOT_SUFFIX[fmt]):
        raise PlotRefused(f"{fmt} file {name[:80]!r} does not end in {PLOT_SUFFIX[fmt]}")
    path = where / name
    try:
        st = os.lstat(path)
        if not stat.S_ISREG(st.st_mode):
            raise PlotRefused(f"{name[:80]!r} is not a regular file")
        if st.st_size > MAX_PLOT_BYTES:
            raise PlotRefused(f"{name[:80]!r} is {st.st_size} bytes, over the limit of "
                              f"{MAX_PLOT_BYTES}")
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0)
                     | getattr(os, "O_NONBLOCK", 0))
        with os.fdopen(fd, "rb") as f:
            if not stat.S_ISREG(os.fstat(f.fileno()).st_mode):   # swapped meanwhile
                raise PlotRefused(f"{name[:80]!r} is not a regular file")
            return f.read(MAX_PLOT_BYTES + 1)[:MAX_PLOT_BYTES]
    except OSError as err:
        raise PlotRefused(f"{name[:80]!r} cannot be read: {err.strerror or err}") from None


def _svg_image(blob: bytes, name: str) -> str:
    """The SVG as an <img> with a data URI: a browser runs no script of an SVG image and
    fetches nothing for it, so a hostile plot cannot act in the report."""
    import base64
    import xml.etree.ElementTree as ET

    try:
        root = ET.fromstring(blob)
    except (ET.ParseError, ValueError, RecursionError) as err:
        raise PlotRefused(f"{name[:80]!r} is not SVG ({str(err)[:80]})") from None
    if root.tag not in ("svg", "{http://www.w3.org/2000/svg}svg"):
        raise PlotRefused(f"{name[:80]!r} is not SVG (its root is {root.tag[:40]!r})")
    data = base64.b64encode(blob).decode("ascii")
    return f'<img class="sweep" alt="" src="data:image/svg+xml;base64,{data}">'


def _pdf_page(blob: bytes, name: str) -> bytes:
    import io

    from pypdf import PdfReader

    try:
        box = PdfReader(io.BytesIO(blob)).pages[0].mediabox
        if not (float(box.width) > 0 and float(box.height) > 0):
            raise ValueError("an empty page")
    except Exception as err:             # pypdf's errors are many: any is "not a PDF"
        raise PlotRefused(f"{name[:80]!r} is not a one-page PDF "
                          f"({str(err).splitlines()[0][:80] if str(err) else type(err).__name__})"
                          ) from None
    return blob


def sweeps(folder: Path, warn: Callable[[str], None]) -> Section | None:
    """The plots of ``suspopt sweep`` on the same study: its ``plots.json`` in the
    result folder or in the sweep's default folder beside it (``<name>_sweep``),
    ``{"plots": [{"title": ..., "files": {"svg": ..., "pdf": ...}}]}`` (plain file
    names in that folder: the SVG for the HTML, the PDF for the PDF), embedded as the
    last section. Only files the sweep wrote are read (see :func:`_plot_file`); a plot
    that cannot be embedded is left out with ``warn(reason)``."""
    for where in (folder, folder.parent / f"{folder.name}_sweep"):
        index = where / SWEEP_INDEX
        if os.path.lexists(index):
            break
    else:
        return None
    try:
        st = os.lstat(index)
        if not stat.S_ISREG(st.st_mode) or st.st_size > MAX_INDEX_BYTES:
            raise ValueError("not a regular file of at most 4 MiB")
        doc = json.loads(index.read_bytes())
        plots = doc.get("plots") if isinstance(doc, dict) else None
        if not isinstance(plots, list):
            raise ValueError("no list of plots")
    except (OSError, ValueError, RecursionError) as err:
        warn(f"{index}: the sweep plots are left out: not a plot index "
             f"({str(err).splitlines()[0][:100] if str(err) else type(err).__name__})")
        return None
    where = Path(os.path.realpath(where))
    s = Section("sweeps", "Sweeps")
    for k, p in enumerate(plots):
        try:
            if not isinstance(p, dict) or not isinstance(p.get("files", {}), dict):
                raise PlotRefused("not a plot entry")
            files = p.get("files", {})
            svg = _svg_image(_plot_file(where, files["svg"], "svg"), files["svg"]) \
                if files.get("svg") is not None else None
            pdf = _pdf_page(_plot_file(where, files["pdf"], "pdf"), files["pdf"]) \
                if files.get("pdf") is not None else None
            caption = p.get("caption") or f"Sweep: {p.get('title', '')}."
            if not isinstance(caption, str):
                raise PlotRefused("its caption is not text")
        except PlotRefused as err:
            warn(f"{index}: plots[{k}]: left out: {err}")
            continue
        s.blocks.append(Figure(f"sweep_{k}", caption, svg=svg, pdf=pdf))
    return s
