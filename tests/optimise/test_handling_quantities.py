"""The handling quantities on seed 001's minicar (studies/minicar_handling.toml): roll
steer against the re-solved kinematics and the corner's closed form, the understeer
gradient against the ramp steer, the study run through the command, bad tyre inputs."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from conftest import ROOT, study_refused
from suspopt.axles import AXLES
from suspopt.dynamics.handling import DEG
from suspopt.optimise.numeric import numeric_context
from suspopt.optimise.quantities import QUANTITIES
from suspopt.optimise.quantity_sets import handling as H
from suspopt.optimise.quantity_sets.ride import _load_transfer, roll_stiffness
from suspopt.study.loader import load_study

STUDY = ROOT / "studies" / "minicar_handling.toml"


@pytest.fixture(scope="module")
def ctx():
    return numeric_context(load_study(STUDY).problem())


@pytest.mark.parametrize("axle", AXLES)
def test_roll_steer_against_the_kinematics(ctx, axle, monkeypatch):
    """The exact derivative against (a) the central difference of the re-solved
    road-wheel angles at ±0.5 deg of roll and (b) an independent corner's closed form:
    the right wheel bumps by t/2·φ, the left rebounds, each toe change d(toe)/dz·t/2·φ
    steers the axle left for toe-in in bump (plus the body's rotation of a toed,
    cambered wheel, tan γ·sin τ)."""
    q = QUANTITIES["{axle}.roll_steer_deg_per_deg"]
    exact = float(q.fn(ctx, axle, "", 0.0))
    # the difference's truncation error falls as the step squared
    assert q.verify(ctx, axle, "", 0.0) == pytest.approx(exact, rel=5e-3)
    monkeypatch.setattr(H, "ROLL_STEP_DEG", 0.1)
    assert q.verify(ctx, axle, "", 0.0) == pytest.approx(exact, rel=2.5e-4)
    d = ctx.solver(axle, "").design()
    closed = d["bump_steer_deg_per_mm"] * d["half_track_mm"] * DEG + math.tan(
        math.radians(d["camber_deg"])) * math.sin(math.radians(d["toe_deg"]))
    assert exact == pytest.approx(closed, rel=1e-6, abs=1e-9)
    if axle == "rear":       # Table 10's toe-out in bump: the rear steers out of the turn
        assert exact < -0.1


def _ramp_roll(ctx, state, ay_g):
    """The roll ramp's linear terms (odd fit): body roll (deg/g), {axle: suspension
    roll (deg/g)}, {axle: load transfer per tyre (N/g)}."""
    rr = H.ramp(ctx, state, ay_g)
    odd = np.column_stack([rr.ay_g, rr.ay_g ** 3])

    def fit(v):
        return np.linalg.lstsq(odd, v, rcond=None)[0][0]
    phi_s, transfer = {}, {}
    for a in AXLES:
        half = ctx.solver(a, state).design()["half_track_mm"]
        phi_s[a] = fit(np.degrees((rr.travel_mm[a, "right"] - rr.travel_mm[a, "left"])
                                  / (2 * half)))
        transfer[a] = fit((rr.fz_N[a, "right"] - rr.fz_N[a, "left"]) / 2)
    return fit(rr.roll_deg), phi_s, transfer


def _assert_roll_against_the_ramp(ctx, state, ay_g, rel_roll, rel_transfer):
    phi, phi_s, transfer = H.roll_per_g(ctx, state)
    r_phi, r_phi_s, r_transfer = _ramp_roll(ctx, state, ay_g)
    assert float(phi) == pytest.approx(r_phi, rel=rel_roll)
    for a in AXLES:
        assert float(phi_s[a]) == pytest.approx(r_phi_s[a], rel=rel_roll)
        assert float(transfer[a]) == pytest.approx(r_transfer[a], rel=rel_transfer)
    # DESIGN.md's condensed roll gradient (the tyres under the elastic moment only, the
    # suspension its share K_a/K_s) rolls the suspension 5-10 % less
    lt = _load_transfer(ctx, state)
    for a in AXLES:
        condensed = lt.k_axle[a] * lt.roll_deg_per_g / roll_stiffness(ctx, a, state)
        assert float(condensed) < 0.96 * r_phi_s[a]


@pytest.mark.parametrize("state", ["", "laden"])
def test_roll_with_tyres_against_the_roll_ramp(ctx, state):
    """The closed-form body and per-axle suspension roll and load transfer
    (dynamics.roll.roll_with_tyres on the kinematics' roll centres, camber gains and
    contact rise) against the roll ramp's linear terms (the energy of both axles'
    re-solved kinematics, no roll centre in it): measured 0.05 %, 0.15 % (transfer)."""
    _assert_roll_against_the_ramp(ctx, state, H.RAMP_STEER_G, 1e-3, 3e-3)


def test_roll_with_tyres_on_the_sedan():
    """Seed 003's sedan (MacPherson front, five-link rear, cambered wheels whose
    contacts rise unlike an upright wheel's r·γ′²): measured 0.25 %."""
    from suspopt.optimise.quantity_sets.ride import RAMP_G

    sedan = numeric_context(load_study(ROOT / "studies" / "full_vehicle.toml").problem())
    _assert_roll_against_the_ramp(sedan, "", RAMP_G, 4e-3, 4e-3)


def test_understeer_gradient_against_the_ramp_steer(ctx):
    """The ramp steer's gradient (odd fit, 0.05-0.4 g) against the condensed K, both
    load states, within 0.2 % (the issue asks 2 %; measured 0.03 %)."""
    for state in ("", "laden"):
        K = H.understeer_rad_per_g(ctx, state) / DEG
        K_ramp = H.ramp_steer_result(ctx, state).understeer_rad_per_g(H.FIT_G) / DEG
        assert float(K) == pytest.approx(K_ramp, rel=2e-3)


def test_optimised_roll_steer_and_bar_for_a_target_understeer(tmp_path):
    """Optimise mode: IPOPT moves the rear toe link's inner z (roll-steer geometry) and
    the front bar to a target understeer gradient of 0.5 deg/g; on the written design
    the ramp steer confirms the condensed gradient within 0.5 %."""
    import json

    from suspopt.cli.main import main

    text = STUDY.read_text().replace('"../hardpoints/', f'"{ROOT}/hardpoints/')
    text = text.replace('mode = "analyse"', 'mode = "optimise"')
    # the design state alone and no lane change: the report's events stay few
    text = re.sub(r"\[load_states\.laden\].*?(?=\[handling\])", "", text, flags=re.S)
    text = re.sub(r"lane_change_speed_kmh = .*\n", "", text)
    text = text[:text.index("# reported, not bounded")] + """
[[variables]]
path = "axle.rear.hardpoints.tierod_inner.z"
range = [-30.0, 30.0]
[[variables]]
path = "axle.front.arb_N_m_per_deg"
lower = 0.0
upper = 400.0
[[targets]]
quantity = "handling.understeer_gradient_deg_per_g@unladen"
equal = 0.5
tolerance = 0.05
[[targets]]
quantity = "roll_gradient_deg_per_g@unladen"
max = 4.5
"""
    f = tmp_path / "study.toml"
    f.write_text(text)
    code = main(["run", str(f), "--out", str(tmp_path / "out"), "--quiet"])
    doc = json.loads((tmp_path / "out" / "results.json").read_text())
    assert code in (0, 1)
    moved = {v["name"]: v["optimised"] for v in doc["variables"]}
    assert moved["axle.rear.hardpoints.tierod_inner.z"] != pytest.approx(-104.51, abs=1.0)
    K = next(t for t in doc["targets"] if t["name"].startswith("handling."))
    assert K["predicted"] == pytest.approx(0.5, abs=0.05 + 1e-6)
    problem = load_study(f).problem()
    ctx = numeric_context(problem, problem.values(moved))
    K_num = float(H.understeer_rad_per_g(ctx, "")) / DEG
    K_ramp = H.ramp_steer_result(ctx, "").understeer_rad_per_g(H.FIT_G) / DEG
    assert K_num == pytest.approx(K["predicted"], rel=1e-6)     # the NLP's own formula
    assert K_ramp == pytest.approx(K["verified"], rel=1e-5)     # the files as written
    assert K_ramp == pytest.approx(K_num, rel=5e-3)


def test_the_study_runs_and_verifies(example_run):
    """The analyse-mode study: every handling quantity predicted and verified; the
    yaw gain and characteristic speed of the verification follow from its own K."""
    code, doc, _ = example_run("minicar_handling.toml")
    assert code in (0, 1)
    t = {r["name"]: r for r in doc["targets"]
         if r["verification"] != "checked by the simulation"}     # the events' bounds
    assert all(r["verification"] == "independent" for r in t.values())
    K = t["handling.understeer_gradient_deg_per_g@unladen"]
    assert K["predicted"] < 0 and K["verified"] < 0                  # this car oversteers
    assert K["verified"] == pytest.approx(K["predicted"], rel=5e-3)
    assert all(r["agrees"] for r in t.values())
    v = t["handling.characteristic_speed_kmh@unladen"]["verified"]
    assert v == pytest.approx(3.6 * math.sqrt(9.80665 * 2.35 / abs(K["verified"] * DEG)),
                              rel=1e-6)
    assert t["front.roll_steer_deg_per_deg"]["verified"] == pytest.approx(
        t["front.roll_steer_deg_per_deg"]["predicted"], rel=0.01)


@pytest.mark.parametrize("edit, pattern", [
    (("cornering_stiffness_N_per_deg = 690.0", "cornering_stiffness_N_per_deg = 0.69"),
     r"cornering_stiffness_N_per_deg"),
    (("pneumatic_trail_mm = 25.0", "pneumatic_trail_mm = -25.0"), r"pneumatic_trail_mm"),
    (("peak_mu = 0.9", "peak_mu = 90.0"), r"peak_mu"),
    (("speed_kmh = 80.0 ", "speed_kmh = -80.0 "), r"speed_kmh"),
])
def test_bad_tyre_input_is_refused_in_one_line(capsys, tmp_path, edit, pattern):
    text = STUDY.read_text().replace('"../hardpoints/', f'"{ROOT}/hardpoints/')
    assert edit[0] in text
    study_refused(capsys, tmp_path, text.replace(edit[0], edit[1], 1), pattern, "check")


def test_roll_steer_of_a_coupled_axle():
    """A twist beam: in roll the other wheel moves opposite (the beam twists); the exact
    derivative along that motion against the re-solved road-wheel angles."""
    ctx = numeric_context(load_study(ROOT / "studies" / "twist_beam_rear_kinematics.toml")
                          .problem())
    q = QUANTITIES["{axle}.roll_steer_deg_per_deg"]
    exact = float(q.fn(ctx, "rear", "", 0.0))
    assert abs(exact) > 0.01
    assert q.verify(ctx, "rear", "", 0.0) == pytest.approx(exact, rel=5e-3)


@pytest.mark.parametrize("axle", AXLES)
def test_contact_rise_against_the_kinematics(ctx, axle):
    """The contact's rise and its curvature over travel (exact, the pose's first and
    second sensitivities) against central differences of the re-solved contact point's
    height; the upright minicar wheels' curvature is r·γ′² (a cambering wheel lifts
    its contact)."""
    s = ctx.solver(axle, "")
    h = 1.0
    z = s.metrics(s.solve(np.array([-h, 0.0, h])))["contact_point_z_mm"].to_numpy()
    rise = ctx.station(axle, H._CONTACT_RISE, 0.0, "", [])
    assert rise[0] == pytest.approx((z[2] - z[0]) / (2 * h), rel=1e-5)
    assert rise[1] == pytest.approx((z[2] - 2 * z[1] + z[0]) / h ** 2, rel=1e-3)
    d = s.design()
    gain = math.radians(d["camber_gain_deg_per_mm"])
    assert d["camber_deg"] == pytest.approx(0.0, abs=1e-9)
    assert rise[1] == pytest.approx(ctx.input(f"axle.{axle}.loaded_radius_mm") * gain ** 2,
                                    rel=1e-3)
