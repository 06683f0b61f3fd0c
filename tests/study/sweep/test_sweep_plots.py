"""Sweep plots (issue 22, item 4): colour bars whose ticks are a few round numbers (the
bands were the range cut in eight: "23.12, 26.25, ..."), parameter names in words on
the tornado, and every figure written in its three formats."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from suspopt.atomic import OutputSet
from suspopt.study.sweep.drawing import LEVELS, _vs, band_edges
from suspopt.study.sweep.plots import make_plots, plot_jobs
from suspopt.study.sweep.points import Plan


@pytest.mark.parametrize("lo, hi, edges", [
    (20.0, 45.0, [20, 25, 30, 35, 40, 45]),                 # the rates sweep's front spring
    (15.0, 35.0, [15, 17.5, 20, 22.5, 25, 27.5, 30, 32.5, 35]),
    (0.0, 300.0, [0, 50, 100, 150, 200, 250, 300]),
    (0.5, 0.8, [0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.8]),
    (-12.0, 9.0, [-15, -10, -5, 0, 5, 10]),             # steps of 2.5 would be 9 bands
])
def test_band_edges_are_round_and_cover_the_range(lo, hi, edges):
    got = band_edges(lo, hi)
    np.testing.assert_allclose(got, edges, atol=1e-12)
    assert got[0] <= lo and got[-1] >= hi and len(got) - 1 <= LEVELS


@pytest.mark.parametrize("lo, hi", [(1.2e-4, 4.7e-4), (123456.0, 987654.0), (2.3, 2.3),
                                    (0.0131, 0.0987)])
def test_band_edges_are_few_and_short_for_any_scale(lo, hi):
    got = band_edges(lo, hi)
    assert 2 <= len(got) <= LEVELS + 1
    step = np.diff(got)
    np.testing.assert_allclose(step, step[0], rtol=1e-9)   # one round step
    mantissa = step[0] / 10 ** np.floor(np.log10(step[0]))
    assert any(np.isclose(mantissa, m) for m in (1, 2, 2.5, 5))
    assert got[0] <= lo and got[-1] >= hi


def _frame():
    g = np.stack(np.meshgrid(np.linspace(20, 45, 6), np.linspace(15, 35, 5)), -1).reshape(-1, 2)
    return pd.DataFrame({"point_id": np.arange(len(g)), "status": "ok",
                         "axle.front.spring_rate_N_per_mm": g[:, 0],
                         "axle.rear.spring_rate_N_per_mm": g[:, 1],
                         "front.ride_frequency_hz": np.sqrt(g[:, 0]) / 4,
                         "roll_gradient_deg_per_g": 200.0 / (g[:, 0] + g[:, 1])})


def _plan():
    return Plan("s.toml", "0" * 64, "analyse", "grid",
                ("axle.front.spring_rate_N_per_mm", "axle.rear.spring_rate_N_per_mm"),
                np.zeros((30, 2)), ("front.ride_frequency_hz", "roll_gradient_deg_per_g"),
                pareto=("roll_gradient_deg_per_g", "front.ride_frequency_hz"),
                units={"axle.front.spring_rate_N_per_mm": "N/mm",
                       "axle.rear.spring_rate_N_per_mm": "N/mm",
                       "front.ride_frequency_hz": "Hz", "roll_gradient_deg_per_g": "deg/g"})


def test_the_colour_bar_reads_the_round_edges():
    # against the rear spring, coloured by the front spring (20-45 N/mm: eight bands
    # were 3.125 wide, their edges labelled 23.12, 26.25, ...)
    job = [j for j in plot_jobs(_frame(), None, _plan()) if j["draw"] == "vs"][1]
    fig = _vs(job)
    fig.draw_without_rendering()
    bar = fig.axes[-1]                                     # the colour bar's axes
    labels = [t.get_text().replace("\u2212", "-") for t in bar.get_yticklabels()]
    assert labels == ["20", "25", "30", "35", "40", "45"]
    assert bar.get_ylabel() == "front spring rate [N/mm]"


def test_every_figure_in_three_formats_and_the_tornado_in_words(tmp_path):
    outs = OutputSet(inputs=[])
    folder = outs.add_folder(tmp_path / "o", key="out")
    with outs.transaction() as tx:
        index = make_plots(_frame(), None, _plan(), tx, outs, folder)
    assert [e["kind"] for e in index] == ["metric_vs_parameter", "metric_vs_parameter",
                                          "tornado", "pareto"]
    for e in index:
        for ext, name in e["files"].items():
            assert (folder / name).stat().st_size > 1000 and name.endswith(ext)
    assert "<image" in (folder / "pareto.svg").read_text()  # the cloud rasterised
    tornado = next(j for j in plot_jobs(_frame(), None, _plan()) if j["draw"] == "tornado")
    assert tornado["names"] == ["front spring rate [N/mm]", "rear spring rate [N/mm]"]
