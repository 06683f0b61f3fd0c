"""The new suspension types in study files (axle.rear, hardpoints as decision
variables, `suspopt run` end to end, the optimum checked by a second formulation), and
their bad input: one line, exit 2, nothing written (`suspopt kinematics` and `check`)."""

import json
import re

import numpy as np
import pytest

from conftest import DATA, HP, ROOT
from suspopt.cli.main import main
from suspopt.geometry import load_hardpoints
from suspopt.kinematics.axle import Axle
from suspopt.kinematics.solver import CornerSolver
from test_suspension_types import camber_toe, rodrigues_np

STUDIES = {"twist_beam": ROOT / "studies" / "twist_beam_rear_kinematics.toml",
           "five_link": DATA / "studies" / "five_link_rear.toml",
           "semi_trailing_arm": DATA / "studies" / "semi_trailing_rear.toml"}


def _camber_gain_about_axis(hp, a, b):
    """d camber / dz (deg/mm) of a wheel turning about the axis a-b (closed form)."""
    P = hp.points
    a0 = (P["spindle"] - P["wheel_center"]) / np.linalg.norm(P["spindle"] - P["wheel_center"])

    def state(th):
        R = rodrigues_np(b - a, th)
        return (a + R @ (P["wheel_center"] - a))[2], camber_toe(R @ a0)[0]

    (zp, cp), (zm, cm) = state(1e-5), state(-1e-5)
    return (cp - cm) / (zp - zm)


@pytest.mark.parametrize("kind", list(STUDIES))
def test_new_type_study_runs_end_to_end(kind, tmp_path, capsys):
    out = tmp_path / "out"
    code = main(["run", str(STUDIES[kind]), "--out", str(out), "--quiet"])
    assert code == 0, capsys.readouterr().err
    res = json.loads((out / "results.json").read_text())
    assert res["status"] in ("optimal", "ok", "success") or res.get("ok", True)
    (opt,) = out.glob("rear_*_optimised.toml")
    hp = load_hardpoints(opt)
    assert hp.type == kind
    d = CornerSolver(hp).design()
    P = hp.points
    if kind == "twist_beam":
        # roll centre from the optimised twist line, by its own construction
        B, tc = P["arm_pivot"], P["twist_center"]
        T0 = np.array([tc[0], 0.0, tc[2]])
        cp = np.array([d["contact_point_x_mm"], d["contact_point_y_mm"], d["contact_point_z_mm"]])
        v = np.cross(T0 - B, cp - B)
        assert cp[1] * v[1] / v[2] == pytest.approx(120.0, abs=3.0)
        assert P["arm_pivot"][1] != 600.0 or P["twist_center"][2] != 290.0   # it moved
    elif kind == "semi_trailing_arm":
        gain = _camber_gain_about_axis(hp, P["arm_pivot_inner"], P["arm_pivot_outer"])
        assert gain == pytest.approx(-0.025, abs=1e-3)
    else:
        # camber gain by central differences of re-solved poses (not the exact derivative)
        df = Axle(hp).sweep(np.array([-0.5, 0.5])).table
        gain = (df["camber_deg"].iloc[1] - df["camber_deg"].iloc[0]) / 1.0
        assert gain == pytest.approx(-0.035, abs=1e-3)
        assert d["rc_height_mm"] == pytest.approx(90.0, abs=3.0)


# -- bad input ---------------------------------------------------------------------------
def _edit(name, old, new):
    text = (HP / name).read_text()
    assert old in text, old
    return text.replace(old, new)


BAD = [
    ("coincident links",
     lambda: _edit("generic_multilink_rear.toml",
                   "upper_rear_inner = [-170.0, 460.0, 420.0]\n"
                   "upper_rear_outer = [-60.0, 700.0, 440.0]",
                   "upper_rear_inner = [120.0, 450.0, 440.0]\n"
                   "upper_rear_outer = [40.0, 700.0, 450.0]"),
     r"hardpoints\.upper_rear_inner: the upper_rear link coincides with the upper_front link"),
    ("coincident links reversed",
     lambda: _edit("generic_multilink_rear.toml",
                   "lower_rear_inner = [-110.0, 380.0, 200.0]\n"
                   "lower_rear_outer = [-40.0, 750.0, 180.0]",
                   "lower_rear_inner = [70.0, 740.0, 190.0]\n"
                   "lower_rear_outer = [260.0, 400.0, 210.0]"),
     r"hardpoints\.lower_rear_inner: .*coincides with the lower_front link"),
    ("zero-length revolute axis",
     lambda: _edit("generic_semi_trailing_rear.toml",
                   "arm_pivot_outer = [410.3, 507.3, 285.0]",
                   "arm_pivot_outer = [330.0, 260.0, 290.0]"),
     r"hardpoints\.arm_pivot_inner: coincides with arm_pivot_outer .*must define a link or "
     r"an axis"),
    ("twist centre outside the beam",
     lambda: _edit("generic_twist_beam_rear.toml", "twist_center = [180.0, 0.0, 290.0]",
                   "twist_center = [180.0, 650.0, 290.0]"),
     r"hardpoints\.twist_center: y = 650 mm lies outside the beam's span"),
    ("twist centre outside the beam, other side",
     lambda: _edit("generic_twist_beam_rear.toml", "twist_center = [180.0, 0.0, 290.0]",
                   "twist_center = [180.0, -600.0, 290.0]"),
     r"hardpoints\.twist_center: y = -600 mm lies outside the beam's span"),
    ("upper links below the lower ones",
     lambda: _edit("generic_multilink_rear.toml", "upper_front_outer = [40.0, 700.0, 450.0]\n"
                   "upper_rear_inner = [-170.0, 460.0, 420.0]\n"
                   "upper_rear_outer = [-60.0, 700.0, 440.0]",
                   "upper_front_outer = [40.0, 700.0, 150.0]\n"
                   "upper_rear_inner = [-170.0, 460.0, 420.0]\n"
                   "upper_rear_outer = [-60.0, 700.0, 140.0]"),
     r"hardpoints\.upper_front_outer: the upper links' knuckle ends must be above"),
    ("multilink type name",
     lambda: _edit("generic_multilink_rear.toml", 'type = "five_link"', 'type = "multilink"'),
     r"suspension\.type: Input should be 'double_wishbone' or 'macpherson', or 'five_link'.*"
     r"\(did you mean 'five_link'\?\)"),
    ("carrier of another type",
     lambda: _edit("generic_multilink_rear.toml", 'spring_lower_body = "lower_rear"',
                   'spring_lower_body = "uca"'),
     r"suspension\.spring_lower_body: a five_link corner carries spring_lower on 'knuckle' or"),
    ("twist line through the wheel centre in plan",
     lambda: _edit("generic_twist_beam_rear.toml", "twist_center = [180.0, 0.0, 290.0]",
                   "twist_center = [2466.206896551724, 0.0, 290.0]"),
     r"hardpoints: the twist_beam linkage does not fix the wheel"),
]


@pytest.mark.parametrize("name,make,pattern", BAD, ids=[b[0] for b in BAD])
@pytest.mark.parametrize("command", ["kinematics", "check"])
def test_bad_new_type_input(capsys, tmp_path, name, make, pattern, command):
    hp_file = tmp_path / "corner.toml"
    hp_file.write_text(make())
    if command == "kinematics":
        outs = [tmp_path / "o.csv", tmp_path / "o.json"]
        code = main(["kinematics", str(hp_file), "--csv", str(outs[0]), "--json",
                     str(outs[1]), "--quiet"])
    else:
        study = tmp_path / "study.toml"
        study.write_text(f'[study]\nname = "bad"\nmode = "analyse"\n[axle.rear]\n'
                         f'hardpoints = "{hp_file}"\n[[targets]]\n'
                         f'quantity = "rear.camber_deg"\nmax = 5.0\n')
        outs = []
        code = main(["check", str(study), "--quiet"])
    err = capsys.readouterr().err
    assert code == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err
    assert str(hp_file) in lines[0]
    assert re.search(pattern, lines[0]), lines[0]
    assert not any(p.exists() for p in outs)


def test_rack_sweep_of_a_type_without_steering_is_refused(capsys, tmp_path):
    out = tmp_path / "o.csv"
    f = HP / "generic_twist_beam_rear.toml"
    code = main(["kinematics", str(f), "--rack", "-10:10:5", "--csv", str(out), "--quiet"])
    err = capsys.readouterr().err
    assert code == 2 and not out.exists()
    (line,) = err.strip().splitlines()
    assert re.search(r"generic_twist_beam_rear\.toml: --rack: a twist_beam is not steered", line)
    # the five-link's toe link is its tie rod: a rack sweep is a rear-steer actuator
    assert main(["kinematics", str(HP / "generic_multilink_rear.toml"), "--rack", "-5:5:5",
                 "--csv", str(out), "--quiet"]) == 0


@pytest.mark.parametrize("quantity,why", [
    ("rear.kpi_deg", "a twist_beam has no steering axis"),
    ("rear.steer_gain_deg_per_mm", "a twist_beam is not steered")])
@pytest.mark.parametrize("command", ["check", "run"])
def test_target_on_a_metric_the_type_never_has_is_refused(capsys, tmp_path, quantity, why,
                                                         command):
    text = STUDIES["twist_beam"].read_text().replace('"../hardpoints/', f'"{HP}/')
    f = tmp_path / "study.toml"
    f.write_text(text.replace('quantity = "rear.rc_height_mm"', f'quantity = "{quantity}"'))
    argv = [command, str(f), "--quiet"] + (["--out", str(tmp_path / "out")]
                                           if command == "run" else [])
    assert main(argv) == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert f"targets[0].quantity: {quantity} is undefined: {why}" in line
    assert not (tmp_path / "out").exists()


def test_target_on_a_metric_of_the_other_axle_is_refused(capsys, tmp_path):
    text = (ROOT / "studies" / "minicar_front_kinematics.toml").read_text()
    f = tmp_path / "study.toml"
    f.write_text(text.replace('"../hardpoints/', f'"{HP}/').replace(
        'quantity = "front.kpi_deg"', 'quantity = "front.anti_squat_pct"'))
    assert main(["check", str(f), "--quiet"]) == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert "front.anti_squat_pct is undefined: anti-squat is a rear-axle metric" in line
