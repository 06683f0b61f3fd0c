"""The understeer example (studies/minicar_understeer.toml, issue 21 item 4): seed 001's
oversteering minicar, the front tie rod's heights and the front bar moved for a target
understeer gradient and laden yaw-rate gain at 80 km/h, run once through the command.
It solves; every target with an independent verification (the ramp steer, the
re-solved kinematics) is confirmed by it; the trade is the one its comment explains."""

import pytest

STUDY = "minicar_understeer.toml"


@pytest.fixture(scope="module")
def run(example_run):
    return example_run(STUDY)


def test_the_example_solves_and_its_targets_are_verified(run):
    code, doc, _ = run
    assert code == 0 and doc["status"] == "optimal", doc["status"]
    for t in doc["targets"]:
        assert t["pass"], (t["name"], t["predicted"], t["verified"])
        if t["name"].startswith("front.roll_stiffness"):
            # the objective: springs + bar, an input sum (nothing to verify it against)
            assert t["agrees"] is None
            continue
        if t["verification"] == "checked by the simulation":     # an event's bound
            assert t["predicted"] is None and t["agrees"] is None
            continue
        assert t["verification"] == "independent", t["name"]
        assert t["agrees"], (t["name"], t["predicted"], t["verified"])
    checked = {t["name"] for t in doc["targets"]
               if t["verification"] == "checked by the simulation"}
    assert checked == {"time-domain ramp steer", "yaw response time", "ISO 3888-2 cones"}
    K = next(t for t in doc["targets"] if t["name"].startswith("handling.understeer"))
    assert K["verified"] == pytest.approx(K["predicted"], rel=5e-3)
    assert K["verified"] == pytest.approx(-0.5, abs=0.05)
    # the time-domain ramp steer against the condensed gradient (issue 21: within 2 %)
    ramp = next(t for t in doc["targets"] if t["name"] == "time-domain ramp steer")
    assert ramp["verified"] == pytest.approx(K["predicted"], rel=0.02)


def test_the_trade(run):
    """The bar stiffened to its bound, the front's roll steer turned toe-out in bump
    (the front axle steering out of the turn), the roll gradient down."""
    _, doc, _ = run
    moved = {v["name"]: v["optimised"] for v in doc["variables"]}
    assert moved["axle.front.arb_N_m_per_deg"] == pytest.approx(400.0, rel=1e-3)
    q = doc["quantities"]
    assert q["front.roll_steer_deg_per_deg"] < -0.2           # baseline -0.013
    assert q["roll_gradient_deg_per_g"] < 3.5                 # baseline 5.6 (ramp)
