"""The report shows what the study asked (issue 22, item 4): a target's band shaded over
the travel it applies to, a curve target's goal drawn, and a target over travel given
its baseline value, judged as its verified value is."""

import json

import numpy as np
import pytest
from matplotlib.collections import PolyCollection

from conftest import HP
from test_report import close, parse, table
from suspopt.geometry import load_hardpoints
from suspopt.kinematics.axle import Axle
from suspopt.report import figures as F

X = list(np.linspace(-50.0, 50.0, 11))
CURVE = {"x": X, "rc_height_mm": [100 - 0.8 * x for x in X], "toe_deg": [1e-4 * x * x for x in X],
         "anti_dive_pct": [20 + 0.1 * x for x in X], "camber_deg": [-0.05 * x for x in X]}


def _panel(fig, col):
    return next(ax for ax in fig.axes if ax.get_ylabel() == F.LABELS[col])


def _bands(ax):
    """(x0, x1, y0, y1) of each shaded region, clipped to what the panel shows."""
    lo, hi = ax.get_ylim()
    out = []
    for c in ax.collections:
        if isinstance(c, PolyCollection):
            v = c.get_paths()[0].vertices
            out.append((v[:, 0].min(), v[:, 0].max(), max(v[:, 1].min(), lo),
                        min(v[:, 1].max(), hi)))
    return out


def test_a_band_is_shaded_between_its_bounds_over_its_travel():
    fig = F.kinematics({"baseline": CURVE, "optimised": CURVE}, "travel",
                       {"rc_height_mm": [(-30.0, 30.0, 40.0, 110.0)],
                        "anti_dive_pct": [(0.0, 0.0, 10.0, 40.0)]})
    (x0, x1, y0, y1), = _bands(_panel(fig, "rc_height_mm"))
    assert (x0, x1, y0, y1) == pytest.approx((-30.0, 30.0, 40.0, 110.0))
    # at the design position: the band itself (a strip at zero travel), not a marker at
    # its midpoint
    ax = _panel(fig, "anti_dive_pct")
    (x0, x1, y0, y1), = _bands(ax)
    assert x0 < 0.0 < x1 and x1 - x0 < 0.1 * 100.0
    assert (y0, y1) == pytest.approx((10.0, 40.0))
    assert not [ln for ln in ax.lines if ln.get_marker() not in ("None", None, "")]


def test_an_open_bound_reaches_the_panels_edge():
    fig = F.kinematics({"baseline": CURVE, "optimised": CURVE}, "travel",
                       {"anti_dive_pct": [(0.0, 0.0, None, 22.0)]})
    ax = _panel(fig, "anti_dive_pct")
    (_, _, y0, y1), = _bands(ax)
    assert y0 == pytest.approx(ax.get_ylim()[0]) and y1 == pytest.approx(22.0)


def test_a_curve_targets_goal_is_drawn_on_its_panel():
    goal = ([-40.0, 0.0, 40.0], [0.2, 0.0, 0.1])
    fig = F.kinematics({"baseline": CURVE, "optimised": CURVE}, "travel", {},
                       {"toe_deg": [goal]})
    ax = _panel(fig, "toe_deg")
    drawn = [ln for ln in ax.lines if ln.get_label() == "target curve"]
    assert len(drawn) == 1
    assert np.allclose(drawn[0].get_xdata(), goal[0]) and np.allclose(drawn[0].get_ydata(), goal[1])
    assert "target curve" in [t.get_text() for lg in fig.legends for t in lg.get_texts()]


def test_a_curve_target_keeps_its_goal_over_its_travel():
    """report_data's curve: the given points inside the travel and both ends, the ends
    interpolated linearly between the given points (np.interp's rule, by hand here)."""
    from suspopt.optimise.targets import target_kind
    from suspopt.study.report_data import _curve
    t = target_kind("curve")("toe", None, np.linspace(-25.0, 25.0, 6), np.linspace(-25, 25, 11),
                             tolerance=0.01, curve=(np.array([-40.0, -10.0, 20.0, 40.0]),
                                                    np.array([0.4, 0.1, 0.0, 0.2])))
    z, v = _curve(t)
    assert z == [-25.0, -10.0, 20.0, 25.0]
    assert v == pytest.approx([0.4 + 15 / 30 * (0.1 - 0.4), 0.1, 0.0, 0.0 + 5 / 20 * 0.2])


@pytest.fixture(scope="module")
def minicar(example_run):
    code, doc, out = example_run("minicar_front_kinematics.toml")
    assert code == 0
    return doc, json.loads((out / "report_data.json").read_text()), out


def _worst(values, lo, hi):
    """The value nearest to (or furthest past) either bound."""
    return min(values, key=lambda v: min(v - lo, hi - v))


def test_a_target_over_travel_gets_the_baseline_designs_value(minicar):
    """The baseline of a bounds target over travel: the baseline corner (the study's
    hardpoint file, solved on its own by the kinematics sweep) at 1 mm steps over the
    target's travel, its worst value against the bounds. Both baselines end past their
    bounds at an end of the travel, where the verification's stations reach too."""
    doc, data, out = minicar
    sweep = Axle(load_hardpoints(HP / "minicar_front.toml")).sweep(
        np.linspace(-40.0, 40.0, 81)).table
    z = sweep["travel_mm"].to_numpy()
    assert sweep["rc_height_mm"].to_numpy()[z == 0.0][0] == pytest.approx(
        data["baseline_quantities"]["front.rc_height_mm"], rel=1e-6)  # the same corner
    targets = {t["name"]: t for t in doc["targets"]}
    for name, col in (("roll-centre migration", "rc_height_mm"),
                      ("bump steer over travel", "toe_deg")):
        t = targets[name]
        a, b = t["over_travel_mm"]
        inside = (z >= a) & (z <= b)
        expect = _worst(sweep[col].to_numpy()[inside], *t["goal"])
        assert not t["goal"][0] <= expect <= t["goal"][1]      # the baseline misses it
        assert data["baseline_targets"][name] == pytest.approx(expect, rel=1e-5)
        rows = table(parse((out / "report.html").read_text()), "Targets:")
        (row,) = [r for r in rows if r[0] == name]
        assert close(row[3], expect), row                       # the baseline column
    # a design-position target: its value at zero travel
    assert data["baseline_targets"]["front.kpi_deg"] == pytest.approx(
        sweep["kpi_deg"].to_numpy()[z == 0.0][0], rel=1e-6)
