"""Issue 21 item 5: the report's handling section. minicar_handling (analysis, two load
states, the lane change) has it with its figures and tables; a study without tyres has
none; the fitted line it draws is the least-squares line of the ramp it draws (a fit
done here); the lane change's lanes are ISO 3888-2's for the car's width; an
optimisation's baseline is the design as given and differs from the optimised; an event
that fails leaves a note, not a crash."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

from conftest import ROOT
from suspopt.documents.report_data import HANDLING
from suspopt.errors import KinematicsError
from suspopt.report import contents  # noqa: F401  (attaches the section's builder)
from suspopt.study import report_handling
from suspopt.study.loader import load_study
from suspopt.study.result_folder import report_data
from suspopt.study.runner import evaluate
from test_report import close, parse, table

G = 9.80665
WIDTH_M = 1.5                # minicar_handling's [vehicle] overall_width_mm


@pytest.fixture(scope="module")
def handling_run(example_run):
    code, doc, out = example_run("minicar_handling.toml")
    assert code == 0
    return doc, json.loads((out / "report_data.json").read_text()), \
        parse((out / "report.html").read_text())


def test_section_has_its_figures_and_tables(handling_run):
    doc, data, p = handling_run
    assert ["handling", "Handling"] in [[i, re.sub(r"^\d+\. ", "", t)] for i, t in p.sections]
    captions = [re.sub(r"^Figure \d+: ", "", c) for c in p.figures]
    for start in ("Ramp steer: front road-wheel steer beyond L·r/U",
                  "ISO 7401 step steer per load state",
                  "ISO 3888-2 double lane change at unladen",
                  "ISO 3888-2 double lane change at laden"):
        assert any(c.startswith(start) for c in captions), start
    for state in ("unladen", "laden"):
        rows = table(p, f"Step steer at {state}: ISO 7401 measures")
        assert len(rows) == 1 + len(report_handling.STEP_MEASURES) + 6
    # the quantities' table: the design state's rows show results.json's numbers
    rows = {r[0]: r for r in table(p, "Handling quantities")[1:]}
    names = [n for n in doc["quantities"] if n.startswith("handling.")
             or n.endswith(".roll_steer_deg_per_deg")]
    assert len(names) >= 20
    for n in names:
        v = doc["quantities"][n]
        if v is None:                   # undefined (a monotone step has no peak time)
            assert rows[n][1] == rows[n][2] == "—", n
            continue
        assert close(rows[n][2], v), n
        assert close(rows[n][1], v), n      # analysis: the same design
    assert any(n.endswith("@laden") for n in rows)
    assert data["notes"] == []


def test_fitted_line_is_the_least_squares_line_of_the_ramp(handling_run):
    """The fitted gradient and intercept drawn against a straight-line fit done here
    over the ramp's stored points in the fit range (400-point traces: to 1 %)."""
    _, data, _ = handling_run
    for state, runs in data["handling"]["states"].items():
        r = runs["optimised"]["ramp"]
        ay = np.array(r["ay_g"], float)
        y = np.array(r["excess_steer_deg"], float)
        lo, hi = r["fit_ay_g"]
        sel = (ay >= lo) & (ay <= hi)
        assert sel.sum() >= 10
        A = np.column_stack([ay[sel], np.ones(sel.sum())])
        slope, icpt = np.linalg.lstsq(A, y[sel], rcond=None)[0]
        assert r["gradient_deg_per_g"] == pytest.approx(slope, rel=0.01), state
        assert r["intercept_deg"] == pytest.approx(icpt, abs=2e-3 + 0.01 * abs(icpt)), state
        # the condensed gradient and the ramp's agree to the model difference
        assert r["condensed_deg_per_g"] == pytest.approx(slope, rel=0.1), state


def test_lanes_are_iso_3888_2_for_the_width(handling_run):
    """ISO 3888-2 for a 1.5 m car: entry 1.1 w + 0.25 = 1.9 m wide over 0-12 m,
    avoidance w + 1 = 2.5 m over 25.5-36.5 m starting 1 m left of the entry's left
    edge, exit max(1.3 w + 0.25, 3) = 3 m over 49-61 m on the entry's right edge; every
    cone on a lane's edge."""
    _, data, _ = handling_run
    lane = data["handling"]["states"]["unladen"]["optimised"]["lane"]
    want = [[0.0, 12.0, -0.95, 0.95], [25.5, 36.5, 1.95, 4.45], [49.0, 61.0, -0.95, 2.05]]
    assert np.allclose(lane["lanes"], want)
    edges = {(x0, x1, y) for x0, x1, yr, yl in want for y in (yr, yl)}
    for x, y in lane["cones"]:
        assert any(x0 - 1e-9 <= x <= x1 + 1e-9 and abs(y - e) < 1e-9 for x0, x1, e in edges)
    assert lane["cones_hit"] == sum(lane["hit"])


def test_no_section_without_tyres(example_run):
    code, _, out = example_run("minicar_rates.toml")
    assert code == 0
    assert "handling" not in json.loads((out / "report_data.json").read_text())
    assert "handling" not in [i for i, _ in parse((out / "report.html").read_text()).sections]


def _optimise_study(tmp_path):
    """minicar_handling at one load state, optimising the front bar to a more
    oversteering gradient (-1.5 deg/g as given), no lane change (fast)."""
    text = (ROOT / "studies" / "minicar_handling.toml").read_text()
    text = text.replace('mode = "analyse"', 'mode = "optimise"').replace(
        '"../hardpoints/', f'"{ROOT / "hardpoints"}/')
    text = re.sub(r"\[load_states\.laden\].*?(?=\[handling\])", "", text, flags=re.S)
    text = re.sub(r"lane_change_speed_kmh = .*\n", "", text)
    text = text[:text.index("# reported, not bounded")] + (
        '[[variables]]\npath = "axle.front.arb_N_m_per_deg"\nlower = 0.0\nupper = 3000.0\n'
        '[[targets]]\nquantity = "handling.understeer_gradient_deg_per_g@unladen"\n'
        "max = -1.65\n")
    f = tmp_path / "study.toml"
    f.write_text(text)
    return load_study(f)


def _same(v, expected, rel):
    """Equal within ``rel``, or both undefined."""
    return v is None and expected is None or (
        v is not None and expected is not None and v == pytest.approx(expected, rel=rel))


@pytest.fixture(scope="module")
def optimised(tmp_path_factory):
    result = evaluate(_optimise_study(tmp_path_factory.mktemp("hopt")))
    return result, report_data(result)


def test_optimisation_draws_the_given_design_and_the_optimised(optimised, handling_run):
    result, data = optimised
    doc, _, _ = handling_run
    runs = data.section("handling").states["unladen"]
    base, opt = runs["baseline"], runs["optimised"]
    assert opt.lane is None and base.lane is None and opt.notes == []
    # the baseline is the design as given: the analysis of the same file's numbers
    for n, v in base.quantities.items():
        if not n.startswith("handling.lane_change"):
            assert _same(v, doc["quantities"][n], 1e-6), n
    # the optimised is the verified optimum
    for n, v in opt.quantities.items():
        assert _same(v, result.quantities[n], 1e-9), n
    assert opt.quantities["handling.understeer_gradient_deg_per_g"] <= -1.65 + 1e-3
    assert opt.ramp.gradient_deg_per_g < base.ramp.gradient_deg_per_g - 0.05
    # both steps are to ISO 7401's 4 m/s² (the same steady yaw rate a_y/U), by a
    # steering-wheel angle of each design's own
    assert opt.step.measures["yaw_rate_gain_per_s"] != pytest.approx(
        base.step.measures["yaw_rate_gain_per_s"], rel=1e-3)


def test_failed_event_is_a_note(optimised, monkeypatch):
    """A step steer that cannot run (no equilibrium, say) leaves a note in the section;
    its quantities are undefined, the others are drawn."""
    result, _ = optimised

    def fail(ctx, state):
        raise KinematicsError("no equilibrium at the step")
    monkeypatch.setattr(report_handling.events, "step_event", fail)
    data = report_data(result)
    h = data.section("handling")
    for d, r in h.states["unladen"].items():
        assert r.step is None and r.ramp is not None, d
        assert r.notes == ["step: not simulated (no equilibrium at the step)"], d
        assert r.quantities["handling.step.tb_factor_deg_s"] is None
    s = HANDLING.build(None, data, h)
    texts = [b for b in s.blocks if isinstance(b, str)]
    assert "unladen, optimised: step: not simulated (no equilibrium at the step)." in texts
    assert not any(getattr(b, "key", "") == "handling_step" for b in s.blocks)
