"""The PDF report: ReportLab's page layout (A4, a table of contents, tables whose rows
never split and whose header repeats on every page, numbered figures kept with their
captions), the figures placed afterwards as matplotlib's vector PDF pages (pypdf), each
as a form XObject: its content stream copied as it is, not parsed and rewritten.
"""

from __future__ import annotations

import importlib.util
import io
import re
from pathlib import Path
from xml.sax.saxutils import escape

from pypdf import PdfReader, PdfWriter
from pypdf.generic import (ArrayObject, DecodedStreamObject, FloatObject, NameObject,
                           RectangleObject)
from reportlab.lib import colors
from reportlab.lib.pagesizes import A4
from reportlab.lib.styles import ParagraphStyle
from reportlab.lib.units import mm
from reportlab.pdfbase import pdfmetrics
from reportlab.pdfbase.ttfonts import TTFont
from reportlab.platypus import (BaseDocTemplate, CondPageBreak, Flowable, Frame,
                                KeepTogether, PageBreak, PageTemplate, Paragraph, Spacer,
                                Table, TableStyle)
from reportlab.platypus.tableofcontents import TableOfContents

from .document import Document, Figure
from .document import Table as DocTable
from .style import OPTIMISED

# matplotlib's fonts, found without importing it (this process may never draw)
FONT_DIR = Path(importlib.util.find_spec("matplotlib").submodule_search_locations[0]) / \
    "mpl-data" / "fonts" / "ttf"
MARGIN = 16 * mm


def _fonts() -> None:
    """DejaVu (shipped with matplotlib): the report's text has ±, →, μ, ζ, Δ, ≤."""
    if "DejaVu" in pdfmetrics.getRegisteredFontNames():
        return
    for name, file in (("DejaVu", "DejaVuSans.ttf"), ("DejaVu-Bold", "DejaVuSans-Bold.ttf"),
                       ("DejaVu-Oblique", "DejaVuSans-Oblique.ttf"),
                       ("DejaVuMono", "DejaVuSansMono.ttf")):
        pdfmetrics.registerFont(TTFont(name, str(FONT_DIR / file)))
    pdfmetrics.registerFontFamily("DejaVu", normal="DejaVu", bold="DejaVu-Bold",
                                  italic="DejaVu-Oblique", boldItalic="DejaVu-Bold")


def _styles() -> dict:
    blue = colors.HexColor(OPTIMISED)
    base = ParagraphStyle("body", fontName="DejaVu", fontSize=9, leading=12, spaceAfter=4)
    return {
        "body": base,
        "title": ParagraphStyle("title", parent=base, fontName="DejaVu-Bold", fontSize=18,
                                leading=22, textColor=blue, spaceAfter=4),
        "desc": ParagraphStyle("desc", parent=base, fontName="DejaVu-Oblique"),
        "h2": ParagraphStyle("h2", parent=base, fontName="DejaVu-Bold", fontSize=13,
                             leading=16, textColor=blue, spaceBefore=10, spaceAfter=6),
        "h2toc": ParagraphStyle("h2toc", parent=base, fontName="DejaVu-Bold", fontSize=13,
                                leading=16, textColor=blue, spaceBefore=10, spaceAfter=6),
        "caption": ParagraphStyle("caption", parent=base, fontSize=8, leading=10,
                                  textColor=colors.HexColor("#444444"), spaceAfter=8),
        "tcaption": ParagraphStyle("tcaption", parent=base, fontName="DejaVu-Bold",
                                   fontSize=8.5, leading=11, spaceAfter=0),
        "cell": ParagraphStyle("cell", parent=base, fontSize=7.5, leading=9, spaceAfter=0),
        "cellr": ParagraphStyle("cellr", parent=base, fontSize=7.5, leading=9, spaceAfter=0,
                                alignment=2),
        "toc1": ParagraphStyle("toc1", parent=base, fontSize=10, leading=14, leftIndent=10),
        "mono": ParagraphStyle("mono", parent=base, fontName="DejaVuMono", fontSize=7.5),
    }


class FigureSlot(Flowable):
    """Space for one figure: where it lands (page and position) is recorded when drawn,
    and the figure's own PDF page is merged there afterwards."""

    def __init__(self, key: str, width: float, height: float, slots: dict):
        super().__init__()
        self.key, self.width, self.height, self.slots = key, width, height, slots

    def wrap(self, aw, ah):
        return self.width, self.height

    def draw(self):
        x, y = self.canv.absolutePosition(0, 0)
        self.slots[self.key] = (self.canv.getPageNumber() - 1, x, y, self.width, self.height)


class _Doc(BaseDocTemplate):
    def __init__(self, buf, footer: str, **kw):
        super().__init__(buf, pagesize=A4, leftMargin=MARGIN, rightMargin=MARGIN,
                         topMargin=MARGIN, bottomMargin=MARGIN, **kw)
        frame = Frame(MARGIN, MARGIN, A4[0] - 2 * MARGIN, A4[1] - 2 * MARGIN, id="body")
        self.addPageTemplates([PageTemplate("page", [frame], onPage=self._footer)])
        self.footer = footer

    def _footer(self, canv, doc):
        canv.saveState()
        canv.setFont("DejaVu", 7)
        canv.setFillColor(colors.HexColor("#777777"))
        canv.drawString(MARGIN, 9 * mm, self.footer)
        canv.drawRightString(A4[0] - MARGIN, 9 * mm, f"page {doc.page}")
        canv.restoreState()

    def afterFlowable(self, flowable):
        if isinstance(flowable, Paragraph) and flowable.style.name == "h2":
            key = getattr(flowable, "_bookmark", None)
            text = flowable.getPlainText()
            self.notify("TOCEntry", (0, text, self.page, key))
            if key:
                self.canv.bookmarkPage(key)
                self.canv.addOutlineEntry(text, key, 0)


CELL_PAD = 3.5                 # pt left and right of a table cell's text
#: the longest text a table cell (MAX_CELL) or the title block (MAX_META) shows in full:
#: a table row never splits, so a row taller than the page cannot be laid out; names
#: from a results folder have no length limit (the full text is in results.json)
MAX_CELL = 240
MAX_META = 1200


def _clip(text, limit: int = MAX_CELL) -> str:
    text = str(text)
    if len(text) <= limit:
        return text
    return text[:limit] + f"… ({len(text)} characters; in full in results.json)"


def _widths(t: DocTable, width: float) -> list[float]:
    """Column widths: every column its widest cell (7.5 pt text + padding) when that
    fits; else the numeric and short columns keep theirs (never below the header's
    longest word) and the long text columns (names, messages) share the rest and wrap."""
    pad = 2 * CELL_PAD + 1.0   # the cell padding and a little
    nat = [max([pdfmetrics.stringWidth(_clip(r[i]), "DejaVu", 7.5) for r in t.rows]
               + [pdfmetrics.stringWidth(c, "DejaVu-Bold", 7.5)]) + pad
           for i, c in enumerate(t.columns)]
    floor = [max([pdfmetrics.stringWidth(w, "DejaVu-Bold", 7.5) for w in c.split()] + [0.0])
             + pad for c in t.columns]
    total = sum(nat)
    if total <= width:
        return [w * width / total for w in nat]
    numeric = t.numeric or [False] * len(nat)
    text = [i for i, n in enumerate(numeric) if not n and nat[i] > 0.12 * width]
    fixed = sum(w for i, w in enumerate(nat) if i not in text)
    # a text column wraps between words, not inside one (a quantity's name is one
    # word), when the room allows it: its floor is then its longest word
    words = [max([pdfmetrics.stringWidth(w, "DejaVu", 7.5) for r in t.rows
                  for w in _clip(r[i]).split()] + [0.0]) + pad for i in text]
    if width - fixed >= sum(max(floor[i], w) for i, w in zip(text, words)):
        for i, w in zip(text, words):
            floor[i] = max(floor[i], w)
    room = width - fixed
    if text and room > sum(floor[i] for i in text):
        share = sum(nat[i] for i in text)
        out = list(nat)
        for i in text:
            out[i] = max(floor[i], room * nat[i] / share)
        k = width / sum(out)
        return [w * k for w in out]
    nat = [max(n, f) for n, f in zip(nat, floor)]
    return [w * width / sum(nat) for w in nat]


def _table(t: DocTable, st: dict, width: float) -> list:
    """The table with its caption as a first row: both repeat on every page it runs
    onto, and a row is never split."""
    right = t.numeric or [False] * len(t.columns)
    cap = Paragraph(f"Table {t.number}: {escape(_clip(t.caption, MAX_META))}", st["tcaption"])
    head = [Paragraph(f"<b>{escape(_clip(c))}</b>", st["cellr" if r else "cell"])
            for c, r in zip(t.columns, right)]
    widths = _widths(t, width)

    def cell(text, r, w):
        # a cell that fits on one line is a plain string (ReportLab draws it in a
        # fraction of a Paragraph's time: tables were most of the PDF's layout);
        # only what wraps is a Paragraph
        text = _clip(text)
        if pdfmetrics.stringWidth(text, "DejaVu", 7.5) + 2 * CELL_PAD <= w:
            return text
        return Paragraph(escape(text), st["cellr" if r else "cell"])
    body = [[cell(c, r, w) for c, r, w in zip(row, right, widths)] for row in t.rows]
    n = len(t.columns)
    table = Table([[cap] + [""] * (n - 1), head] + body, colWidths=widths,
                  repeatRows=2, splitByRow=1)
    style = [("SPAN", (0, 0), (-1, 0)),
             ("FONT", (0, 2), (-1, -1), "DejaVu", 7.5, 9),
             *[("ALIGN", (i, 2), (i, -1), "RIGHT") for i, r in enumerate(right) if r],
             ("LEFTPADDING", (0, 1), (-1, -1), CELL_PAD),
             ("RIGHTPADDING", (0, 1), (-1, -1), CELL_PAD),
             ("LEFTPADDING", (0, 0), (-1, 0), 0), ("BOTTOMPADDING", (0, 0), (-1, 0), 3),
             ("BACKGROUND", (0, 1), (-1, 1), colors.HexColor("#e8eef8")),
             ("LINEBELOW", (0, 1), (-1, 1), 0.8, colors.HexColor("#9999aa")),
             ("LINEBELOW", (0, 2), (-1, -1), 0.25, colors.HexColor("#dddddd")),
             ("VALIGN", (0, 0), (-1, -1), "TOP"),
             ("TOPPADDING", (0, 1), (-1, -1), 1.5), ("BOTTOMPADDING", (0, 1), (-1, -1), 1.5)]
    for i, c in enumerate(t.row_class or []):
        if c == "fail":
            style.append(("BACKGROUND", (0, i + 2), (-1, i + 2), colors.HexColor("#fdecea")))
    table.setStyle(TableStyle(style))
    return [CondPageBreak(35 * mm), table, Spacer(1, 8)]


def _figure(b: Figure, reader, slots: dict, st: dict, width: float):
    box = reader.pages[0].mediabox
    fw, fh = float(box.width), float(box.height)
    w = min(width, fw)
    hgt = fh * w / fw
    if hgt > 0.78 * (A4[1] - 2 * MARGIN):
        hgt = 0.78 * (A4[1] - 2 * MARGIN)
        w = fw * hgt / fh
    cap = Paragraph(f"<b>Figure {b.number}:</b> {escape(_clip(b.caption, MAX_META))}",
                    st["caption"])
    return KeepTogether([FigureSlot(b.key, w, hgt, slots), Spacer(1, 3), cap])


def _place(writer: PdfWriter, page, src, name: str, x, y, w, h) -> None:
    """``src`` (a one-page figure PDF) drawn on ``page`` scaled into the box at (x, y)
    of w x h points: its page as a form XObject of the writer (the content stream as it
    is, the resources copied), painted by one ``Do``."""
    box = src.mediabox
    data = src.get_contents().get_data()
    form = DecodedStreamObject()
    form.set_data(data)
    form = form.flate_encode()
    form.update({NameObject("/Type"): NameObject("/XObject"),
                 NameObject("/Subtype"): NameObject("/Form"),
                 NameObject("/BBox"): RectangleObject(box),
                 NameObject("/Resources"): src["/Resources"].clone(writer)})
    resources = page["/Resources"]
    if "/XObject" not in resources:
        resources[NameObject("/XObject")] = type(resources)()
    resources["/XObject"][NameObject(name)] = writer._add_object(form)
    sx, sy = w / float(box.width), h / float(box.height)
    cm = [sx, 0, 0, sy, x - sx * float(box.left), y - sy * float(box.bottom)]
    paint = DecodedStreamObject()
    paint.set_data(("q " + " ".join(f"{FloatObject(v)}" for v in cm)
                    + f" cm {name} Do Q").encode())
    contents = page.raw_get("/Contents")
    if not isinstance(contents.get_object(), ArrayObject):
        contents = ArrayObject([contents])
    contents.get_object().append(writer._add_object(paint))
    page[NameObject("/Contents")] = contents


def _pdf_date(date: str) -> str | None:
    """The report data's "YYYY-MM-DD HH:MM UTC" as a PDF date (D:YYYYMMDDHHmmSSZ), or
    None when it is not one."""
    m = re.fullmatch(r"(\d{4})-(\d{2})-(\d{2}) (\d{2}):(\d{2}) UTC", date.strip())
    return "D:" + "".join(m.groups()) + "00Z" if m else None


def pdf(doc: Document, figures: dict) -> bytes:
    """The PDF's bytes; ``figures``: key -> the figure's one-page PDF."""
    _fonts()
    st = _styles()
    width = A4[0] - 2 * MARGIN
    slots: dict = {}
    t = doc.title
    story = [Paragraph(escape(_clip(t["study"])), st["title"])]
    if t["description"]:
        story.append(Paragraph(escape(t["description"]), st["desc"]))
    meta = [("vehicle", t["vehicle"]), ("date", t["date"]), ("suspopt version", t["version"]),
            ("study file", t["study_file"]), ("study sha256", t["sha256"]),
            ("status", t["label"])]
    story.append(Table([[Paragraph(k, st["cell"]), Paragraph(escape(_clip(v, MAX_META)), st[
        "mono" if k == "study sha256" else "cell"])] for k, v in meta],
        colWidths=[32 * mm, width - 32 * mm], style=TableStyle(
            [("VALIGN", (0, 0), (-1, -1), "TOP")])))
    story.append(Spacer(1, 8))
    toc = TableOfContents()
    toc.levelStyles = [st["toc1"]]
    story += [Paragraph("Contents", st["h2toc"]), toc, PageBreak()]
    readers = {k: PdfReader(io.BytesIO(v)) for k, v in figures.items() if v}
    for k, s in enumerate(doc.sections, 1):
        h = Paragraph(f"{k}. {escape(s.title)}", st["h2"])
        h._bookmark = s.id
        story.append(CondPageBreak(60 * mm))
        lead = [h]        # the heading stays with its text and a first figure
        for b in s.blocks:
            if isinstance(b, str):
                flow = [Paragraph(escape(b), st["body"])]
            elif isinstance(b, DocTable):
                flow = _table(b, st, width)
            elif isinstance(b, Figure) and b.key in readers:
                flow = [_figure(b, readers[b.key], slots, st, width)]
            else:
                continue
            if lead is None:
                story += flow
            elif isinstance(b, str):
                lead += flow
            elif isinstance(b, Figure):
                story.append(KeepTogether(lead + flow))
                lead = None
            else:             # a table splits by rows: the page break before it is enough
                story += lead + flow[1:]
                lead = None
        story += lead or []
    buf = io.BytesIO()
    _Doc(buf, f"suspopt {_clip(t['version'], 20)} · {_clip(t['study'], 60)} · sha256 "
              f"{t['sha256'][:16]}",
         title=f"{t['study']} — suspopt design report", author="suspopt",
         subject=t["description"], creator=f"suspopt {t['version']}",
         invariant=1).multiBuild(story)
    writer = PdfWriter(clone_from=PdfReader(io.BytesIO(buf.getvalue())))
    for n, (key, (page, x, y, w, h)) in enumerate(slots.items()):
        _place(writer, writer.pages[page], readers[key].pages[0], f"/SuspoptFigure{n}",
               x, y, w, h)
    meta = {"/Title": f"{t['study']} — suspopt design report",
            "/Producer": f"suspopt {t['version']} (ReportLab, pypdf)"}
    when = _pdf_date(t.get("date") or "")
    if when:                       # the run's date (ReportLab's invariant mode has 2000)
        meta.update({"/CreationDate": when, "/ModDate": when})
    writer.add_metadata(meta)
    out = io.BytesIO()
    writer.write(out)
    return out.getvalue()
