"""Hardpoint files the geometry refuses: one line naming the file, the key and the reason;
exit code 2; nothing written. Read through `suspopt kinematics` (and, for the types beyond
the double wishbone and the MacPherson, `suspopt check` of a study that names the file).
The reader's own refusals (kind of file, size, encoding) are in tests/test_input_files.py."""

import re

import pytest

from conftest import DATA, HP, kinematics_argv, old_corner_text, refused, run_kinematics

GOOD = (HP / "minicar_front.toml").read_text()
OLD = old_corner_text("minicar_front.toml")    # an older file, with its [vehicle] table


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
    code, err, written = run_kinematics(capsys, tmp_path, f)
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert str(f) in lines[0]
    assert re.search(pattern, lines[0]), lines[0]
    assert "Traceback" not in err
    assert written == []


def test_inconsistent_seed001_rear_table(capsys, tmp_path):
    code, err, written = run_kinematics(capsys, tmp_path, DATA / "minicar_rear_as_printed.toml")
    assert code == 2 and written == []
    assert "minicar_rear_as_printed.toml" in err
    assert re.search(r"knuckle point is 2\d\d\d mm from wheel_center.*upright", err)


def test_missing_file(capsys, tmp_path):
    code, err, written = run_kinematics(capsys, tmp_path, tmp_path / "nope.toml")
    assert code == 2 and "nope.toml: file not found" in err and written == []


# -- hostile values -------------------------------------------------------------------------
EDITS = [
    ("nested too deeply", lambda s: s.replace('side = "left"', 'side = "left"\nnotes = '
                                              + "[" * 5000 + "]" * 5000),
     r"malformed TOML: arrays or tables nested too deeply"),
    ("integer beyond any float", lambda s: s.replace("343.0", "1" + "0" * 400),
     r"wheel\.loaded_radius_mm: a 401-digit integer is not a plausible value"),
    ("integer beyond Python's conversion", lambda s: s.replace("343.0", "1" * 5000),
     r"malformed TOML: Exceeds the limit \(4300 digits\)"),
    ("huge integer coordinate", lambda s: s.replace("[2843.9, -231.5, -197.1]",
                                                    "[2843, -231, " + "9" * 40 + "]"),
     r"hardpoints\.lca_front: coordinate 1e\+40 is not plausible: a hardpoint lies within "
     r"100 m of the origin"),
    ("huge integer coordinate in list", lambda s: s.replace("[2843.9, -231.5, -197.1]",
                                                            "[2843, -231, " + "9" * 320 + "]"),
     r"hardpoints\.lca_front\[2\]: a 320-digit integer is not a plausible value"),
    ("coordinate 1e300", lambda s: s.replace("[2843.9, -231.5, -197.1]", "[2843.9, -231.5, 1e300]"),
     r"hardpoints\.lca_front: coordinate 1e\+300 is not plausible"),
    ("radius 1e400 (inf)", lambda s: s.replace("343.0", "1e400"),
     r"wheel\.loaded_radius_mm: must be a finite number"),
    ("radius 1e308", lambda s: s.replace("343.0", "1e308"),
     r"wheel\.loaded_radius_mm: 1e\+308 is not plausible for a loaded tyre radius"),
    ("spring rate 1e308", lambda s: s + "\n[spring]\nrate_N_per_mm = 1e308\n",
     r"spring\.rate_N_per_mm: 1e\+308 is not plausible for a coil-spring rate"),
    ("tyre rate as text", lambda s: s.replace("200.0", '"200"'),
     r"wheel\.tyre_rate_N_per_mm: '200' is text, not a number"),
    ("radius 1000 mm", lambda s: s.replace("343.0", "1000.0"),
     r"wheel\.loaded_radius_mm: 1000 is not plausible for a loaded tyre radius \(mm\): "
     r"expected 100 to 800"),
    ("radius as text", lambda s: s.replace("343.0", '"343.0"'),
     r"wheel\.loaded_radius_mm: '343\.0' is text, not a number"),
    ("radius as boolean", lambda s: s.replace("343.0", "true"),
     r"wheel\.loaded_radius_mm: true is not a number"),
    ("radius as list", lambda s: s.replace("343.0", "[343.0]"),
     r"wheel\.loaded_radius_mm: expected a number, got a list"),
    ("wheelbase 1e308", lambda s: s.replace("wheelbase_mm = 2350.0", "wheelbase_mm = 1e308"),
     r"vehicle\.wheelbase_mm: 1e\+308 is not plausible for a wheelbase"),
    ("spring rate inf", lambda s: s + "\n[spring]\nrate_N_per_mm = inf\n",
     r"spring\.rate_N_per_mm: must be a finite number"),
    ("spring rate nan", lambda s: s + "\n[spring]\nrate_N_per_mm = nan\n",
     r"spring\.rate_N_per_mm: must be a finite number"),
    ("spring rate in N/m", lambda s: s + "\n[spring]\nrate_N_per_mm = 32900.0\n",
     r"spring\.rate_N_per_mm: 32900 is not plausible for a coil-spring rate .*in N/m\?"),
    ("c-factor 1e308", lambda s: s.replace("= 53.0", "= 1e308"),
     r"vehicle\.c_factor_mm_per_rev: 1e\+308 is not plausible"),
    ("cg height in metres", lambda s: s.replace("= 350.0", "= 0.35"),
     r"vehicle\.cg_height_mm: 0\.35 is not plausible .*in metres\?"),
]


@pytest.mark.parametrize("name,edit,pattern", EDITS, ids=[e[0] for e in EDITS])
def test_hostile_values(capsys, tmp_path, name, edit, pattern):
    f = tmp_path / "case.toml"
    f.write_text(edit(OLD))
    refused(capsys, tmp_path, kinematics_argv(f, tmp_path),
            pattern, named=f)


# -- the suspension types beyond the double wishbone and the MacPherson ---------------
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
        argv = kinematics_argv(hp_file, tmp_path, outputs=("csv", "json"))
    else:
        study = tmp_path / "study.toml"
        study.write_text(f'[study]\nname = "bad"\nmode = "analyse"\n[axle.rear]\n'
                         f'hardpoints = "{hp_file}"\n[[targets]]\n'
                         f'quantity = "rear.camber_deg"\nmax = 5.0\n')
        argv = ["check", study, "--quiet"]
    refused(capsys, tmp_path, argv, pattern, named=hp_file)