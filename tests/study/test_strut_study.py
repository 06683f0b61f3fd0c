"""The strut side-load study end to end: seed 003's front strut, its side load minimised
by the spring axis over every load case and both turn directions; the verification
re-checked with an independent numpy balance on the written file; bad [strut] inputs
refused in one line."""

import json
import math
import re

import numpy as np
import pytest

from conftest import ROOT, study_refused, sub
from references import points_np, reference_balance
from suspopt.cli.main import main
from suspopt.dynamics.corner_loads import corner_forces
from suspopt.geometry import load_hardpoints
from suspopt.kinematics.solver import CornerSolver

STUDY = ROOT / "studies" / "sedan_macpherson_sideload.toml"
TEXT = STUDY.read_text().replace('"../hardpoints/', f'"{ROOT}/hardpoints/')
CASES = {"static": (0.0, 0.0, 1.0), "braking": (-0.8, 0.0, 1.0), "cornering": (0.0, 0.7, 1.0),
         "brake_in_turn": (-0.5, 0.5, 1.0), "bump": (0.0, 0.0, 2.0)}
# every case the way the left corner meets it: a turn's inner and outer wheel apart
PARTS = {"static": (0.0, 0.0, 1.0), "braking": (-0.8, 0.0, 1.0),
         "cornering.inner": (0.0, 0.7, 1.0), "cornering.outer": (0.0, -0.7, 1.0),
         "brake_in_turn.inner": (-0.5, 0.5, 1.0), "brake_in_turn.outer": (-0.5, -0.5, 1.0),
         "bump": (0.0, 0.0, 2.0)}


@pytest.fixture(scope="module")
def strut_optimum(example_run):
    """The example's exit code, results.json and optimised front corner."""
    code, doc, out = example_run(STUDY.name)
    return code, doc, load_hardpoints(out / doc["hardpoint_files"]["front"])


def side_loads(hp, z, cases=PARTS):
    """|F_D| per load case and direction (rows) and travel (columns): numpy balance,
    solver poses."""
    hp = hp.replace(vehicle=hp.vehicle.model_copy(update={"cg_height_mm": 550.0}))
    s = CornerSolver(hp)
    sol = s.solve(z)
    half_track = abs(points_np(hp, s, np.zeros(6))["contact_point"][1])
    out = np.zeros((len(cases), len(z)))
    for i, (ax, ay, n) in enumerate(cases.values()):
        Fc, Fw, _ = (np.array(v).ravel() for v in corner_forces(
            ax, ay, n, 1849.22, 0.55, 550.0, 2720.43, 2 * half_track, 0.70, 1.0, 49.5,
            1.0, True))
        for k in range(len(z)):
            ref = reference_balance(points_np(hp, s, sol.q[:, k]), Fc, Fw, 1.0)
            out[i, k] = np.linalg.norm(ref["rod_top"])
    return out


def test_side_load_study_meets_its_targets_and_the_balance_confirms(strut_optimum):
    code, doc, hp = strut_optimum
    assert code == 0
    assert doc["status"] == "optimal"
    assert all(t["pass"] and t["agrees"] is not False for t in doc["targets"]), doc["targets"]
    # the side load's verification is the bodies' equilibrium: independent, and agreeing
    assert all(t["agrees"] is True for t in doc["targets"]
               if t["quantity"].startswith("front.strut_side_load_N")), doc["targets"]
    t = {t["name"]: t for t in doc["targets"]}
    z = np.linspace(-30.0, 30.0, 61)                        # the verification's stations
    opt = side_loads(hp, z)
    # the largest over the cases, both turn directions and the travel
    assert t["front.strut_side_load_N"]["verified"] == pytest.approx(opt.max(), abs=0.02)
    assert t["front.strut_side_load_N"]["predicted"] == pytest.approx(opt.max(), abs=0.02)
    q = doc["quantities"]
    for i, c in enumerate(PARTS):
        assert q[f"front.strut_side_load_N.{c}"] == pytest.approx(opt[i, 30], abs=0.02)
        # rod guide 150 mm below the top mount, piston 120 mm below it, mu = 0.1
        assert q[f"front.strut_friction_N.{c}"] == pytest.approx(
            0.1 * opt[i, 30] * (2 * 150.0 + 120.0) / 120.0, rel=1e-6)
    for c in ("cornering", "brake_in_turn"):         # a case: the larger direction
        assert q[f"front.strut_side_load_N.{c}"] == max(
            q[f"front.strut_side_load_N.{c}.{d}"] for d in ("inner", "outer"))
    # the coaxial spring of the start: the largest side load falls by several hundred N
    src = load_hardpoints(ROOT / "hardpoints" / "sedan_macpherson_front.toml")
    P = src.points
    u = (P["strut_top"] - P["strut_lower"]) / np.linalg.norm(P["strut_top"] - P["strut_lower"])
    L = np.linalg.norm(P["spring_lower"] - P["spring_upper"])
    base = side_loads(src.replace({"spring_upper": P["strut_top"],
                                   "spring_lower": P["strut_top"] - L * u}), z)
    assert 300.0 < base.max() - opt.max() < 2000.0
    assert 300.0 < base[0, 30] - opt[0, 30]                 # static, design position


def test_written_spring_seats_are_the_optimised_inclination_and_offset(strut_optimum):
    code, doc, hp = strut_optimum
    var = {v["name"]: v["optimised"] for v in doc["variables"]}
    beta, e = var["axle.front.strut.spring_inclination_deg"], var["axle.front.strut.spring_offset_mm"]
    P = hp.points
    u = (P["strut_top"] - P["strut_lower"]) / np.linalg.norm(P["strut_top"] - P["strut_lower"])
    d = P["spring_lower"] - P["spring_upper"]
    assert np.linalg.norm(d) == pytest.approx(290.6996, abs=1e-3)    # Table 1's seat distance
    assert math.degrees(math.acos(-d @ u / np.linalg.norm(d))) == pytest.approx(abs(beta), abs=1e-4)
    assert np.linalg.norm(P["spring_upper"] - P["strut_top"]) == pytest.approx(abs(e), abs=1e-4)
    assert np.sign(P["spring_lower"][1] - P["strut_top"][1]) == np.sign(beta) or beta == 0
    # the coil (inner diameter 150 mm) clears the 50 mm damper tube at the lower seat
    r = P["spring_lower"] - P["strut_top"]
    assert np.linalg.norm(r - (r @ u) * u) <= 50.0 + 1e-5
    assert doc["quantities"]["front.spring_inclination_deg"] == pytest.approx(beta, abs=1e-9)


def test_the_strut_quantities_are_listed_per_case(capsys):
    assert main(["check", str(STUDY), "--quantities"]) == 0
    out = capsys.readouterr().out
    for c in PARTS:
        assert f"front.strut_side_load_N.{c}" in out and f"front.strut_friction_N.{c}" in out
    assert "front.strut_side_load_N.static.inner" not in out      # no turn, one direction
    assert "front.strut_friction_N" in out and "front.spring_clearance_mm" in out




BAD = [
    ("strut key typo", sub("guide_spacing_mm = 120.0", "guide_spacing = 120.0"),
     r"strut\.guide_spacing: unknown key \(did you mean 'guide_spacing_mm'\?\)"),
    ("coil inside the damper", sub("spring_inner_diameter_mm = 150.0",
                                   "spring_inner_diameter_mm = 45.0"),
     r"strut: spring_inner_diameter_mm 45 must exceed damper_body_diameter_mm 50"),
    ("offset alone", sub("spring_inclination_deg = 0.0", ""),
     r"strut: spring_offset_mm needs spring_inclination_deg"),
    ("guide below the strut", sub("guide_below_top_mm = 150.0", "guide_below_top_mm = 600.0"),
     r"strut\.guide_below_top_mm: 600 mm puts the rod guide below the strut's lower point"),
    ("strut on the rear", sub('axle = "front"', 'axle = "rear"'),
     r"strut\.axle: \[strut\] describes the rear axle's MacPherson strut, but the study has "
     r"no such axle"),
    ("equal on a largest", sub("minimise = 1.0", "equal = 500.0\ntolerance = 10.0"),
     r"targets\[0\]: front\.strut_side_load_N is the largest of several values: a target "
     r"can minimise it or give it a max"),
    ("unknown case", sub('quantity = "front.strut_side_load_N"',
                         'quantity = "front.strut_side_load_N.brakng"'),
     r"targets\[0\]\.quantity: front\.strut_side_load_N\.brakng needs "
     r"load_cases\.brakng\.ax_g, which the study does not give"),
    ("no load cases", lambda s: s[:s.index("[[load_cases]]")] + s[s.index("[[variables]]"):],
     r"targets\[0\]\.quantity: front\.strut_side_load_N needs load_cases\.\*\.ax_g"),
    ("no vehicle mass", lambda s: re.sub(r"\[load_states\.laden\]\n(.*\n){3}", "", s),
     r"front\.strut_side_load_N needs load_states\.design\.cg_height_mm, "
     r"load_states\.design\.mass_kg"),
    ("variable on a generated seat",
     lambda s: s + '\n[[variables]]\npath = "axle.front.hardpoints.spring_lower.y"\n'
                   'range = [-5.0, 5.0]\n',
     r"variables\[4\]: axle\.front\.hardpoints\.spring_lower\.y is generated from \[strut\]"),
    ("inclination out of range", sub("spring_inclination_deg = 0.0", "spring_inclination_deg = 60.0"),
     r"strut\.spring_inclination_deg: Input should be less than or equal to 45"),
    ("clearance maximised is fine but min target on a smallest with max",
     sub('quantity = "front.spring_clearance_mm"\nmin = 0.0',
         'quantity = "front.spring_clearance_mm"\nmax = 10.0'),
     r"front\.spring_clearance_mm is the smallest of several values: a target can "
     r"maximise it or give it a min"),
]


@pytest.mark.parametrize("name,edit,pattern", BAD, ids=[b[0] for b in BAD])
def test_bad_strut_input(capsys, tmp_path, name, edit, pattern):
    study_refused(capsys, tmp_path, edit(TEXT), pattern)


def test_strut_table_on_a_double_wishbone_axle_is_refused(capsys, tmp_path):
    text = (ROOT / "studies" / "minicar_front_kinematics.toml").read_text().replace(
        '"../hardpoints/', f'"{ROOT}/hardpoints/') + '\n[strut]\nguide_spacing_mm = 100.0\n'
    f = tmp_path / "study.toml"
    f.write_text(text)
    assert main(["check", str(f)]) == 2
    err = capsys.readouterr().err.strip()
    assert re.search(r"strut\.axle: \[strut\] describes the front axle's MacPherson strut, "
                     r"but it is a double_wishbone corner", err), err


def test_a_free_lower_seat_cancels_the_side_load(tmp_path):
    """The lower seat free in x and y, the static case alone: a spring line through the
    point where the other forces' resultant allows it leaves the rod no side load (six
    equations, four reactions and the spring's two directions), so the optimum's side
    load is zero; the numpy balance on the written file confirms it."""
    hp_file = ROOT / "hardpoints" / "sedan_macpherson_front.toml"
    f = tmp_path / "seat.toml"
    f.write_text(f'''[study]
name = "seat"
[vehicle]
wheelbase_mm = 2720.43
[load_states.laden]
mass_kg = 1849.22
front_fraction = 0.55
cg_height_mm = 550.0
[axle.front]
hardpoints = "{hp_file}"
unsprung_mass_kg = 49.5
[[load_cases]]
name = "static"
[[variables]]
path = "axle.front.hardpoints.spring_lower.x"
range = [-150.0, 150.0]
[[variables]]
path = "axle.front.hardpoints.spring_lower.y"
range = [-150.0, 150.0]
[[targets]]
quantity = "front.strut_side_load_N.static"
minimise = 1.0
''')
    assert main(["run", str(f), "--out", str(tmp_path / "out"), "--quiet"]) == 0
    doc = json.loads((tmp_path / "out" / "results.json").read_text())
    hp = load_hardpoints(tmp_path / "out" / doc["hardpoint_files"]["front"])
    assert abs(hp["spring_lower"][1] - 590.0) > 50.0           # it had to move
    assert side_loads(hp, np.array([0.0]))[0, 0] < 0.05          # numpy: |F_D| ~ 0
    # the NLP's smoothed magnitude sqrt(|F|^2 + eps^2) ~ eps; the bodies' exact |F| ~ 0
    assert doc["targets"][0]["predicted"] == pytest.approx(0.1, abs=0.01)
    assert doc["targets"][0]["verified"] < 0.05


def test_every_load_state_and_both_directions_in_the_nlp_and_the_verification(tmp_path):
    """Side loads at two load states (their masses, shares and CG heights) and both turn
    directions in one NLP: a name without @state is the largest over both states, a case
    with ay_g the larger of its inner and outer wheel (the right-hand turn for this left
    corner: its tyre then carries more). The NLP's values at its start (the baseline)
    and the verification's (the separate bodies) both equal the numpy balance."""
    hp_file = ROOT / "hardpoints" / "sedan_macpherson_front.toml"
    f = tmp_path / "states.toml"
    f.write_text(f'''[study]
name = "states"
mode = "analyse"
[vehicle]
wheelbase_mm = 2720.43
[load_states.laden]
mass_kg = 1849.22
front_fraction = 0.55
cg_height_mm = 550.0
[load_states.unladen]
mass_kg = 1600.0
front_fraction = 0.60
cg_height_mm = 520.0
[axle.front]
hardpoints = "{hp_file}"
unsprung_mass_kg = 49.5
[brakes]
front_share = 0.70
[[load_cases]]
name = "braking"
ax_g = -0.8
[[load_cases]]
name = "cornering"
ay_g = 0.7
[[targets]]
quantity = "front.strut_side_load_N@unladen"
over_travel_mm = [0.0, 20.0]
stations = 2
max = 1e5
[[targets]]
quantity = "front.strut_side_load_N.braking"
max = 1e5
[[targets]]
quantity = "front.strut_side_load_N.cornering.outer@laden"
max = 1e5
[[targets]]
quantity = "front.strut_side_load_N.cornering.inner@laden"
max = 1e5
[[targets]]
quantity = "front.strut_side_load_N"
max = 1e5
''')
    assert main(["run", str(f), "--out", str(tmp_path / "out"), "--quiet"]) == 0
    doc = json.loads((tmp_path / "out" / "results.json").read_text())
    t = {t["name"]: t for t in doc["targets"]}
    hp = load_hardpoints(hp_file)
    states = {"laden": (1849.22, 0.55, 550.0), "unladen": (1600.0, 0.60, 520.0)}
    both = [(-0.8, 0.0), (0.0, 0.7), (0.0, -0.7)]
    fz = {}

    def ref(state, zs, cases):
        mass, ff, cg = states[state]
        h = hp.replace(vehicle=hp.vehicle.model_copy(update={"cg_height_mm": cg}))
        s = CornerSolver(h)
        sol = s.solve(np.array(zs))
        half_track = abs(points_np(h, s, np.zeros(6))["contact_point"][1])
        out = []
        for ax, ay in cases:
            Fc, Fw, Fz = (np.array(v).ravel() for v in corner_forces(
                ax, ay, 1.0, mass, ff, cg, 2720.43, 2 * half_track, 0.70, 1.0, 49.5, 1.0,
                True))
            fz[state, ay] = float(Fz[0])
            out += [np.linalg.norm(reference_balance(points_np(h, s, sol.q[:, k]), Fc, Fw,
                                                      1.0)["rod_top"]) for k in range(len(zs))]
        return max(out)

    expect = {
        "front.strut_side_load_N@unladen": ref("unladen", [0.0, 20.0], both),
        "front.strut_side_load_N.braking": max(ref(s, [0.0], [(-0.8, 0.0)]) for s in states),
        "front.strut_side_load_N.cornering.outer@laden": ref("laden", [0.0], [(0.0, -0.7)]),
        "front.strut_side_load_N.cornering.inner@laden": ref("laden", [0.0], [(0.0, 0.7)]),
        "front.strut_side_load_N": max(ref(s, [0.0], both) for s in states)}
    assert fz["laden", -0.7] > fz["laden", 0.7]                 # outer: the loaded tyre
    for name, v in expect.items():
        assert t[name]["predicted"] == pytest.approx(v, abs=1e-4), name   # eps^2 / 2F
        assert t[name]["verified"] == pytest.approx(v, abs=1e-4), name
    # the unladen braking is not the laden one: the name without @ took the larger
    assert ref("unladen", [0.0], [(-0.8, 0.0)]) != pytest.approx(ref("laden", [0.0],
                                                                     [(-0.8, 0.0)]))


def test_the_verification_is_not_the_condensed_balance(tmp_path, monkeypatch):
    """The side load's verification solves the separate bodies: with the condensed
    balance and every station function made to fail, it still answers, and with the
    numpy balance's values (both turn directions, the largest over the travel)."""
    import suspopt.dynamics.strut as strut
    import suspopt.dynamics.strut_loads as strut_loads
    from suspopt.optimise.numeric import NumericContext, numeric_context
    from suspopt.optimise.quantities import resolve
    from suspopt.study.loader import load_study

    f = tmp_path / "study.toml"
    f.write_text(TEXT)
    problem = load_study(f).problem()
    vals = problem.values()
    hps = {a: am.hardpoints_at(vals, problem.states[0]) for a, am in problem.axles.items()}

    def refused(*a, **k):
        raise AssertionError("the verification called the condensed model")
    monkeypatch.setattr(strut, "strut_balance", refused)
    monkeypatch.setattr(strut_loads, "strut_balance", refused)
    monkeypatch.setattr(NumericContext, "station", refused)
    ctx = numeric_context(problem, vals, hps)
    z = np.array([-30.0, 0.0, 30.0])
    ref = side_loads(hps["front"], z)
    axles = tuple(problem.axles)
    got = resolve("front.strut_side_load_N", axles, problem.states).verify(ctx, z)
    assert np.allclose(got, ref.max(axis=0), rtol=1e-9)
    for i, c in enumerate(PARTS):
        v = resolve(f"front.strut_side_load_N.{c}", axles, problem.states).verify(ctx, z)
        assert np.allclose(v, ref[i], rtol=1e-9), c
