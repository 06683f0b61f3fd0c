"""The handling events on a study's own corners (quantity_sets/handling_events.py): the
vehicle the time-domain model is built from, and bounds on the events' results as
simulation checks."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from suspopt.errors import InputError
from suspopt.optimise.numeric import numeric_context
from suspopt.optimise.quantities import resolve
from suspopt.optimise.quantity_sets import handling_events as he
from suspopt.study.loader import load_study
from suspopt.study.runner import evaluate

ROOT = Path(__file__).resolve().parents[2]
STUDY = ROOT / "studies" / "minicar_handling.toml"


@pytest.fixture(scope="module")
def ctx():
    return numeric_context(load_study(STUDY).problem())


def test_steering_lookup_turns_at_the_kinematic_ratio(ctx):
    """The steering lookup (the rack solved at ±half a turn) against the kinematics'
    own steering ratio (the exact derivative at the centre): its central slope."""
    v = he.handling_vehicle(ctx, "unladen")
    sw, road = (np.asarray(x) for x in v.steering)
    k = len(sw) // 2
    slope = (road[k + 1] - road[k - 1]) / (sw[k + 1] - sw[k - 1])
    assert slope == pytest.approx(v.steering_ratio, rel=1e-2)
    assert 1 / v.steering_ratio == pytest.approx(ctx.metric("front", "steering_ratio", 0.0, ""))
    # the right wheel is the mirror (-left(-x)): the outer wheel of a left turn (the
    # right) steers less than the inner one when the linkage has Ackermann
    assert road[-1] > 0 and road[0] < 0


def test_travel_curves_are_the_corners_solved_angles(ctx):
    """The toe curve the model reads, at its points, against the corner solver's own
    toe (toe-in + on the left wheel is a steer to the right)."""
    v = he.handling_vehicle(ctx, "unladen")
    z, steer = (np.asarray(x) for x in v.front.steer_over_travel)
    s = ctx.solver("front", "unladen")
    toe = s.metrics(s.solve(z * 1000))["toe_deg"].to_numpy()
    assert np.allclose(steer, -np.radians(toe), atol=1e-9)


def test_time_domain_ramp_steer_against_the_condensed_gradient(ctx):
    """The time-domain ramp steer (its own tyres, loads and roll, the corners' curves)
    against the condensed closed form: the issue asks 2 %, measured 0.02 %."""
    for state in ("unladen", "laden"):
        K = resolve(f"handling.understeer_gradient_deg_per_g@{state}", ("front", "rear"),
                    ("unladen", "laden")).condensed(ctx)
        assert he.ramp_event(ctx, state).understeer_deg_per_g == pytest.approx(K, rel=5e-3)


def _study(tmp_path, extra, mode="analyse"):
    """minicar_handling at its design state alone, without the lane change and without
    its own targets (fast), and ``extra``."""
    text = STUDY.read_text().replace('"../hardpoints/', f'"{ROOT}/hardpoints/')
    text = re.sub(r"\[load_states\.laden\].*?(?=\[handling\])", "", text, flags=re.S)
    text = re.sub(r"lane_change_speed_kmh = .*\n", "", text)
    text = text[:text.index("# reported, not bounded")]
    text = text.replace('mode = "analyse"', f'mode = "{mode}"') + extra
    path = tmp_path / "study.toml"
    path.write_text(text)
    return load_study(path)


CHECK = """
[[targets]]
name = "check"
quantity = "handling.step.yaw_response_time_s@unladen"
max = {limit}
"""


def test_a_bound_on_an_event_is_checked_by_the_simulation(tmp_path, ctx):
    step = he.step_event(ctx, "unladen")
    t90 = step.yaw_rate.response_time_s
    for limit, passes in ((t90 + 0.05, True), (t90 - 0.05, False)):
        r = evaluate(_study(tmp_path, CHECK.format(limit=limit)))
        t = r.targets["check"]
        assert t.predicted is None and t.agrees is None
        assert t.verification == "checked by the simulation"
        assert t.verified == pytest.approx(t90, rel=1e-9)
        assert t.passed is passes


def test_an_event_is_not_held_by_the_optimiser(tmp_path):
    """An optimise study moving the front bar: the same optimum with and without a
    bound on an event (the check adds no row to the NLP), and the check judged."""
    var = """
[[variables]]
path = "axle.front.arb_N_m_per_deg"
lower = 0.0
upper = 400.0
[[targets]]
quantity = "handling.understeer_gradient_deg_per_g@unladen"
min = -1.2
"""
    plain = evaluate(_study(tmp_path, var, "optimise"))
    checked = evaluate(_study(tmp_path, var + CHECK.format(limit=0.01), "optimise"))
    bar = "axle.front.arb_N_m_per_deg"
    assert {v.name: v.optimised for v in checked.variables}[bar] == pytest.approx(
        {v.name: v.optimised for v in plain.variables}[bar], rel=1e-9)
    assert not checked.targets["check"].passed


@pytest.mark.parametrize("extra, why", [
    ('minimise = 1.0', "can only bound it"),
    ('max = 1.0\nover_travel_mm = [-10.0, 10.0]', "can only bound it")])
def test_an_event_target_that_is_not_a_bound_is_refused(tmp_path, extra, why):
    text = '\n[[targets]]\nquantity = "handling.step.yaw_overshoot_pct"\n' + extra + "\n"
    with pytest.raises(InputError, match=why) as e:
        _study(tmp_path, text).problem()
    assert e.value.key.endswith(".quantity")


def test_default_step_reaches_the_standards_lateral_acceleration(ctx):
    """ISO 7401's 4 m/s² steady state, found on the model by secant steps."""
    step = he.step_event(ctx, "laden")
    assert step.lateral_acceleration.steady == pytest.approx(he.STEP_AY, rel=he.STEP_AY_TOL)


def _bushed_sedan(tmp_path):
    """studies/sedan_kc.toml's bushed corners in analyse mode with tyres and steering."""
    s = (ROOT / "studies" / "sedan_kc.toml").read_text()
    s = s[:s.index("[[load_cases]]")].replace('"../hardpoints/', f'"{ROOT}/hardpoints/')
    s = s.replace('mode = "optimise"', 'mode = "analyse"').replace(
        "drive_front_share = 1.0", "drive_front_share = 1.0\nc_factor_mm_per_rev = 50.0")
    for axle in ("front", "rear"):
        s = s.replace(f"[axle.{axle}]\n", f"[axle.{axle}.tyre]\ncornering_stiffness_N_per_deg"
                      f" = 1300.0\npneumatic_trail_mm = 30.0\n\n[axle.{axle}]\n", 1)
    path = tmp_path / "sedan.toml"
    path.write_text(s + "\n[handling]\nspeed_kmh = 100.0\n")
    return numeric_context(load_study(path).problem())


def test_compliance_lookups_have_the_rigs_slope(tmp_path):
    """The steer and inclination lookups over the wheel's own force (the nonlinear rig
    under the force and its aligning moment −t_p·F) against the K&C quantities (the
    rig's compliance at ±1 kN): their slope at zero, within the curvature between
    ±1 kN and the lookup's first points."""
    c = _bushed_sedan(tmp_path)
    v = he.handling_vehicle(c, "")
    tp = 30.0
    for axle, rec in (("front", v.front), ("rear", v.rear)):
        kc = {k: resolve(f"{axle}.kc.{k}", ("front", "rear"), ("unladen",)).verify(c)
              for k in ("lateral_toe_deg_per_kN", "aligning_toe_deg_per_kN_m",
                        "lateral_camber_deg_per_kN", "aligning_camber_deg_per_kN_m")}
        for lookup, toe_or_camber, sign in ((rec.steer_over_force, "toe", 1.0),
                                            (rec.inclination_over_force, "camber", -1.0)):
            f, val = (np.asarray(x) for x in lookup)
            k = len(f) // 2
            slope = (val[k + 1] - val[k - 1]) / (f[k + 1] - f[k - 1])     # rad/N
            # the rig's lateral load points to the centre (−F on the left wheel), its
            # moment is the aligning one: steer = −Δtoe, inclination = +Δcamber
            kn = kc[f"lateral_{toe_or_camber}_deg_per_kN"] \
                + kc[f"aligning_{toe_or_camber}_deg_per_kN_m"] * tp / 1000
            assert slope == pytest.approx(sign * math.radians(kn) / 1000, rel=0.03), \
                (axle, toe_or_camber)


@pytest.mark.parametrize("extra, key, why", [
    ('\n[[targets]]\nquantity = "handling.lane_change.cones_hit"\nminimise = 1.0\n',
     "targets[", "can only bound it"),
    ("", "handling.step_steer_deg", "greater than 0"),
    ("", "handling.lane_change_speed_kmh", "unknown key")])
def test_bad_handling_input_is_one_line_and_exit_2(tmp_path, capsys, extra, key, why):
    """The command's answer to a bad handling input: one line naming the file, the key
    and the reason, exit 2, nothing written."""
    from suspopt.cli.main import main
    text = STUDY.read_text().replace('"../hardpoints/', f'"{ROOT}/hardpoints/') + extra
    if key == "handling.step_steer_deg":
        text = text.replace("[handling]\n", "[handling]\nstep_steer_deg = 0.0\n")
    elif key == "handling.lane_change_speed_kmh":
        text = text.replace("lane_change_speed_kmh", "lane_change_speed_km_h")
    path = tmp_path / "study.toml"
    path.write_text(text)
    out = tmp_path / "out"
    code = main(["run", str(path), "--out", str(out), "--quiet"])
    err = capsys.readouterr().err.strip()
    assert code == 2 and not out.exists()
    assert len(err.splitlines()) == 1 and str(path) in err and why in err, err
    assert (key in err) if key != "handling.lane_change_speed_kmh" else "lane_change" in err


def test_results_list_the_targets_in_the_files_order(tmp_path):
    """A check among the targets keeps its place in results.json (the NLP's targets
    and the checks are two lists in the problem)."""
    extra = """
[[targets]]
quantity = "handling.step.yaw_response_time_s@unladen"
max = 5.0
[[targets]]
quantity = "front.roll_steer_deg_per_deg"
min = -1.0
[[targets]]
name = "first"
quantity = "handling.step.roll_response_time_s@unladen"
max = 5.0
[[targets]]
name = "second"
quantity = "front.camber_deg"
min = -10.0
"""
    r = evaluate(_study(tmp_path, extra))
    names = list(r.targets)
    assert names[-2:] == ["first", "second"]
    assert names.index("handling.step.yaw_response_time_s@unladen") < names.index(
        "front.roll_steer_deg_per_deg")


def test_time_domain_ramp_steer_on_bushed_corners(tmp_path):
    """The bushed sedan (compliance steer from the rig's lookups, a MacPherson front and
    a five-link rear): the time-domain ramp steer against the condensed gradient (the
    K&C quantities' linear compliance) within 2 %."""
    c = _bushed_sedan(tmp_path)
    K = resolve("handling.understeer_gradient_deg_per_g", ("front", "rear"),
                ("unladen",)).condensed(c)
    assert he.ramp_event(c, "").understeer_deg_per_g == pytest.approx(K, rel=0.02)


def test_a_right_hand_corner_file_leaves_the_handling_undefined(tmp_path):
    """The handling models take left corners: a right-hand file gives no handling
    values (None in results.json), not a traceback."""
    from suspopt.geometry.io import hardpoints_from_toml, hardpoints_toml
    src = ROOT / "hardpoints" / "minicar_front.toml"
    right = hardpoints_from_toml(src.read_text(), str(src)).mirrored()
    (tmp_path / "front_right.toml").write_text(hardpoints_toml(right))
    text = STUDY.read_text().replace('"../hardpoints/minicar_front.toml"',
                                     f'"{tmp_path / "front_right.toml"}"')
    text = text.replace('"../hardpoints/', f'"{ROOT}/hardpoints/')
    text = re.sub(r"\[load_states\.laden\].*?(?=\[handling\])", "", text, flags=re.S)
    text = text[:text.index("# reported, not bounded")]
    path = tmp_path / "study.toml"
    path.write_text(text + '[[targets]]\nquantity = "front.camber_deg"\nmin = -10.0\n')
    r = evaluate(load_study(path))
    assert r.quantities["handling.understeer_gradient_deg_per_g"] is None
    assert r.quantities["handling.step.yaw_response_time_s"] is None
    assert r.predicted_quantities["handling.understeer_gradient_deg_per_g"] is not None
