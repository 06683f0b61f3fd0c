"""Command-line ranges at their edges, and the plausibility warnings on suspicious results."""

import math

import numpy as np
import pytest

from conftest import HP, all_hardpoint_files, run_kinematics
from suspopt.cli.main import MAX_POSITIONS, _join_negative_ranges, parse_range
from suspopt.errors import InputError
from suspopt.geometry import load_hardpoints, save_hardpoints
from suspopt.kinematics.plausibility import RANGES, design_warnings, suspicious
from suspopt.kinematics.solver import CornerSolver


@pytest.mark.parametrize("arg,pattern", [
    ("--travel=", r"--travel: expected A:B:STEP or a single number, got nothing$"),
    ("--rack= ", r"--rack: expected A:B:STEP or a single number, got nothing$"),
    ("--travel=-1e308:1e308:1", r"--travel: -1e\+308:1e\+308:1 has more than 1000000 stations$"),
    ("--travel=0:1e12:0.001", r"--travel: 0:1e\+12:0\.001 has more than 1000000 stations$"),
    ("--roll=0:1:1e-300", r"--roll: STEP 1e-300 is finer than 1e-06$"),
    ("--travel=nan", r"--travel: values must be finite, got 'nan'$"),
    ("--rack=-inf:0:1", r"--rack: values must be finite, got '-inf:0:1'$"),
    ("--travel=1e400", r"--travel: values must be finite, got '1e400'$"),
    ("--travel=0:1:2:3", r"--travel: expected A:B:STEP, got '0:1:2:3'$"),
    ("--travel=0:10:-1", r"--travel: STEP must be positive, got -1$"),
])
def test_hostile_ranges(capsys, tmp_path, arg, pattern):
    import re
    code, err, wrote = run_kinematics(capsys, tmp_path, HP / "minicar_front.toml", arg,
                                      outputs=("csv",))
    lines = err.strip().splitlines()
    assert code == 2 and len(lines) == 1 and not wrote, err
    assert "Traceback" not in err and re.search(pattern, lines[0]), lines[0]


def test_range_grid():
    # B is included when on the grid, and decimal steps give decimal stations
    assert parse_range("0:0.3:0.1", "k").tolist() == [0.0, 0.1, 0.2, 0.3]
    assert parse_range("-1:1:0.3", "k").tolist() == [-1.0, -0.7, -0.4, -0.1, 0.2, 0.5, 0.8]
    assert parse_range("5:5:1", "k").tolist() == [5.0]
    assert parse_range(" -2.5 ", "k").tolist() == [-2.5]
    assert parse_range("0:0.5:1e-6", "k").size == 500_001


def test_range_position_limit_is_exact():
    assert parse_range(f"0:{MAX_POSITIONS - 1}:1", "k").size == MAX_POSITIONS
    with pytest.raises(InputError, match="more than"):
        parse_range(f"0:{MAX_POSITIONS}:1", "k")
    with pytest.raises(InputError) as info:
        parse_range("1:0:1", "travel_mm")
    assert info.value.key == "travel_mm" and "B must not be below A, got 1:0" in str(info.value)


@pytest.mark.parametrize("argv,joined", [
    (["--travel", "-50:50:5"], ["--travel=-50:50:5"]),
    (["--rack", "-.5", "x"], ["--rack=-.5", "x"]),
    (["--roll", "-1.5"], ["--roll=-1.5"]),
    (["--travel", "-x"], ["--travel", "-x"]),            # an option, not a number
    (["--csv", "-1.csv"], ["--csv", "-1.csv"]),          # not a range option
    (["--travel", "5", "--rack", "-2"], ["--travel", "5", "--rack=-2"]),
    (["--travel"], ["--travel"]),
    (["a", "--roll", "-", "b"], ["a", "--roll", "-", "b"]),
])
def test_negative_ranges_are_joined(argv, joined):
    assert _join_negative_ranges(argv) == joined


# -- plausibility warnings -----------------------------------------------------------------

def test_every_rule_warns_just_outside_and_not_on_its_bounds():
    for name, (lo, hi, _) in RANGES.items():
        for v in (lo, hi if math.isfinite(hi) else 1e6):
            assert suspicious({name: v}) == [], name
        for v in (lo - 1e-6 * max(1, abs(lo)),) + ((hi + 1e-6 * max(1, abs(hi)),)
                                                    if math.isfinite(hi) else ()):
            (line,) = suspicious({name: v})
            assert line.startswith(f"{name} = ") and f"{lo:g}" in line, line


def test_motion_ratio_26_and_negative_wheel_rate_warn():
    lines = suspicious({"spring_mr": 26.0, "wheel_rate_N_per_mm": -1e8, "camber_deg": 0.5,
                        "rc_height_mm": 40.0}, wheel_center_height_mm=300.0)
    assert lines == [
        "spring_mr = 26 at the design position is outside the plausible 0.2 to 1.5: "
        "is the spring seat on the right part, away from its pivot axis?",
        "wheel_rate_N_per_mm = -1e+08 at the design position is outside the plausible "
        "0 to 1000: check the spring rate, free length and seats"]


def test_roll_centre_above_the_wheel_centre_or_far_below_ground_warns():
    assert suspicious({"rc_height_mm": 299.0}, 300.0) == []
    (line,) = suspicious({"rc_height_mm": 301.0}, 300.0)
    assert "rc_height_mm = 301" in line and "-150 to 300 (the wheel-centre height)" in line
    (line,) = suspicious({"rc_height_mm": -151.0}, 300.0)
    assert "rc_height_mm = -151" in line
    assert suspicious({"rc_height_mm": float("nan"), "fvsa_mm": float("inf")}) == []


@pytest.mark.parametrize("path", all_hardpoint_files(), ids=lambda p: p.name)
def test_shipped_geometries_raise_no_warning(path):
    s = CornerSolver(load_hardpoints(path))
    assert design_warnings(s.hp, s.design()) == []


def test_a_pivot_axis_through_the_ball_joint_warns_and_still_succeeds(capsys, tmp_path):
    # the lower arm's pivot axis 5 mm from its ball joint: the arm turns ~1/5 rad per mm
    # of travel and the spring seat on it moves ~20x the wheel (the spring lengthens)
    hp = load_hardpoints(HP / "generic_double_wishbone_front.toml")
    bad = hp.replace({"lca_front": np.array([220.0, 740.0, 150.0]),
                      "lca_rear": np.array([-200.0, 740.0, 150.0])})
    f = tmp_path / "bad.toml"
    save_hardpoints(bad, f)
    code, err, wrote = run_kinematics(capsys, tmp_path, f, "--travel", "0", outputs=("csv",))
    assert code == 0 and wrote
    lines = err.strip().splitlines()
    assert [ln.split(" = ")[0] for ln in lines] == [
        "suspopt: warning: spring_mr", "suspopt: warning: damper_mr",
        "suspopt: warning: wheel_rate_N_per_mm"]
    d = CornerSolver(bad).design()
    assert d["spring_mr"] < -20 and f"spring_mr = {d['spring_mr']:.4g} " in lines[0]


# -- unreachable positions: the message names what was asked, for which corner -----------

def _failure(hp, *args):
    from suspopt.errors import KinematicsError
    from suspopt.kinematics.axle import Axle
    with pytest.raises(KinematicsError) as info:
        Axle(hp).sweep(*args)
    return info.value


def _reach(message):
    return float(message.split("reaches ")[1].split(" mm")[0])


@pytest.mark.parametrize("side", ["left", "right"])
def test_rack_out_of_reach_of_the_opposite_corner(minicar, side):
    hp = minicar if side == "left" else minicar.mirrored()
    other = "right" if side == "left" else "left"
    sign = 1.0 if side == "left" else -1.0
    err = _failure(hp, 0.0, sign * np.arange(0.0, 151.0, 10.0))
    assert err.key == "rack_mm" and err.station is None
    assert err.reason == (f"the {other} corner (mirror image): rack travel {sign * 70:+.2f} mm, "
                          "out of reach: the linkage cannot close; the geometry reaches "
                          f"{sign * 62.70:+.2f} mm at most in that direction")
    # the claim holds: the opposite corner (this one's mirror at -rack) reaches the
    # named rack travel and not 0.5 mm beyond; this corner itself reaches all of them
    mirror = CornerSolver(hp.mirrored())
    mirror.solve(0.0, _reach(err.reason))
    with pytest.raises(Exception):
        mirror.solve(0.0, _reach(err.reason) + sign * 0.5)
    CornerSolver(hp).solve(0.0, sign * 150.0)


def test_travel_out_of_reach_names_the_rack_value(minicar):
    err = _failure(minicar, np.arange(0.0, 301.0, 50.0), np.array([-30.0, 0.0, 30.0]))
    assert err.key == "travel_mm" and err.station == 300.0
    assert err.reason.startswith("wheel travel +300.00 mm at rack -30.00 mm, out of reach: "
                                 "the upper arm would pass its dead point (assembly-branch "
                                 "change); the geometry reaches +")
    s = CornerSolver(minicar)
    s.solve(_reach(err.reason), -30.0)
    with pytest.raises(Exception):
        s.solve(_reach(err.reason) + 0.5, -30.0)
    # without rack travel the rack is not mentioned
    assert "rack" not in _failure(minicar, np.array([0.0, 300.0])).reason


def test_rolled_travel_out_of_reach_of_the_opposite_corner(minicar):
    # +3 deg of roll lifts the left side: the right corner (the mirror) bumps by 650 tan 3
    err = _failure(minicar, 240.0, 0.0, 3.0)
    need = 240.0 + 650.0 * math.tan(math.radians(3.0))
    assert err.key == "travel_mm/roll_deg" and err.station == pytest.approx(need, abs=1e-9)
    assert err.reason.startswith(f"the right corner (mirror image): travel +240.00 mm at roll "
                                 f"+3.00 deg needs wheel travel {need:+.2f} mm, out of reach")
    # the left corner alone reaches its own (drooped) travel
    CornerSolver(minicar).solve(240.0, 0.0, 3.0)


def test_rolled_failure_names_the_failing_station(minicar):
    # several roll angles: the message names the one that fails, not the first
    err = _failure(minicar, 240.0, 0.0, np.array([0.0, 1.0, 3.0]))
    assert "travel +240.00 mm at roll +3.00 deg needs wheel travel" in err.reason


@pytest.mark.parametrize("spec,pattern", [("10:0:5", "B must not be below A"),
                                          ("0:10:0", "STEP must be positive"),
                                          ("a:b:c", "expected A:B:STEP"),
                                          ("0:10", "expected A:B:STEP"),
                                          ("0:inf:1", "finite")])
def test_bad_range(capsys, tmp_path, spec, pattern):
    code, err, written = run_kinematics(capsys, tmp_path, HP / "minicar_front.toml",
                                        "--travel", spec)
    assert code == 2 and written == [] and "--travel: " in err and pattern in err


def test_roll_beyond_45_deg(capsys, tmp_path):
    code, err, written = run_kinematics(capsys, tmp_path, HP / "minicar_front.toml",
                                        "--roll", "0:50:10")
    assert code == 2 and written == [] and "--roll: roll angles must be within" in err


def test_too_many_positions(capsys, tmp_path):
    code, err, written = run_kinematics(capsys, tmp_path, HP / "minicar_front.toml", "--travel",
                             "0:999:0.5", "--rack", "0:999:0.5")
    assert code == 2 and written == [] and "more than 1000000" in err
