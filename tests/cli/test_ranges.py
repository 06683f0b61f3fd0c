"""Every range flag reads A:B:STEP the same way: ``suspopt sweep --param PATH=A:B:STEP``
gives the stations ``suspopt kinematics --travel A:B:STEP`` does (a step, not a count),
and a bad range is one line naming the flag."""

import numpy as np
import pytest

from suspopt.cli.main import build_parser
from suspopt.cli.ranges import RANGE_HELP, parse_param, parse_range
from suspopt.errors import InputError
from suspopt.study.schema.sweep import Sweep
from suspopt.study.sweep.points import _points


@pytest.mark.parametrize("spec, stations", [
    ("250:270:5", [250, 255, 260, 265, 270]),
    ("0:1:0.3", [0.0, 0.3, 0.6, 0.9]),           # B off the grid: the last station below it
    ("1:2:1", [1, 2]),
    ("-40:40:20", [-40, -20, 0, 20, 40]),
])
def test_param_and_travel_give_the_same_stations(spec, stations):
    p = parse_param(f"axle.front.loaded_radius_mm={spec}")
    assert p.path == "axle.front.loaded_radius_mm"
    np.testing.assert_allclose(_points(Sweep(parameters=[p]), "s.toml")[:, 0], stations,
                               atol=1e-12)
    np.testing.assert_allclose(parse_range(spec, "travel_mm"), stations, atol=1e-12)


def test_single_values_and_lists():
    assert parse_param("x=5").values == [5.0]
    assert parse_param("x=5:5:1").values == [5.0]
    p = parse_param(" vehicle.wheelbase_mm =2500,2600,,2700")
    assert p.path == "vehicle.wheelbase_mm" and p.values == [2500.0, 2600.0, 2700.0]


@pytest.mark.parametrize("text, why", [
    ("=1,2", "write PATH=A:B:STEP"), ("x=", "write PATH=A:B:STEP"), ("x", "write"),
    ("x=1:2:0", "STEP must be positive"), ("x=3:2:1", "B must not be below A"),
    ("x=1:b:3", "expected A:B:STEP or a single number"), ("x=1:2", "expected A:B:STEP"),
    ("x=0:1e9:1e-3", "more than 1000000 stations"),
])
def test_bad_params_are_one_line(text, why):
    with pytest.raises(InputError) as e:
        parse_param(text)
    assert e.value.key == "param" and e.value.reason.startswith(f"--param {text!r}: ")
    assert why in e.value.reason


def test_every_range_flag_says_it_in_help():
    helps = {}
    parser = build_parser()
    for action in parser._subparsers._group_actions[0].choices.items():
        name, sub = action
        helps[name] = sub.format_help()
    assert "PATH=A:B:STEP" in helps["sweep"] and "steps of STEP" in " ".join(
        helps["sweep"].split())
    for cmd in ("kinematics", "kc"):
        text = " ".join(helps[cmd].split())
        assert "--travel A:B:STEP" in text and " ".join(RANGE_HELP.split()) in text
