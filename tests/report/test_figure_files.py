"""A figure saved once for both formats is matplotlib's own separate saves (the PDF
byte for byte, the SVG but for what the PDF's text extents place), and a figure placed in the
report PDF as a form XObject lands where pypdf's own page merge puts it (both drawn by
poppler, a third party's renderer)."""

import io
import re
import shutil
import subprocess

import matplotlib
import numpy as np
from matplotlib.figure import Figure
from mpl_toolkits.mplot3d import Axes3D  # noqa: F401

from suspopt.report.figure_files import save
from suspopt.report.render import REPORT_RC


def _figure() -> Figure:
    """Lines, markers, log axis, fills, error bars, rotated text, legend, a 3D view."""
    fig = Figure(figsize=(6, 3.5))
    ax1 = fig.add_subplot(1, 3, 1)
    x = np.linspace(-40, 40, 21)
    ax1.plot(x, 0.05 * x, "o-", ms=3, label="optimised")
    ax1.plot(x, 0.04 * x, "--", label="baseline")
    ax1.fill_between([-30, 30], [-1, -1], [1, 1], alpha=0.15, label="band ±")
    ax1.errorbar([0], [0.5], yerr=[[0.2]], fmt="s", capsize=3)
    ax1.set_xlabel("wheel travel [mm] (+ bump)")
    ax1.set_ylabel("camber [deg] → μ")
    ax1.legend(fontsize=6)
    ax2 = fig.add_subplot(1, 3, 2)
    ax2.semilogy(np.arange(10), 10.0 ** -np.arange(10), ".")
    ax2.text(3, 1e-3, "rotated", rotation=30)
    ax2.set_title("IPOPT")
    ax3 = fig.add_subplot(1, 3, 3, projection="3d")
    ax3.plot([0, 1], [0, 1], [0, 1])
    ax3.set_xlabel("x [mm]")
    return fig


def _separate(fig, salt):
    buf = io.BytesIO()
    with matplotlib.rc_context({"pdf.fonttype": 3}):
        fig.savefig(buf, format="pdf", metadata={"CreationDate": None})
    sbuf = io.StringIO()
    with matplotlib.rc_context({"svg.fonttype": "none", "svg.hashsalt": salt}):
        fig.savefig(sbuf, format="svg", metadata={"Date": None})
    svg = sbuf.getvalue()
    return svg[svg.index("<svg"):], buf.getvalue()


NUMBER = r"-?\d+(?:\.\d+)?(?:e[-+]?\d+)?"


def _same_drawing(svg: str, ref: str) -> bool:
    """The same elements; every number within 1.5 pt of the reference's and 95 % of them
    within 1e-3 (what moves is laid out by text extents: labels beside tick labels)."""
    a, b = re.findall(NUMBER, svg), re.findall(NUMBER, ref)
    if re.sub(NUMBER, "#", svg) != re.sub(NUMBER, "#", ref) or len(a) != len(b):
        return False
    d = np.abs(np.array(a, float) - np.array(b, float))
    return d.max() < 1.5 and np.mean(d > 1e-3) < 0.05


def test_one_pass_is_matplotlibs_own_saves():
    with matplotlib.rc_context(REPORT_RC):
        svg, pdf = save(_figure(), "fig", True, True)
        svg_ref, pdf_ref = _separate(_figure(), "fig")
    assert pdf == pdf_ref
    assert svg.count("<text") == svg_ref.count("<text") > 20
    assert _same_drawing(svg, svg_ref)


def test_one_format_alone():
    with matplotlib.rc_context(REPORT_RC):
        svg, pdf = save(_figure(), "fig", True, False)
        assert pdf is None and svg.startswith("<svg")
        svg, pdf = save(_figure(), "fig", False, True)
        assert svg is None and pdf.startswith(b"%PDF")


def test_a_placed_figure_lands_where_pypdfs_merge_puts_it(tmp_path):
    from PIL import Image, ImageChops
    from pypdf import PdfReader, PdfWriter, Transformation
    from reportlab.pdfgen import canvas

    from suspopt.report.pdf import _place

    with matplotlib.rc_context(REPORT_RC):
        _, figure = save(_figure(), "fig", False, True)
    buf = io.BytesIO()
    c = canvas.Canvas(buf, pagesize=(500, 400))
    c.drawString(20, 20, "the page's own text")
    c.showPage()
    c.save()
    x, y, w, h = 40.0, 60.0, 420.0, 245.0
    # the painting matrix is pypdf's own composition of the same placement
    writer = PdfWriter(clone_from=PdfReader(io.BytesIO(buf.getvalue())))
    src = PdfReader(io.BytesIO(figure)).pages[0]
    box = src.mediabox
    _place(writer, writer.pages[0], src, "/F0", x, y, w, h)
    ctm = Transformation().translate(-float(box.left), -float(box.bottom)).scale(
        w / float(box.width), h / float(box.height)).translate(x, y).ctm
    paint = writer.pages[0]["/Contents"][-1].get_object().get_data().split()
    assert paint[0] == b"q" and paint[-3:] == [b"/F0", b"Do", b"Q"] and paint[-4] == b"cm"
    np.testing.assert_allclose([float(v) for v in paint[1:7]], ctm, atol=1e-9)
    form = writer.pages[0]["/Resources"]["/XObject"]["/F0"].get_object()
    assert form["/Subtype"] == "/Form" and [float(v) for v in form["/BBox"]] == \
        [float(v) for v in box]
    assert form.get_data() == src.get_contents().get_data()     # the drawing, as it is
    if shutil.which("pdftoppm") is None:      # poppler absent: the pixels are not compared
        return
    pngs = []
    for how in ("merge", "place"):
        writer = PdfWriter(clone_from=PdfReader(io.BytesIO(buf.getvalue())))
        src = PdfReader(io.BytesIO(figure)).pages[0]
        if how == "merge":
            box = src.mediabox
            writer.pages[0].merge_transformed_page(src, Transformation().scale(
                w / float(box.width), h / float(box.height)).translate(x, y))
        else:
            _place(writer, writer.pages[0], src, "/F0", x, y, w, h)
        path = tmp_path / f"{how}.pdf"
        with open(path, "wb") as f:
            writer.write(f)
        subprocess.run(["pdftoppm", "-r", "100", "-png", "-singlefile", str(path),
                        str(tmp_path / how)], check=True)
        pngs.append(Image.open(tmp_path / f"{how}.png").convert("L"))
    assert ImageChops.difference(*pngs).getbbox() is None
    inked = ImageChops.invert(pngs[1]).getbbox()          # the figure is there
    assert inked[2] - inked[0] > 0.8 * w * 100 / 72
