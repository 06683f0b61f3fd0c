"""Bad study files: one line naming the file, the key and the reason; exit code 2;
nothing written. Run through both `suspopt check` and `suspopt run`."""

import re

import pytest

from conftest import ROOT, append, refused, sub
from suspopt.cli.main import main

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
    refused(capsys, tmp_path, edit(GOOD), pattern, command)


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
    refused(capsys, tmp_path, text,
            r"targets\[8\]\.quantity: undefined_here is undefined at the study's design")


def test_a_wheel_rate_without_a_spring_rate_is_refused(capsys, tmp_path):
    text = append('[[targets]]\nquantity = "front.wheel_rate_N_per_mm"\nmin = 10.0')(GOOD)
    refused(capsys, tmp_path, text, r"targets\[8\]\.quantity: front\.wheel_rate_N_per_mm "
            r"needs axle\.front\.spring_rate_N_per_mm")
