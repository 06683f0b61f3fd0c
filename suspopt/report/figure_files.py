"""A figure saved as SVG (for the HTML) and PDF (for the PDF) from one drawing pass.

Matplotlib spends most of a save in the artists (ticks made, text laid out, transforms),
not in the backend, and ``savefig`` twice pays that twice. Here the figure draws once
into a renderer that hands every call to both backends' renderers. The PDF is byte for
byte matplotlib's own; the SVG is laid out with the PDF's text metrics, so the two
differ from separate saves below 1e-3 pt in a text's baseline (and are the same
drawing as each other).
"""

from __future__ import annotations

import io

import matplotlib
from matplotlib.backends.backend_mixed import MixedModeRenderer
from matplotlib.backends.backend_pdf import PdfFile, RendererPdf
from matplotlib.backends.backend_svg import RendererSVG

PDF_RC = {"pdf.fonttype": 3}


def _svg_rc(salt: str) -> dict:
    # text as text (the HTML's fonts), and ids from the figure's key: stable, unique
    return {"svg.fonttype": "none", "svg.hashsalt": salt}


class _Both:
    """A renderer in front of two: each call goes to the first (whose answers the
    artists get: text extents, pixel sizes, graphics contexts) and then the second."""

    def __init__(self, first, second, second_height: float):
        self._first, self._second, self._h = first, second, second_height

    def __getattr__(self, name):
        a = getattr(self._first, name)
        if not callable(a):
            return a
        b = getattr(self._second, name)
        if name == "draw_text":
            # Text.draw places text by the renderer's flipy(): PDF's y runs up, SVG's
            # down, and the artist asked the first
            h = self._h

            def draw_text(gc, x, y, *args, **kw):
                a(gc, x, y, *args, **kw)
                b(gc, x, h - y, *args, **kw)
            return draw_text

        def both(*args, **kw):
            out = a(*args, **kw)
            b(*args, **kw)
            return out
        return both


def save(fig, salt: str, want_svg: bool, want_pdf: bool) -> tuple[str | None, bytes | None]:
    """(SVG text without the XML prolog, PDF bytes), each None when not wanted; no date
    in either (the same figure gives the same bytes)."""
    if want_svg and want_pdf:
        svg, pdf = _save_both(fig, salt)
    else:
        svg = _save_svg(fig, salt) if want_svg else None
        pdf = _save_pdf(fig) if want_pdf else None
    return (svg[svg.index("<svg"):] if svg is not None else None), pdf


def _save_pdf(fig) -> bytes:
    buf = io.BytesIO()
    with matplotlib.rc_context(PDF_RC):
        fig.savefig(buf, format="pdf", metadata={"CreationDate": None})
    return buf.getvalue()


def _save_svg(fig, salt: str) -> str:
    buf = io.StringIO()
    with matplotlib.rc_context(_svg_rc(salt)):
        fig.savefig(buf, format="svg", metadata={"Date": None})
    return buf.getvalue()


def _save_both(fig, salt: str) -> tuple[str, bytes]:
    """What ``print_pdf`` and ``print_svg`` (matplotlib 3.8-3.11) each set up, drawn by
    one ``figure.draw``."""
    dpi = fig.dpi
    fig.dpi = 72                            # both formats are in points
    w, h = fig.get_size_inches()
    pbuf, sbuf = io.BytesIO(), io.StringIO()
    try:
        with matplotlib.rc_context({**PDF_RC, **_svg_rc(salt)}):
            pdf = PdfFile(pbuf, metadata={"CreationDate": None})
            pdf.newPage(w, h)
            rp = MixedModeRenderer(fig, w, h, dpi, RendererPdf(pdf, dpi, h, w))
            rs = MixedModeRenderer(fig, w, h, dpi, RendererSVG(
                w * 72, h * 72, sbuf, image_dpi=dpi, metadata={"Date": None}))
            fig.draw(_Both(rp, rs, h * 72))
            rp.finalize()
            rs.finalize()
            pdf.finalize()
            pdf.close()
    finally:
        fig.dpi = dpi
    return sbuf.getvalue(), pbuf.getvalue()
