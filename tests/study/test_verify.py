"""Issue 18: verification that can disagree, and results that say what they are.

- ``predicted_quantities`` (the condensed formulas of the NLP and the sweeps) beside
  ``quantities`` (the verification models);
- a quantity whose verification restates the NLP's expression is "not independently
  verified" (``agrees`` null), not "agrees";
- the agreement window and an equal target's pass, checked on verify's own functions with
  constructed values (absolute numbers, not the code's constants re-derived);
- the NLP's band lies inside the user's, by a default margin: an optimum on an edge
  verifies with room;
- a soft target a converged solve misses is a compromise, with what limits it;
- an infeasible target that no design can meet is named alone, not the target next to it.
"""

import json

import numpy as np
import pytest

from conftest import ROOT
from suspopt.cli.main import main
from suspopt.optimise.quantities import Quantity, QuantityRef, resolve
from suspopt.optimise.targets import Bounds, target_kind
from suspopt.study.verify import _verify_target

STUDIES = ROOT / "studies"


def study_text(name, targets, mode="optimise", study_name="case"):
    """An example study's head (axle, variables, packaging) with new targets."""
    src = (STUDIES / name).read_text().replace('"../hardpoints/', f'"{ROOT}/hardpoints/')
    head = src.split("[[targets]]")[0]
    head = head.replace('mode = "optimise"', f'mode = "{mode}"')
    import re
    head = re.sub(r'name = "[^"]*"', f'name = "{study_name}"', head, count=1)
    return head + targets


# -- verify's functions on constructed values ---------------------------------------------
class Ctx:
    """A numeric context whose kinematic metric is a given number (the verification's
    value); the NLP's prediction is passed separately."""

    def __init__(self, value):
        self.value = value

    def metric(self, axle, name, z, state):
        return self.value if np.ndim(z) == 0 else np.full(np.shape(z), self.value)


def target(name, kind, **kw):
    ref = resolve(name, ("front",), ("design",))
    return target_kind(kind)(name, ref, np.array([0.0]), np.array([0.0]), **kw)


def test_a_disagreement_of_005_deg_is_flagged_and_0005_is_not():
    """The agreement window is 1 % of the unit's nominal size: 0.01 deg for a deg
    quantity. A 0.05 deg disagreement must be flagged (a degree scale 10x too large
    would hide it), 0.005 deg must not (10x too small would flag it)."""
    t = target("front.kpi_deg", "bounds", lower=9.0, upper=14.0)
    assert t.ref.quantity.unit == "deg"
    off = _verify_target(t, Ctx(11.0), 11.05)
    assert off.agrees is False and "disagree" in off.message
    assert off.passed                                  # within its band all the same
    assert _verify_target(t, Ctx(11.0), 11.005).agrees is True
    # mm: 1 % of 10 mm
    r = target("front.rc_height_mm", "bounds", lower=0.0, upper=100.0)
    assert _verify_target(r, Ctx(50.0), 50.5).agrees is False
    assert _verify_target(r, Ctx(50.0), 50.05).agrees is True


def test_an_equal_target_passes_on_its_verified_value_not_the_prediction():
    t = target("front.kpi_deg", "equal", goal=12.0, tolerance=0.2)
    v = _verify_target(t, Ctx(12.5), 12.0)             # predicted on goal, verified off
    assert v.value == 12.5 and v.passed is False
    v = _verify_target(t, Ctx(12.1), 12.5)             # verified within, predicted off
    assert v.passed is True and v.agrees is False


def test_a_verification_that_restates_the_nlp_expression_is_not_independent():
    fn = lambda ctx, axle, state, z: ctx.value          # noqa: E731
    same = Quantity("x_deg", "deg", "", fn)
    own = Quantity("y_deg", "deg", "", fn, verify=lambda ctx, axle, state, z: ctx.value)
    restated = Quantity("z_deg", "deg", "", fn, verify=fn)
    assert not same.verified_independently and not restated.verified_independently
    assert own.verified_independently
    for q, agrees in ((same, None), (own, True)):
        t = Bounds(q.pattern, QuantityRef(q.pattern, q, None, ""), np.array([0.0]),
                   np.array([0.0]), lower=0.0, upper=2.0)
        v = _verify_target(t, Ctx(1.0), 1.0)
        assert v.agrees is agrees and v.passed
        assert ("not independently verified" in v.message) is (agrees is None)
    # a restated verification that still disagrees (the written file differs): flagged
    t = Bounds("x", QuantityRef("x", same, None, ""), np.array([0.0]), np.array([0.0]),
               lower=0.0, upper=2.0)
    assert _verify_target(t, Ctx(1.0), 1.5).agrees is False


def test_the_registry_marks_what_its_verifications_are():
    reg = {n: q for n, q in __import__("suspopt.optimise.quantities", fromlist=["x"])
           .registry().items()}
    # kinematics: re-solved from the written file by the continuation solver
    assert reg["{axle}.rc_height_mm"].verified_independently
    assert reg["roll_gradient_deg_per_g"].verified_independently      # the roll ramp
    assert reg["braking.distance_m"].verified_independently           # the stop simulation
    # the closed form given as its own verification, and formulas with no verify
    for name in ("braking.capsize_decel_g", "braking.fluid_volume_ratio",
                 "{axle}.wheel_rate_N_per_mm", "{axle}.spring_inclination_deg",
                 "pitch_gradient_braking_deg_per_g"):
        assert not reg[name].verified_independently, name


def test_not_independently_verified_in_results_and_the_table(tmp_path, capsys):
    """A spring-inclination band (a formula of the hardpoints; its verification is the
    same formula on the written file): agrees null, said in the results and the run."""
    f = tmp_path / "s.toml"
    f.write_text(study_text("sedan_macpherson_kinematics.toml", '''
[[targets]]
quantity = "front.spring_inclination_deg"
min = -5.0
max = 5.0
[[targets]]
quantity = "front.kpi_deg"
min = 9.0
max = 14.0
''', mode="analyse"))
    code = main(["run", str(f), "--out", str(tmp_path / "out")])
    out = capsys.readouterr().out
    doc = json.loads((tmp_path / "out" / "results.json").read_text())
    assert code == 0
    t = {x["name"]: x for x in doc["targets"]}
    inc, kpi = t["front.spring_inclination_deg"], t["front.kpi_deg"]
    assert inc["agrees"] is None and inc["verification"] == "not independently verified"
    assert "not independently verified" in inc["message"] and inc["pass"] is True
    assert kpi["agrees"] is True and kpi["verification"] == "independent"
    assert "not independently verified" in out
    html = (tmp_path / "out" / "report.html").read_text()
    assert "not independently verified" in html


# -- predicted_quantities: the condensed formulas, as a sweep gives them ------------------
def test_predicted_quantities_are_the_sweeps_condensed_values():
    from suspopt.study.loader import load_study
    from suspopt.study.runner import evaluate
    from suspopt.study.schema.sweep import Sweep
    from suspopt.study.sweep.evaluate import Analyser
    from suspopt.study.sweep.points import make_plan

    study = load_study(STUDIES / "minicar_rates_sweep.toml")
    r = evaluate(study)
    doc = r.document().dump()
    assert set(doc["predicted_quantities"]) == set(doc["quantities"])
    path = "axle.front.spring_rate_N_per_mm"
    v0 = study.inputs.get(path).value
    plan = make_plan(study, params=[Sweep.model_validate(
        {"parameters": [{"path": path, "values": [v0]}]}).parameters[0]])
    batch = Analyser(study, plan).run([0], plan.points[[0]])    # the sweep at the study
    sweep = dict(zip(plan.quantities, batch.outputs[0]))
    for name in ("roll_gradient_deg_per_g", "front.ride_frequency_hz", "lltd_front"):
        pred, ver = r.predicted_quantities[name], r.quantities[name]
        assert pred == pytest.approx(sweep[name], rel=1e-9), name
        assert doc["predicted_quantities"][name] == pred
        assert abs(pred - ver) > 1e-4 * abs(ver), name     # two models, two numbers
    # a kinematic quantity: one formula, re-solved poses: the same number
    assert r.predicted_quantities["front.rc_height_mm"] == pytest.approx(
        r.quantities["front.rc_height_mm"], abs=1e-6)


# -- the NLP's band inside the user's -----------------------------------------------------
def test_the_transcribed_bands_lie_inside_the_users(tmp_path):
    from suspopt.optimise.transcription import transcription
    from suspopt.study.loader import load_study

    f = tmp_path / "s.toml"
    f.write_text(study_text("sedan_macpherson_kinematics.toml", '''
[[targets]]
quantity = "front.rc_height_mm"
equal = 75.0
tolerance = 3.0
[[targets]]
quantity = "front.kpi_deg"
min = 9.0
max = 14.0
[[targets]]
quantity = "front.scrub_radius_mm"
min = 20.0
max = 60.0
margin = 0.5
[[targets]]
quantity = "front.camber_gain_deg_per_mm"
max = -0.012
'''))
    problem = load_study(f).problem()
    tr = transcription(problem)
    rows = dict(tr.rows)
    spec = {t.name: t for t in problem.targets}

    def band(name):               # the NLP's band in the quantity's own unit
        sl, t = rows[name], spec[name]
        lo, hi = tr.lbg[sl] * t.scale, tr.ubg[sl] * t.scale
        return (lo + t.goal, hi + t.goal) if t.kind == "equal" else (lo, hi)
    lo, hi = band("front.rc_height_mm")
    assert np.all(72.0 < lo) and np.all(hi < 78.0)                # inside 75 ± 3
    assert np.all(lo < 72.1) and np.all(hi > 77.9)                # ... by a small margin
    lo, hi = band("front.kpi_deg")
    assert np.all(9.0 < lo) and np.all(hi < 14.0)
    assert np.all(lo < 9.05) and np.all(hi > 13.95)
    lo, hi = band("front.scrub_radius_mm")                        # the given margin
    assert lo == pytest.approx(20.5, abs=1e-12) and hi == pytest.approx(59.5, abs=1e-12)
    lo, hi = band("front.camber_gain_deg_per_mm")
    assert np.all(lo == -np.inf) and np.all(hi < -0.012) and np.all(hi > -0.0121)


# -- a curve no design within the limits can fit: a compromise, and what holds it ---------
CURVE_CASE = '''
[[targets]]
name = "toe curve"
quantity = "front.toe_deg"
curve = "toe.csv"
over_travel_mm = [-50.0, 50.0]
tolerance = 0.02
[[targets]]
quantity = "front.rc_height_mm"
equal = 60.0
tolerance = 3.0
[[targets]]
quantity = "front.camber_gain_deg_per_mm"
max = -0.012
'''


@pytest.fixture(scope="module")
def compromise(tmp_path_factory):
    """Issue 18 item 6: the sedan front with a zero-toe curve over ±50 mm (RMS 0.02 deg),
    a roll centre of 60 ± 3 mm and a camber gain <= -0.012 deg/mm. The baseline (RC
    91.6 mm) is outside the RC band; meeting it with the tie rod fixed costs toe."""
    d = tmp_path_factory.mktemp("compromise")
    z = np.linspace(-50.0, 50.0, 21)
    (d / "toe.csv").write_text("travel_mm,toe_deg\n" + "".join(f"{a:g},0.0\n" for a in z))
    (d / "s.toml").write_text(study_text("sedan_macpherson_kinematics.toml", CURVE_CASE))
    return d


def test_a_missed_curve_is_a_compromise_with_what_limits_it(compromise):
    from suspopt.cli.study import _missed
    from suspopt.report.render import HTML, render
    from suspopt.study.loader import load_study
    from suspopt.study.result_folder import report_data
    from suspopt.study.runner import evaluate

    r = evaluate(load_study(compromise / "s.toml"))
    doc = r.document().dump()
    assert not r.ok
    assert doc["status"] == "optimal"                 # converged: DESIGN.md's meaning
    assert doc["soft_targets_missed"] == ["toe curve"]
    assert r.status_text.startswith("compromise")
    assert _missed(r.targets["toe curve"]).startswith("toe curve not met (rms error")
    t = {x["name"]: x for x in doc["targets"]}
    toe = t["toe curve"]
    assert toe["pass"] is False and toe["verified"] > 0.5
    limits = {(x["name"], x["bound"]) for x in toe["limited_by"]}
    # the roll-centre band's top edge and the camber-gain bound hold it (both active)
    assert {("front.rc_height_mm", "upper"),
            ("front.camber_gain_deg_per_mm", "upper")} <= limits
    names = {x["name"] for x in toe["limited_by"]}
    active = {v["name"] for v in doc["variables"] if v["active"]}
    assert names <= active | {"front.rc_height_mm", "front.camber_gain_deg_per_mm"}
    assert sum(x["share"] for x in toe["limited_by"]) == pytest.approx(1.0, abs=0.01)
    assert "limited_by" not in t["front.rc_height_mm"]
    # the roll centre parked on its edge verifies with room, not on the last digit
    rc = t["front.rc_height_mm"]
    assert rc["pass"] and 62.99 < rc["verified"] < 63.0 - 1e-3
    html = render(r.document(), report_data(r), None, (HTML,))[HTML].decode()
    assert "compromise" in html and "not met at the converged solution" in html
    # what limits it, limits it: without the roll-centre target the toe fits better
    (compromise / "free.toml").write_text(study_text(
        "sedan_macpherson_kinematics.toml", CURVE_CASE.split("[[targets]]\nquantity = "
                                                             '"front.rc_height_mm"')[0]
        + '[[targets]]\nquantity = "front.camber_gain_deg_per_mm"\nmax = -0.012\n'))
    free = evaluate(load_study(compromise / "free.toml"))
    assert free.targets["toe curve"].verified < toe["verified"] - 0.1


# -- an infeasible band: the target no design can meet is the one named -------------------
def test_an_unreachable_toe_band_is_named_not_the_gain_beside_it(tmp_path, capsys):
    f = tmp_path / "s.toml"
    f.write_text(study_text("sedan_macpherson_kinematics.toml", '''
[[targets]]
name = "gain"
quantity = "front.camber_gain_deg_per_mm"
equal = -0.017
tolerance = 0.001
[[targets]]
name = "toe band"
quantity = "front.toe_deg"
over_travel_mm = [-40.0, 40.0]
min = -0.05
max = 0.05
'''))
    code = main(["run", str(f), "--out", str(tmp_path / "out"), "--quiet"])
    err = capsys.readouterr().err
    doc = json.loads((tmp_path / "out" / "results.json").read_text())
    assert code == 1 and doc["status"] == "infeasible"
    assert doc["conflicts"] == ["toe band"]
    assert "toe band" in err and "gain" not in err
    t = {x["name"]: x for x in doc["targets"]}
    assert t["gain"]["pass"] is True and t["toe band"]["pass"] is False
