"""Study files the study refuses (one line naming the file, the key and the reason; exit
code 2; nothing written), through both `suspopt check` and `suspopt run`: malformed and
misspelt keys, hostile values a study once accepted, targets a suspension type or an axle
never has; next to them the legitimate values that must still pass, and target names that
must stay unique. Hardpoint files are refused in tests/geometry, the file reader's own
refusals (size, encoding, kind of file) in tests/test_input_files.py."""

import json
import re
from types import SimpleNamespace

import pytest

from conftest import HP, ROOT, append, study_refused, sub
from suspopt.cli.main import main
from suspopt.errors import InputError
from suspopt.study.limits import target_names

GOOD = (ROOT / "studies" / "minicar_front_kinematics.toml").read_text().replace(
    '"../hardpoints/', f'"{ROOT}/hardpoints/')




CASES = [
    ("malformed", sub("[study]", "[study"), r"malformed TOML"),
    ("unknown key", sub('mode = "optimise"', 'mode = "optimise"\ncolour = "red"'),
     r"study\.colour: unknown key \(allowed: name, description, mode\)"),
    ("unit typo", sub('hardpoints = "', 'spring_rate_N_per_m = 30.0\nhardpoints = "'),
     r"axle\.front\.spring_rate_N_per_m: unknown key \(did you mean 'spring_rate_N_per_mm'\?\)"),
    ("target key typo", sub("equal = -0.050", "equals = -0.050"),
     r"targets\[0\]\.equals: unknown key \(did you mean 'equal'\?\)"),
    ("min above max", sub("min = 40.0\nmax = 110.0", "min = 110.0\nmax = 40.0"),
     r"targets\[2\]: min 110 is above max 40"),
    ("variable lower above upper",
     append('[[variables]]\npath = "axle.front.hardpoints.uca_outer.z"\nlower = 5.0\n'
            'upper = -5.0'), r"variables\[9\]: lower 5 is above upper -5"),
    ("range without zero", sub("range = [-25.0, 25.0]", "range = [5.0, 25.0]"),
     r"variables\[0\]: range \[5\.0, 25\.0\] must contain 0"),
    ("text for a number", sub("range = [-25.0, 25.0]", 'range = ["-25", 25.0]'),
     r"variables\[0\]\.range\[0\]: '-25' is text, not a number"),
    ("unknown hardpoint", sub("hardpoints.uca_front.z", "hardpoints.uca_frnt.z"),
     r"variables\[2\]\.path: unknown input path 'axle\.front\.hardpoints\.uca_frnt\.z' "
     r"\(did you mean 'axle\.front\.hardpoints\.uca_front\.z'\?\)"),
    ("unknown quantity", sub("front.camber_gain_deg_per_mm", "front.camber_gian_deg_per_mm"),
     r"targets\[0\]\.quantity: unknown quantity 'front\.camber_gian_deg_per_mm' "
     r"\(did you mean 'front\.camber_gain_deg_per_mm'\?\)"),
    ("axle not in study", sub("front.kpi_deg", "rear.kpi_deg"),
     r"targets\[4\]\.quantity: 'rear\.kpi_deg' names the rear axle"),
    ("unknown load state", sub("front.kpi_deg", "front.kpi_deg@unladen"),
     r"targets\[4\]\.quantity: unknown load state 'unladen'"),
    ("equal without tolerance", sub("equal = 75.0\ntolerance = 3.0", "equal = 75.0"),
     r"targets\[1\]: an equal target needs a tolerance"),
    ("two goals", sub("max = 14.0", "max = 14.0\nminimise = 1.0"),
     r"targets\[4\]: give exactly one of .*\(got minimise, bounds\)"),
    ("missing hardpoint file", sub("minicar_front.toml", "minicar_frnt.toml"),
     r"axle\.front\.hardpoints: hardpoint file '.*minicar_frnt\.toml' not found"),
    ("unreachable over_travel", sub("over_travel_mm = [-40.0, 40.0]",
                                    "over_travel_mm = [-40.0, 400.0]"),
     r"targets\[3\]\.over_travel_mm: bump steer over travel: wheel travel \+\d+\.\d+ mm, "
     r"out of reach: .*reaches \+\d+\.\d+ mm at most"),
    ("over_travel in metres", sub("over_travel_mm = [-40.0, 40.0]",
                                  "over_travel_mm = [-0.04, 0.04]"),
     None),  # valid (tiny but legal): must not be refused
    ("over_travel reversed", sub("over_travel_mm = [-40.0, 40.0]",
                                 "over_travel_mm = [40.0, -40.0]"),
     r"targets\[3\]: over_travel_mm \[40\.0, -40\.0\] must run from low to high"),
    ("variable without value", append('[[variables]]\npath = "axle.front.unsprung_mass_kg"\n'
                                      'range = [-5.0, 5.0]'),
     r"variables\[9\]\.path: axle\.front\.unsprung_mass_kg has no value"),
    ("variable twice", append('[[variables]]\npath = "axle.front.hardpoints.lca_front.z"\n'
                              'range = [-5.0, 5.0]'),
     r"variables\[9\]\.path: axle\.front\.hardpoints\.lca_front\.z is already a variable"),
    ("tie to a variable", sub('tie = ["axle.front.hardpoints.uca_rear.y"]',
                              'tie = ["axle.front.hardpoints.lca_rear.z"]'),
     r"variables\[4\]\.tie: axle\.front\.hardpoints\.lca_rear\.z is tied twice"),
    ("road class", append('[ride]\nroad_class = "J"'),
     r"ride\.road_class: Input should be 'A', 'B'"),
    ("ride table typo", append('[rides]\nroad_class = "B"'),
     r"rides: unknown key \(did you mean 'ride'\?\)"),
    ("braking checked now", append("[braking]\nmu = 5.0"),
     r"braking\.mu: Input should be less than or equal to 2"),
    ("duplicate load case", append('[[load_cases]]\nname = "a"\n[[load_cases]]\nname = "a"'),
     r"load case names must be unique"),
    ("no axle", lambda s: re.sub(r"\[axle\.front\]\nhardpoints = .*\n", "", s),
     r"needs at least one \[axle\.front\] or \[axle\.rear\] \(or an \[adjuster\] with load_N\)"),
    ("wrong axle name", sub("[axle.front]", "[axle.middle]"),
     r"axle\.middle: Input should be 'front' or 'rear'"),
    ("implausible mass", append("[load_states.laden]\nmass_kg = 0.775\ncg_height_mm = 350.0"),
     r"load_states\.laden\.mass_kg: 0\.775 is not plausible for a vehicle mass"),
    ("packaging box misses the point",
     append('[[packaging]]\npoint = "axle.front.hardpoints.uca_outer"\n'
            'lower = [0.0, 0.0, 0.0]\nupper = [1.0, 1.0, 1.0]'),
     r"packaging\[0\]: axle\.front\.hardpoints\.uca_outer\.x = -2972\.7 is outside the box"),
    ("bad study name", sub('name = "minicar_front_kinematics"', 'name = "../escape"'),
     r"study\.name: String should match pattern"),
]


@pytest.mark.parametrize("name,edit,pattern", CASES, ids=[c[0] for c in CASES])
@pytest.mark.parametrize("command", ["check", "run"])
def test_bad_study_file(capsys, tmp_path, name, edit, pattern, command):
    study_refused(capsys, tmp_path, edit(GOOD), pattern, command)


def test_run_output_folder_checked_before_solving(capsys, tmp_path):
    f = tmp_path / "study.toml"
    f.write_text(GOOD)
    blocker = tmp_path / "out"
    blocker.write_text("not a folder")
    code = main(["run", str(f), "--out", str(blocker), "--quiet"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and "--out" in err[0] and "not a folder" in err[0]
    assert blocker.read_text() == "not a folder"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out", "study.toml"]


def test_run_rewrites_a_previous_result_whole(capsys, tmp_path):
    """A second run into the same folder replaces its files together; a file of the
    user's in that folder is left alone."""
    f = tmp_path / "study.toml"
    f.write_text(GOOD)
    out = tmp_path / "out"
    assert main(["run", str(f), "--out", str(out), "--quiet"]) == 0
    (out / "notes.txt").write_text("mine")
    first = (out / "results.json").read_text()
    f.write_text(GOOD.replace("equal = 75.0", "equal = 80.0"))
    assert main(["run", str(f), "--out", str(out), "--quiet"]) == 0
    second = (out / "results.json").read_text()
    assert first != second and '"goal": 80.0' in second
    assert (out / "notes.txt").read_text() == "mine"
    assert not [p for p in out.iterdir() if p.name.startswith(".")]


def test_a_target_undefined_at_the_design_is_refused(capsys, tmp_path, monkeypatch):
    """A target with no value at the study's own design (here a quantity that is NaN
    there) is refused before solving: IPOPT cannot start from NaN."""
    from suspopt.optimise import quantities as q

    nan = q.Quantity("undefined_here", "-", "NaN at every design",
                     lambda ctx, axle, state, z: float("nan"))
    monkeypatch.setitem(q.registry(), "undefined_here", nan)
    text = append('[[targets]]\nquantity = "undefined_here"\nmax = 1.0')(GOOD)
    study_refused(capsys, tmp_path, text,
                  r"targets\[8\]\.quantity: undefined_here is undefined at the study's design")


def test_a_wheel_rate_without_a_spring_rate_is_refused(capsys, tmp_path):
    text = append('[[targets]]\nquantity = "front.wheel_rate_N_per_mm"\nmin = 10.0')(GOOD)
    study_refused(capsys, tmp_path, text, r"targets\[8\]\.quantity: front\.wheel_rate_N_per_mm "
                  r"needs axle\.front\.spring_rate_N_per_mm")


# -- hostile values: refused, and their legitimate neighbours accepted ---------------------
LONG = "x" * 5000

# the minicar study's targets: [0] camber gain = -0.05 +- 0.002, [1] RC = 75 +- 3,
# [2] RC 40..110 over +-30 mm, [3] bump steer over +-40 mm, [4] KPI <= 14, [5] scrub,
# [6] trail, [7] anti-dive; variables[0] lca_front.z range [-25, 25]
REFUSED = [
    ("range of 1e308", sub("range = [-25.0, 25.0]", "range = [-1e308, 1e308]"),
     r"variables\[0\]\.range: axle\.front\.hardpoints\.lca_front\.z would reach -1e\+308 "
     r"mm, outside \[-100000, 100000\] \(a hardpoint lies within 100 m of the origin\)"),
    ("lower of -1e9 mm", sub("range = [-25.0, 25.0]", "lower = -1e9\nupper = 200.0"),
     r"variables\[0\]\.lower: .*would reach -1e\+09 mm"),
    # uca_front.y 281.6 mm moves up to 99996.6 mm, its tied uca_rear.y 288 to 100003
    ("tie driven outside", sub("range = [-15.0, 15.0]", "range = [-15.0, 99715.0]"),
     r"variables\[4\]\.tie: axle\.front\.hardpoints\.uca_rear\.y would reach 100003 mm"),
    ("spring rate variable beyond plausible",
     lambda s: sub('hardpoints = "', 'spring_rate_N_per_mm = 30.0\nhardpoints = "')(s) + (
         '[[variables]]\npath = "axle.front.spring_rate_N_per_mm"\nlower = 0.0\n'
            'upper = 50.0\n'), r"variables\[9\]\.lower: axle\.front\.spring_rate_N_per_mm "
     r"would reach 0 N/mm, outside \[1, 1000\] \(plausible for a coil-spring rate"),
    ("equal of 1e308", sub("equal = 75.0", "equal = 1e308"),
     r"targets\[1\]\.equal: 1e\+308 mm is not a plausible value of front\.rc_height_mm: "
     r"at most 1e\+07 mm"),
    ("max of -1e300", sub("max = 14.0", "max = -1e300"), r"targets\[4\]\.max: -1e\+300 deg"),
    ("margin of 1e200", sub("max = 14.0", "max = 14.0\nmargin = 1e200"),
     r"targets\[4\]\.margin: 1e\+200 deg is not a plausible value"),
    ("tolerance of 1e-300", sub("tolerance = 3.0", "tolerance = 1e-300"),
     r"targets\[1\]\.tolerance: 1e-300 mm is finer than the verification resolves: at "
     r"least 1e-05 mm"),
    ("tolerance of 1e308", sub("tolerance = 3.0", "tolerance = 1e308"),
     r"targets\[1\]\.tolerance: 1e\+308 mm is not a plausible value"),
    ("weight of 1e308", sub("max = 14.0", "minimise = 1e308"),
     r"targets\[4\]\.minimise: Input should be less than or equal to 1000000"),
    ("bare @", sub('quantity = "front.kpi_deg"', 'quantity = "front.kpi_deg@"'),
     r"targets\[4\]\.quantity: 'front\.kpi_deg@' ends in a bare '@': write "
     r"front\.kpi_deg@<load state>, or front\.kpi_deg for the design state"),
    ("verify spacing 1e-9", sub("max_iterations = 300", "verify_spacing_mm = 1e-9"),
     r"solver\.verify_spacing_mm: 1e-09 mm over the 60 mm of travel of targets\[2\] makes "
     r"6e\+10 verification stations, more than 10001: give a larger spacing"),
    ("station spacing 1e-9", sub("max_iterations = 300", "station_spacing_mm = 1e-9"),
     r"solver\.station_spacing_mm: 1e-09 mm over the 60 mm of travel of targets\[2\] "
     r"makes 6e\+10 NLP stations, more than 1001"),
    ("5000-character name", sub('name = "roll-centre migration"', f'name = "{LONG}"'),
     r"targets\[2\]\.name: is 5000 characters long: at most 200$"),
    ("name with a newline", sub('name = "roll-centre migration"', r'name = "roll\ncentre"'),
     r"targets\[2\]\.name: must be one line of printable text \(it holds '\\n'\)$"),
    ("name with an escape", sub('name = "roll-centre migration"', r'name = "red\u001b[31m"'),
     r"targets\[2\]\.name: must be one line of printable text \(it holds '\\x1b'\)$"),
    ("empty name", sub('name = "roll-centre migration"', 'name = " "'),
     r"targets\[2\]\.name: must not be empty"),
    ("5000-character quantity", sub('quantity = "front.kpi_deg"', f'quantity = "{LONG}"'),
     r"targets\[4\]\.quantity: is 5000 characters long"),
    ("variable path with a newline",
     sub('path = "axle.front.hardpoints.lca_front.z"', r'path = "axle.front\nx"'),
     r"variables\[0\]\.path: must be one line of printable text"),
    ("load state name with a newline",
     append('[load_states."a\\nb"]\nmass_kg = 775.0\ncg_height_mm = 350.0'),
     r"load state name 'a\\nb' must be 1 to 100 letters, digits, '_' or '-'$"),
    ("load state name with @",
     append('[load_states."x@y"]\nmass_kg = 775.0\ncg_height_mm = 350.0'),
     r"load state name 'x@y' must be"),
    ("5000-character load case", append(f'[[load_cases]]\nname = "{LONG}"'),
     r"load_cases\[0\]\.name: String should have at most 100 characters"),
    ("5000-character hardpoint file name",
     lambda s: re.sub(r'hardpoints = "[^"]*"', f'hardpoints = "{LONG}"', s, count=1),
     r"axle\.front\.hardpoints: hardpoint file '.*x{100}' cannot be read \(file name too "
     r"long\)"),
    # item 12: an explicit name that is the automatic #2 of a duplicate overwrote the
    # toe target in the name-keyed tables (3 of 4 targets listed, exit 0)
    ("name colliding with an automatic #2",
     lambda s: sub('name = "bump steer over travel"', 'name = "front.kpi_deg#2"')(s)
     + '\n[[targets]]\nquantity = "front.kpi_deg"\nmin = 5.0\n',
     r"targets\[3\]\.name: 'front\.kpi_deg#2' is the automatic name of targets\[4\] \(its "
     r"quantity, numbered #2, #3 \.\.\. when repeated\): give another name"),
    ("name that is another target's quantity",
     sub('name = "bump steer over travel"', 'name = "front.kpi_deg"'),
     r"targets\[3\]\.name: 'front\.kpi_deg' is the automatic name of targets\[4\]"),
    ("two targets of one name",
     sub('name = "bump steer over travel"', 'name = "roll-centre migration"'),
     r"targets\[3\]\.name: 'roll-centre migration' names targets\[2\] already: target "
     r"names must be unique"),
]

# what a chassis engineer could write next to them: must still be accepted
ACCEPTED = [
    ("hardpoint range of 200 mm", sub("range = [-25.0, 25.0]", "range = [-200.0, 200.0]")),
    ("fine tolerance", sub("tolerance = 3.0", "tolerance = 0.01")),
    ("fine spacings", sub("max_iterations = 300", "station_spacing_mm = 0.5\n"
                                                   "verify_spacing_mm = 0.05")),
    ("a 200-character name with symbols",
     sub('name = "roll-centre migration"', 'name = "' + "Wankpol-Höhe ±30 mm, °" * 9
         + 'x' * 2 + '"')),
    ("a name numbered like a quantity of its own",
     sub('name = "bump steer over travel"', 'name = "front.toe_deg#2"')),
    ("spring rate variable in range",
     lambda s: sub('hardpoints = "', 'spring_rate_N_per_mm = 30.0\nhardpoints = "')(s)
     + '\n[[variables]]\npath = "axle.front.spring_rate_N_per_mm"\nlower = 10.0\n'
     'upper = 60.0\n'),
]

@pytest.mark.parametrize("name,edit,pattern", REFUSED, ids=[c[0] for c in REFUSED])
def test_hostile_study_is_refused(capsys, tmp_path, name, edit, pattern):
    study_refused(capsys, tmp_path, edit(GOOD), pattern, "check")


@pytest.mark.parametrize("name,edit", ACCEPTED, ids=[c[0] for c in ACCEPTED])
def test_legitimate_neighbour_is_accepted(capsys, tmp_path, name, edit):
    study_refused(capsys, tmp_path, edit(GOOD), None, "check")


def test_curve_travel_beyond_500_mm_is_refused(capsys, tmp_path):
    """A curve's travel bounded as over_travel_mm is (its verification grid was built
    from it before the reach check: 2e300 mm of stations)."""
    (tmp_path / "toe.csv").write_text("travel_mm,toe_deg\n-1e300,0\n1e300,0\n")
    f = tmp_path / "study.toml"
    f.write_text(append('[[targets]]\nquantity = "front.toe_deg"\ncurve = "toe.csv"\n'
                        'tolerance = 0.05')(GOOD))
    code = main(["check", str(f), "--quiet"])
    lines = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(lines) == 1, lines
    assert re.search(r"toe\.csv: targets\[8\]\.curve: travel_mm reaches 1e\+300 mm: "
                     r"beyond ±500 mm of wheel travel$", lines[0]), lines[0]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["study.toml", "toe.csv"]


def test_error_lines_escape_what_the_user_wrote():
    """Every message stays one line, whatever text it echoes (a file name, a key)."""
    err = InputError("unknown quantity 'a\nb'\r\t\x1b[31m", file="st\nudy.toml", key="k\n")
    assert str(err) == r"st\nudy.toml: k\n: unknown quantity 'a\nb'\r\t\x1b[31m"
    assert str(InputError("Höhe ±3 °", file="é.toml")) == "é.toml: Höhe ±3 °"


def _t(quantity, name=None):
    return SimpleNamespace(quantity=quantity, name=name)


def test_target_names_number_repeats_and_skip_taken_names():
    names = target_names([_t("q"), _t("q"), _t("r", "mine"), _t("q"), _t("adjuster.a")],
                         ["adjuster.a", "adjuster.b", "adjuster.a"], file="s.toml")
    assert names == ["q", "q#2", "mine", "q#3", "adjuster.a", "adjuster.a#2", "adjuster.b",
                     "adjuster.a#3"]
    assert len(set(names)) == len(names)


def test_a_given_name_may_not_be_an_adjuster_limit_name():
    with pytest.raises(InputError, match=r"targets\[0\]\.name: 'adjuster\.lift_time_s' is "
                       r"the automatic name of the \[adjuster\.limits\] lift_time_s target"):
        target_names([_t("adjuster.peak_current_A", "adjuster.lift_time_s")],
                     ["adjuster.lift_time_s"], file="s.toml")


def test_repeated_targets_all_reported_and_the_failing_one_decides(capsys, tmp_path):
    """Four targets, two on one quantity: results.json lists all four under unique names
    and the run exits 1 for the toe band the baseline cannot meet (its bump steer over
    +-40 mm is far above 0.001 deg), naming it."""
    head = GOOD[:GOOD.index("[[targets]]")].replace('mode = "optimise"', 'mode = "analyse"')
    text = head + """
[[targets]]
quantity = "front.camber_gain_deg_per_mm"
max = 0.0
[[targets]]
name = "bump steer"
quantity = "front.toe_deg"
over_travel_mm = [-40.0, 40.0]
min = -0.001
max = 0.001
[[targets]]
quantity = "front.kpi_deg"
max = 14.0
[[targets]]
quantity = "front.kpi_deg"
min = 5.0
"""
    f = tmp_path / "study.toml"
    f.write_text(text)
    code = main(["run", str(f), "--out", str(tmp_path / "out"), "--quiet"])
    err = capsys.readouterr().err
    assert code == 1, err
    assert "verification does not confirm bump steer" in err
    targets = json.loads((tmp_path / "out" / "results.json").read_text())["targets"]
    names = [t["name"] for t in targets]
    assert names == ["front.camber_gain_deg_per_mm", "bump steer", "front.kpi_deg",
                     "front.kpi_deg#2"]
    passed = {t["name"]: t["pass"] for t in targets}
    assert passed["bump steer"] is False
    assert passed["front.kpi_deg"] and passed["front.kpi_deg#2"]


def test_choose_alternatives_are_bounded(capsys, tmp_path):
    """[[choose]] multiplies: two more keys of 100 values each made 100 000 alternatives,
    each validated (and solved by the run) one by one."""
    from conftest import ROOT

    text = (ROOT / "studies" / "height_adjuster.toml").read_text().replace(
        '"../', f'"{ROOT}/')
    for key, base in (("adjuster.lift_mm", 40.0), ("adjuster.supply_voltage_V", 10.0)):
        values = ", ".join(f"{base + 0.1 * i:g}" for i in range(100))
        text += f'\n[[choose]]\nkey = "{key}"\nvalues = [{values}]\n'
    study_refused(capsys, tmp_path, text, r"choose: the values make 100000 alternatives \(one "
                  r"solve each\), more than 1000$", "check")


# -- targets on what the suspension type or the axle never has ---------------------------
@pytest.mark.parametrize("quantity,why", [
    ("rear.kpi_deg", "a twist_beam has no steering axis"),
    ("rear.steer_gain_deg_per_mm", "a twist_beam is not steered")])
@pytest.mark.parametrize("command", ["check", "run"])
def test_target_on_a_metric_the_type_never_has_is_refused(capsys, tmp_path, quantity, why,
                                                         command):
    study = ROOT / "studies" / "twist_beam_rear_kinematics.toml"
    text = study.read_text().replace('"../hardpoints/', f'"{HP}/')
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
