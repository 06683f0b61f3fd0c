"""Bad input: one line naming file, key and reason; exit code 2; nothing written."""

import re

import pytest

from conftest import DATA, HP
from suspopt.cli.main import main

GOOD = (HP / "minicar_front.toml").read_text()


def run(capsys, tmp_path, *argv):
    outs = {k: tmp_path / f"out.{k}" for k in ("csv", "json", "png")}
    code = main(["kinematics", *map(str, argv), "--csv", str(outs["csv"]), "--json",
                 str(outs["json"]), "--plot", str(outs["png"]), "--quiet"])
    err = capsys.readouterr().err
    written = [p.name for p in outs.values() if p.exists()]
    leftovers = [p.name for p in tmp_path.iterdir() if p.name.startswith(".out")]
    return code, err, written + leftovers


def variant(tmp_path, text, name="case.toml"):
    f = tmp_path / name
    f.write_text(text)
    return f


CASES = [
    ("malformed", lambda s: s.replace("[wheel]", "[wheel"), r"malformed TOML"),
    ("unknown key", lambda s: s.replace('side = "left"', 'side = "left"\ncolour = "red"'),
     r"suspension\.colour: unknown key"),
    ("unknown table", lambda s: s + "\n[tyres]\nx = 1\n", r"tyres: unknown table"),
    ("missing point", lambda s: re.sub(r"^uca_rear = .*$", "", s, flags=re.M),
     r"hardpoints: missing point\(s\) .*uca_rear"),
    ("point name typo", lambda s: s.replace("uca_rear = ", "uca_raer = "),
     r"missing point\(s\) .*uca_rear \(a typo\? 'uca_raer' for 'uca_rear'\?\)"),
    ("nan", lambda s: s.replace("[2843.9, -231.5, -197.1]", "[2843.9, nan, -197.1]"),
     r"hardpoints\.lca_front: coordinate nan is not finite"),
    ("unknown frame", lambda s: s.replace('frame = "adams"', 'frame = "sae"'),
     r"suspension\.frame: Input should be 'iso8855' or 'adams'"),
    ("coincident", lambda s: s.replace("[3113.9, -231.5, -195.4]", "[2843.9, -231.5, -197.1]"),
     r"hardpoints\.lca_front: coincides with lca_rear"),
    ("two coordinates", lambda s: s.replace("[2843.9, -231.5, -197.1]", "[2843.9, -231.5]"),
     r"hardpoints\.lca_front: a point must be a list \[x, y, z\]"),
    ("unit typo", lambda s: s.replace("loaded_radius_mm", "loaded_radius_m"),
     r"wheel\.loaded_radius_m: unknown key"),
    ("radius in metres", lambda s: s.replace("343.0", "0.343"),
     r"wheel\.loaded_radius_mm: 0\.343 is not plausible for a loaded tyre radius .*in metres\?"),
    ("points in metres", lambda s: re.sub(r"\[([-\d.]+), ([-\d.]+), ([-\d.]+)\]",
                                          lambda m: "[" + ", ".join(str(float(v) / 1000)
                                                                    for v in m.groups()) + "]", s),
     r"hardpoints: the points span only 0\.\d+ mm: suspopt reads millimetres"),
    ("negative radius", lambda s: s.replace("343.0", "-343.0"),
     r"wheel\.loaded_radius_mm: Input should be greater than 0"),
    ("wrong side", lambda s: s.replace('side = "left"', 'side = "right"'),
     r"hardpoints\.spindle: spindle must be inboard"),
    ("upside down", lambda s: s.replace("[2972.7, -543.2, 88.7]", "[2972.7, -543.2, -188.7]"),
     r"hardpoints\.uca_outer: must be above lca_outer"),
    ("wrong type", lambda s: s.replace('type = "double_wishbone"', 'type = "multilink"'),
     r"suspension\.type: Input should be 'double_wishbone' or 'macpherson'"),
    ("text coordinate", lambda s: s.replace("[2843.9, -231.5, -197.1]", '["2843.9", -231.5, -197.1]'),
     r"hardpoints\.lca_front: coordinate '2843.9' is not a number"),
    ("damper half given", lambda s: s + "damper_upper = [2972.1, -380.5, 93.49]\n",
     r"hardpoints: give both damper_upper and damper_lower"),
]


@pytest.mark.parametrize("name,edit,pattern", CASES, ids=[c[0] for c in CASES])
def test_bad_hardpoint_file(capsys, tmp_path, name, edit, pattern):
    f = variant(tmp_path, edit(GOOD))
    code, err, written = run(capsys, tmp_path, f)
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert str(f) in lines[0]
    assert re.search(pattern, lines[0]), lines[0]
    assert "Traceback" not in err
    assert written == []


def test_inconsistent_seed001_rear_table(capsys, tmp_path):
    code, err, written = run(capsys, tmp_path, DATA / "minicar_rear_as_printed.toml")
    assert code == 2 and written == []
    assert "minicar_rear_as_printed.toml" in err
    assert re.search(r"knuckle point is 2\d\d\d mm from wheel_center.*upright", err)


def test_failed_run_leaves_earlier_results_alone(capsys, tmp_path):
    old = tmp_path / "out.csv"
    old.write_text("earlier results\n")
    code = main(["kinematics", str(HP / "minicar_front.toml"), "--travel", "0:400:50",
                 "--csv", str(old), "--quiet"])
    assert code == 2 and old.read_text() == "earlier results\n"
    assert [p.name for p in tmp_path.iterdir()] == ["out.csv"]


def test_unreachable_roll_names_travel_and_roll(capsys, tmp_path):
    code, err, written = run(capsys, tmp_path, HP / "minicar_front.toml", "--roll", "0:40:10")
    assert code == 2 and written == []
    assert re.search(r"--travel/--roll: travel \+0\.00 mm at roll \+\d+\.00 deg needs wheel "
                     r"travel -\d+\.\d+ mm, out of reach", err), err


def test_missing_file(capsys, tmp_path):
    code, err, written = run(capsys, tmp_path, tmp_path / "nope.toml")
    assert code == 2 and "nope.toml: file not found" in err and written == []


def test_unreachable_travel(capsys, tmp_path):
    code, err, written = run(capsys, tmp_path, HP / "minicar_front.toml", "--travel", "0:400:50")
    assert code == 2 and written == []
    assert len(err.strip().splitlines()) == 1
    assert re.search(r"--travel: wheel travel \+\d+\.\d+ mm, out of reach", err)
    assert "minicar_front.toml" in err


def test_unreachable_rack(capsys, tmp_path):
    code, err, written = run(capsys, tmp_path, HP / "minicar_front.toml", "--rack", "0:200:20")
    assert code == 2 and written == []
    assert re.search(r"--rack: rack travel \+\d+\.\d+ mm, out of reach", err)


@pytest.mark.parametrize("spec,pattern", [("10:0:5", "B must not be below A"),
                                          ("0:10:0", "STEP must be positive"),
                                          ("a:b:c", "expected A:B:STEP"),
                                          ("0:10", "expected A:B:STEP"),
                                          ("0:inf:1", "finite")])
def test_bad_range(capsys, tmp_path, spec, pattern):
    code, err, written = run(capsys, tmp_path, HP / "minicar_front.toml", "--travel", spec)
    assert code == 2 and written == [] and "--travel: " in err and pattern in err


def test_roll_beyond_45_deg(capsys, tmp_path):
    code, err, written = run(capsys, tmp_path, HP / "minicar_front.toml", "--roll", "0:50:10")
    assert code == 2 and written == [] and "--roll: roll angles must be within" in err


def test_too_many_positions(capsys, tmp_path):
    code, err, written = run(capsys, tmp_path, HP / "minicar_front.toml", "--travel",
                             "0:999:0.5", "--rack", "0:999:0.5")
    assert code == 2 and written == [] and "more than 1000000" in err


def test_output_folder_must_exist(capsys, tmp_path):
    code = main(["kinematics", str(HP / "minicar_front.toml"), "--csv",
                 str(tmp_path / "no" / "such" / "dir.csv"), "--quiet"])
    err = capsys.readouterr().err
    assert code == 2 and "--csv: output folder" in err


def test_good_file_writes_everything(capsys, tmp_path):
    code, err, written = run(capsys, tmp_path, HP / "minicar_front.toml", "--travel=-50:60:10")
    assert code == 0 and err == ""
    assert sorted(written) == ["out.csv", "out.json", "out.png"]
