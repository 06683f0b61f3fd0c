"""The height adjuster in studies: [adjuster], [[choose]] over the motor catalogue and the
thread starts, the seed's limits as verified targets, and bad input."""

import json

import pytest

from conftest import ROOT, study_refused, sub
from suspopt.cli.main import main
from suspopt.dynamics.motor import CATALOGUE
from suspopt.dynamics.screw import is_standard_trapezoidal, nearest_trapezoidal

STUDY = ROOT / "studies" / "height_adjuster.toml"
TEXT = STUDY.read_text().replace('"../hardpoints/', f'"{ROOT}/hardpoints/')


def test_example_meets_the_seed_constraints_verified(example_run):
    code, doc = example_run(STUDY.name)[:2]
    assert code == 0 and doc["status"] == "optimal"
    t = {r["name"]: r for r in doc["targets"]}
    assert all(r["pass"] and r["agrees"] is not False for r in t.values())
    # the lift is verified by the fuller simulation: independent, and agreeing
    assert all(r["agrees"] is True for n, r in t.items()
               if n in ("adjuster.lift_time_s", "adjuster.mean_power_W")), t
    q = doc["quantities"]
    # the seed's constraints, on the verified (simulated) numbers
    assert q["adjuster.lift_time_s"] <= 4.0 + 1e-6
    assert q["adjuster.mean_power_W"] <= 250.0 + 1e-4
    assert q["adjuster.efficiency_raise"] < 0.5
    assert q["adjuster.self_locking_margin_deg"] >= 0.5 - 1e-6
    assert q["adjuster.bore_clearance_mm"] >= 2.0 - 1e-6
    assert q["adjuster.reduction_ratio"] <= 50.0 + 1e-6
    assert q["adjuster.running_current_A"] <= CATALOGUE[
        doc["choices"]["options"][doc["choices"]["chosen"]]["values"]["adjuster.motor"]
    ].rated_current_A * (1 + 1e-6)
    # the screw's load: the corner's sprung weight over the spring motion ratio
    mr = q["front.spring_mr"]
    assert q["adjuster.load_N"] == pytest.approx((1100 * 0.62 / 2 - 35) * 9.80665 / mr,
                                                 rel=1e-12)
    # P_req = F_n / η_tot · s / t: on the simulated lift time, and on the specified 4 s
    # (seed 000's sizing); verified with the work ∫F ds of the load rising over the lift
    assert q["adjuster.required_power_W"] * q["adjuster.lift_time_s"] == pytest.approx(
        q["adjuster.required_power_spec_W"] * 4.0, rel=1e-12)
    nominal = q["adjuster.load_N"] / q["adjuster.efficiency_total"] * 0.050 / 4.0
    assert 1.005 < q["adjuster.required_power_spec_W"] / nominal < 1.03
    # the fuller verification differs from the condensed prediction, visibly: the load
    # rises over the lift, so the energy and the end current come out higher
    e = t["adjuster.energy_J"]
    assert 0.005 < e["verified"] / e["predicted"] - 1 < 0.03
    assert "fuller verification model differs by +" in e["message"]
    # the limits the NLP held 2 % inside verify against the limits themselves
    assert t["adjuster.mean_power_W"]["predicted"] <= 245.0 + 1e-4
    # a continuous screw size that is not an ISO 2902 one is flagged with the nearest
    d, p = (next(v["optimised"] for v in doc["variables"] if v["name"] == f"adjuster.screw.{k}")
            for k in ("diameter_mm", "pitch_mm"))
    assert any("ISO 2902" in w for w in doc["warnings"]) == (not is_standard_trapezoidal(d, p))


def test_example_tabulates_every_alternative(example_run):
    """One solve per catalogue motor and number of starts; the chosen one meets every
    target and has the least objective among those that do."""
    doc = example_run(STUDY.name)[1]
    c = doc["choices"]
    assert c["keys"] == ["adjuster.motor", "adjuster.screw.starts"]
    assert len(c["options"]) == len(CATALOGUE) * 2
    assert {o["values"]["adjuster.motor"] for o in c["options"]} == set(CATALOGUE)
    ok = [k for k, o in enumerate(c["options"]) if o["ok"]]
    assert c["chosen"] in ok
    assert all(c["options"][c["chosen"]]["objective"] <= c["options"][k]["objective"]
               for k in ok)
    # the smallest motor cannot lift it in time within its current rating
    small = [o for o in c["options"] if o["values"]["adjuster.motor"] == "pm12-085"]
    assert all(not o["ok"] for o in small)
    best = c["options"][c["chosen"]]
    assert best["variables"]["adjuster.reduction"] == pytest.approx(
        doc["quantities"]["adjuster.reduction_ratio"])


def test_the_nearest_iso_size_of_the_optimum_verifies_in_analysis(example_run, tmp_path):
    """The warned follow-up: the optimum rounded to its nearest ISO 2902 size (chosen
    motor and starts, the optimised reduction) analysed as given meets every limit."""
    doc = example_run(STUDY.name)[1]
    best = doc["choices"]["options"][doc["choices"]["chosen"]]
    v = best["variables"]
    d, p = nearest_trapezoidal(v["adjuster.screw.diameter_mm"], v["adjuster.screw.pitch_mm"])
    text = TEXT[:TEXT.index("[[choose]]")] + TEXT[TEXT.index("[[targets]]"):]
    text = (text.replace('mode = "optimise"', 'mode = "analyse"')
            .replace("diameter_mm = 70.0 ", f"diameter_mm = {d} ")
            .replace("pitch_mm = 10.0", f"pitch_mm = {p}")
            .replace("starts = 1\n", f"starts = {best['values']['adjuster.screw.starts']}\n")
            .replace('motor = "pm12-190"', f'motor = "{best["values"]["adjuster.motor"]}"')
            .replace("reduction = 40.0 ", f"reduction = {v['adjuster.reduction']} ")
            .replace("collar_diameter_mm = 80.0", f"collar_diameter_mm = {d + 10.0}"))
    f = tmp_path / "rounded.toml"
    f.write_text(text)
    code = main(["run", str(f), "--out", str(tmp_path / "out"), "--quiet"])
    res = json.loads((tmp_path / "out" / "results.json").read_text())
    assert code == 0 and all(t["pass"] for t in res["targets"])
    assert not [w for w in res["warnings"] if "ISO 2902" in w]
    assert res["inputs"]["adjuster.screw.diameter_mm"] == d


def test_the_load_over_the_lift_from_the_corner():
    """The verification's load over the lift on the study's corner (baseline) against
    virtual work: raising the seat by s lifts the body by h = −z, so the work on the
    seat is ∫F ds = W·h + (F_end² − F_0²)/(2k) (the corner weight raised plus the
    spring's strain energy), z_end solved here on the corner's spring length."""
    import math

    import numpy as np
    from scipy.optimize import brentq

    from suspopt.dynamics import adjuster as ad
    from suspopt.optimise.numeric import numeric_context
    from suspopt.optimise.quantity_sets import adjuster as qa
    from suspopt.study.loader import load_study

    study = load_study(STUDY)
    pr = study.problem()
    ctx = numeric_context(pr)
    f = qa.load_over_lift(ctx, "laden")
    w = (1100 * 0.62 / 2 - 35) * 9.80665
    k = pr.values()["axle.front.spring_rate_N_per_mm"]
    solver = ctx.solver("front", "laden")

    def table(z):
        return solver.metrics(solver.solve(np.array([0.0, z])))
    l0 = float(table(-1.0)["spring_length_mm"].iloc[0])
    mr0 = float(table(-1.0)["spring_mr"].iloc[0])

    def gap(z):
        m = table(z).iloc[1]
        return m["spring_length_mm"] - l0 - 50.0 + w / k * (1 / m["spring_mr"] - 1 / mr0)
    z_end = brentq(gap, -80.0, -20.0, xtol=1e-9)
    f_end = w / float(table(z_end)["spring_mr"].iloc[1])
    assert f[0] == pytest.approx(w / mr0, rel=1e-9)
    assert f[-1] == pytest.approx(f_end, rel=1e-7)
    assert 1.02 < f[-1] / f[0] < 1.03                  # the load rises 2.5 % over 50 mm
    p = {kk: float(v) for kk, v in qa.parameters(ctx, "laden").items()}
    sim = ad.simulate("trapezoidal", p, load=f)
    work = 1e-3 * (w * -z_end + (f_end ** 2 - f[0] ** 2) / (2 * k))
    assert sim["work_J"] == pytest.approx(work, rel=2e-5)
    assert math.isfinite(sim["lift_time_s"])


ADJUSTER_ONLY = '''[study]
name = "adjuster_only"
mode = "analyse"
[adjuster]
load_N = 3120.0
reduction = 40.0
motor = "pm12-190"
damper_tube_diameter_mm = 50.0
[adjuster.screw]
diameter_mm = 70.0
pitch_mm = 10.0
wall_mm = 2.0
collar_friction = 0.003
collar_diameter_mm = 80.0
inertia_kg_cm2 = 6.0
[adjuster.limits]
lift_time_s = 4.0
mean_power_W = 250.0
'''


def test_an_adjuster_study_needs_no_axle_when_its_load_is_given(tmp_path):
    f = tmp_path / "a.toml"
    f.write_text(ADJUSTER_ONLY)
    code = main(["run", str(f), "--out", str(tmp_path / "out"), "--quiet"])
    doc = json.loads((tmp_path / "out" / "results.json").read_text())
    assert code == 0 and doc["hardpoint_files"] == {}
    q = doc["quantities"]
    # the tests' seed 000 design (test_adjuster.test_seed000_prototype_range)
    assert 17.0 <= q["adjuster.mean_current_A"] <= 21.0
    assert 200.0 <= q["adjuster.mean_power_W"] <= 250.0
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == [
        "report.html", "report.pdf", "report_curves.csv", "report_data.json", "results.json"]


def test_a_current_limit_is_verified_and_disagrees_visibly(tmp_path):
    """adjuster.current_limit_A: the verification's lift clips the start-up current to
    it; the NLP's closed form does not know it, so the peak current's prediction and
    verification disagree (visible in results.json), while pass is the verified value's."""
    f = tmp_path / "a.toml"
    f.write_text(ADJUSTER_ONLY.replace("reduction = 40.0\n",
                                       "reduction = 40.0\ncurrent_limit_A = 40.0\n")
                 + '[[targets]]\nquantity = "adjuster.peak_current_A"\nmax = 150.0\n')
    code = main(["run", str(f), "--out", str(tmp_path / "out"), "--quiet"])
    doc = json.loads((tmp_path / "out" / "results.json").read_text())
    assert code == 0
    t = {r["name"]: r for r in doc["targets"]}["adjuster.peak_current_A"]
    assert t["predicted"] > 100.0 and t["verified"] == pytest.approx(40.0, rel=1e-6)
    assert t["pass"] and not t["agrees"] and "disagree" in t["message"]
    assert doc["inputs"]["adjuster.current_limit_A"] == 40.0


def test_without_a_margin_the_fuller_verification_refuses_the_optimum(tmp_path, capsys):
    """The NLP's closed form holds the start load; the verified lift's load rises over
    it, so an optimum on the lift-time limit with only the default margin (1e-4 s) fails
    its verification."""
    f = tmp_path / "s.toml"
    f.write_text(CUSTOM.replace("{ROOT}", str(ROOT)).replace("margin_pct = 1.0\n", ""))
    code = main(["run", str(f), "--out", str(tmp_path / "out"), "--quiet"])
    doc = json.loads((tmp_path / "out" / "results.json").read_text())
    t = {r["name"]: r for r in doc["targets"]}["adjuster.lift_time_s"]
    assert code == 1 and not t["pass"]
    assert t["predicted"] == pytest.approx(3.3, abs=2e-4) and t["verified"] > 3.3 + 1e-3
    assert "verification does not confirm adjuster.lift_time_s" in capsys.readouterr().err


CUSTOM = """[study]
name = "adj_custom"
[load_states.laden]
mass_kg = 1100.0
front_fraction = 0.62
cg_height_mm = 540.0
[load_states.unladen]
mass_kg = 950.0
front_fraction = 0.64
cg_height_mm = 520.0
[axle.front]
hardpoints = "{ROOT}/hardpoints/generic_macpherson_front.toml"
unsprung_mass_kg = 35.0
[adjuster]
axle = "front"
reduction = 40.0
damper_tube_diameter_mm = 50.0
motor = {k_t_N_m_per_A = 0.025, k_e_V_s_per_rad = 0.025, resistance_ohm = 0.10, inductance_mH = 0.08, inertia_kg_cm2 = 0.6, no_load_current_A = 2.5, rated_current_A = 22.0, rated_power_W = 191.0}
[adjuster.screw]
diameter_mm = 70.0
pitch_mm = 10.0
wall_mm = 2.0
[adjuster.limits]
lift_time_s = 3.3
mean_power_W = 250.0
margin_pct = 1.0
[[variables]]
path = "adjuster.motor.k_t_N_m_per_A"
lower = 0.015
upper = 0.04
tie = ["adjuster.motor.k_e_V_s_per_rad"]
[[variables]]
path = "axle.front.hardpoints.spring_lower.y"
range = [-15.0, 15.0]
[[targets]]
quantity = "adjuster.energy_J"
minimise = 1.0
[[targets]]
quantity = "adjuster.load_N@unladen"
max = 2741.0
"""


def test_motor_constants_and_hardpoints_as_variables_and_another_load_state(tmp_path):
    """A motor given by its constants, k_t a variable with k_e tied; the spring's lower
    seat a variable (it changes the motion ratio, so the screw's load, through the
    kinematics in the NLP); a target on the load at the unladen state."""
    f = tmp_path / "s.toml"
    f.write_text(CUSTOM.replace("{ROOT}", str(ROOT)))
    code = main(["run", str(f), "--out", str(tmp_path / "out"), "--quiet"])
    doc = json.loads((tmp_path / "out" / "results.json").read_text())
    assert code == 0
    inp, q = doc["inputs"], doc["quantities"]
    assert inp["adjuster.motor.k_e_V_s_per_rad"] == inp["adjuster.motor.k_t_N_m_per_A"]
    mr = q["front.spring_mr"]                  # verified on the written hardpoint file
    assert q["adjuster.load_N"] == pytest.approx((1100 * 0.62 / 2 - 35) * 9.80665 / mr,
                                                 rel=1e-12)
    t = {r["name"]: r for r in doc["targets"]}
    unladen = t["adjuster.load_N@unladen"]
    assert unladen["verified"] == pytest.approx((950 * 0.64 / 2 - 35) * 9.80665 / mr,
                                                rel=1e-9)
    assert unladen["verified"] <= 2741.0 + 1e-3 and all(r["pass"] for r in t.values())
    seat = next(v for v in doc["variables"] if v["name"].endswith("spring_lower.y"))
    assert seat["optimised"] != seat["baseline"]


def test_a_ball_screw_cannot_be_irreversible(tmp_path, capsys):
    """A ball screw (rolling friction 0.005) is never self-locking: the irreversibility
    limit and the seed's η < 50 % proxy are the conflicts named, exit 1."""
    f = tmp_path / "s.toml"
    f.write_text(CUSTOM.replace("{ROOT}", str(ROOT)).replace(
        "diameter_mm = 70.0", 'type = "ball"\ndiameter_mm = 70.0'))
    code = main(["run", str(f), "--out", str(tmp_path / "out"), "--quiet"])
    doc = json.loads((tmp_path / "out" / "results.json").read_text())
    assert code == 1 and doc["status"] == "infeasible"
    assert {"adjuster.self_locking_margin_deg", "adjuster.efficiency_raise"} <= \
        set(doc["conflicts"][:2])
    assert "adjuster.self_locking_margin_deg" in capsys.readouterr().err
    assert doc["quantities"]["adjuster.efficiency_raise"] > 0.9


GOOD = TEXT




CASES = [
    ("unknown motor", sub('motor = "pm12-190"', 'motor = "pm12-999"'),
     r"adjuster\.motor: unknown motor 'pm12-999' \(did you mean"),
    ("pitch not positive", sub("pitch_mm = 10.0", "pitch_mm = 0.0"),
     r"adjuster\.screw\.pitch_mm: Input should be greater than 0"),
    ("negative pitch", sub("pitch_mm = 10.0", "pitch_mm = -2.0"),
     r"adjuster\.screw\.pitch_mm: Input should be greater than 0"),
    ("starts not an integer", sub("starts = 1\n", "starts = 1.5\n"),
     r"adjuster\.screw\.starts: Input should be a valid integer"),
    ("pitch too coarse", sub("pitch_mm = 10.0", "pitch_mm = 36.0"),
     r"adjuster\.screw: pitch_mm 36 is not below half the diameter"),
    ("screw type", sub('type = "trapezoidal"', 'type = "acme"'),
     r"adjuster\.screw\.type: Input should be 'trapezoidal' or 'ball'"),
    ("efficiency above 1", sub("reduction_efficiency = 0.90", "reduction_efficiency = 1.2"),
     r"adjuster\.reduction_efficiency: Input should be less than or equal to 1"),
    ("axle and load both", sub('axle = "front"', 'axle = "front"\nload_N = 3000.0'),
     r"adjuster: give axle \(the load from its corner\) or load_N, not both"),
    ("axle not in the study", sub('axle = "front"  ', 'axle = "rear"  '),
     r"adjuster\.axle: the study has no \[axle\.rear\]"),
    ("no unsprung mass", sub("unsprung_mass_kg = 35.0\n", ""),
     r"adjuster\.axle: the corner load needs axle\.front\.unsprung_mass_kg"),
    ("starts as a variable", sub('path = "adjuster.reduction"', 'path = "adjuster.screw.starts"'),
     r"variables\[2\]\.path: adjuster\.screw\.starts is the number of thread starts, an "
     r"integer: enumerate it with \[\[choose\]\]"),
    ("unknown motor in choose", sub('"pm12-160", "pm12-190"', '"pm12-160", "pm12-19"'),
     r"choose\[0\]\.values\[2\]: with adjuster\.motor = 'pm12-19': adjuster\.motor: "
     r"unknown motor 'pm12-19'"),
    ("a chosen key left out", sub('motor = "pm12-190"\n', ''), None),
    ("choose a missing table", sub('key = "adjuster.screw.starts"',
                                   'key = "adjuster.gearbox.starts"'),
     r"choose\[1\]\.key: 'adjuster\.gearbox\.starts' is not a value of a table"),
    ("choose the study name", sub('key = "adjuster.screw.starts"\nvalues = [1, 2]',
                                  'key = "study.name"\nvalues = ["a"]'),
     r"choose\[1\]: 'study\.name': only input values can be chosen"),
    ("unknown limit", sub("lift_time_s = 4.0 ", "lift_time_sec = 4.0 "),
     r"adjuster\.limits\.lift_time_sec: unknown key \(did you mean 'lift_time_s'\?\)"),
    ("a bad value outside the choices", sub("friction = 0.10 ", "friction = 1.10 "),
     r"^suspopt: error: \S+: adjuster\.screw\.friction: Input should be less than 1"),
    ("unknown motor constant", sub('motor = "pm12-190"',
                                   'motor = {k_t_N_m_per_A = 0.02, k_e = 0.02}'),
     r"^suspopt: error: \S+: adjuster\.motor: k_e: unknown key \(allowed: k_t_N_m_per_A, "
     r"k_e_V_s_per_rad"),
    ("missing motor constant", sub('motor = "pm12-190"', 'motor = {k_t_N_m_per_A = 0.02}'),
     r"adjuster\.motor: k_e_V_s_per_rad: missing key"),
    ("motor a number", sub('motor = "pm12-190"', 'motor = 3'),
     r"adjuster\.motor: expected a catalogue motor name or a table of its constants"),
    ("current limit not positive",
     sub("reduction = 40.0 ", "current_limit_A = -5.0\nreduction = 40.0 "),
     r"adjuster\.current_limit_A: Input should be greater than 0"),
    ("margin too large", sub("margin_pct = 2.0 ", "margin_pct = 60.0 "),
     r"adjuster\.limits\.margin_pct: Input should be less than 50"),
]


@pytest.mark.parametrize("name,edit,pattern", CASES, ids=[c[0] for c in CASES])
def test_bad_adjuster_input(capsys, tmp_path, name, edit, pattern):
    study_refused(capsys, tmp_path, edit(GOOD), pattern)


def test_adjuster_quantities_are_listed_only_with_an_adjuster(capsys):
    assert main(["check", str(STUDY), "--quantities"]) == 0
    names = {line.split("\t")[0] for line in capsys.readouterr().out.splitlines()}
    for q in ("efficiency_raise", "self_locking_margin_deg", "lift_time_s", "peak_current_A",
              "mean_power_W", "energy_J"):
        assert f"adjuster.{q}" in names
    assert main(["check", str(ROOT / "studies" / "minicar_front_kinematics.toml"),
                 "--quantities"]) == 0
    assert not [n for n in capsys.readouterr().out.splitlines() if n.startswith("adjuster.")]
    assert main(["check", str(STUDY), "--inputs"]) == 0
    paths = {line.split("\t")[0] for line in capsys.readouterr().out.splitlines()}
    assert {"adjuster.screw.pitch_mm", "adjuster.screw.diameter_mm",
            "adjuster.screw.starts", "adjuster.reduction",
            "adjuster.motor.k_t_N_m_per_A"} <= paths
