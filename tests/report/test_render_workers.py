"""The report's figures drawn in forked worker processes are the figures drawn in the
process itself, byte for byte (SVG and PDF), and the files the same."""

import re
from concurrent.futures import wait

import pytest

from suspopt.report import render
from suspopt.report.contents import load


@pytest.fixture(autouse=True)
def _no_workers_left():
    yield
    render.stop_workers()                    # the other tests draw here
    render._PENDING.clear()


def _files(out, workers, monkeypatch):
    monkeypatch.setenv("SUSPOPT_REPORT_WORKERS", str(workers))
    render._DRAWN.clear()                     # draw anew, not from this process's cache
    render.stop_workers()
    return render.render_folder(out)


def test_workers_draw_the_same_report(example_run, monkeypatch):
    code, _, out = example_run("minicar_front_kinematics.toml")
    assert code == 0
    here = _files(out, 1, monkeypatch)
    pool = _files(out, 2, monkeypatch)
    assert here[render.HTML] == pool[render.HTML]
    assert here[render.HTML].count(b"<svg") >= 5

    def stable(pdf):                          # the file's own dates and id apart
        return re.sub(rb"/(CreationDate|ModDate|ID) *[^/>]*", b"", pdf)
    assert stable(here[render.PDF]) == stable(pool[render.PDF])


def test_figures_drawn_ahead_are_not_drawn_again(example_run, monkeypatch):
    """A run's workers start on the figures before the K&C tables are made; the report
    then takes their drawings (drawing one here would fail) and is the same report."""
    code, _, out = example_run("minicar_front_kinematics.toml")
    here = _files(out, 1, monkeypatch)
    monkeypatch.setenv("SUSPOPT_REPORT_WORKERS", "2")
    render._DRAWN.clear()
    render.start_workers()
    results, data = load(out)
    render.draw_ahead(results, data)
    assert len(render._PENDING) >= 5
    wait([f for f, *_ in render._PENDING.values()])     # sent and drawn

    def drawn_here(*args):
        raise AssertionError("a figure drawn again")
    monkeypatch.setattr(render, "_draw", drawn_here)
    ahead = render.render(results, data, out)
    assert not render._PENDING
    assert ahead[render.HTML] == here[render.HTML]


def test_worker_count_from_the_environment(monkeypatch):
    monkeypatch.setenv("SUSPOPT_REPORT_WORKERS", "3")
    assert render.report_workers() == 3
    monkeypatch.setenv("SUSPOPT_REPORT_WORKERS", "0")
    assert render.report_workers() == 1
    monkeypatch.setenv("SUSPOPT_REPORT_WORKERS", "many")
    assert render.report_workers() == 1


def test_the_pdf_is_dated_by_its_run(example_run):
    """The PDF's creation date is the run's (report_data.json's date), not ReportLab's
    invariant 2000-01-01."""
    import io
    import json

    from pypdf import PdfReader
    _, _, out = example_run("minicar_front_kinematics.toml")
    date = json.loads((out / "report_data.json").read_text())["date"]   # "YYYY-MM-DD HH:MM UTC"
    meta = PdfReader(io.BytesIO((out / "report.pdf").read_bytes())).metadata
    created = meta.creation_date.strftime("%Y-%m-%d %H:%M UTC")
    assert created == date and meta.creation_date.year > 2000


def test_render_reports_its_progress(example_run, monkeypatch):
    """`suspopt report` and `run` show a bar: each figure counted, then the PDF's layout."""
    _, _, out = example_run("minicar_front_kinematics.toml")
    monkeypatch.setenv("SUSPOPT_REPORT_WORKERS", "1")
    calls = []
    render.render_folder(out, progress=lambda *a: calls.append(a))
    figures = [c for c in calls if c[0] == "drawing the report's figures"]
    n = figures[-1][2]
    assert n >= 5 and [c[1] for c in figures] == list(range(n + 1))
    assert calls[-1] == ("laying out report.pdf", None, None)
