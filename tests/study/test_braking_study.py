"""Braking in studies: the example study end to end (the front share a decision
variable, verified by the stop simulation), a sizing input as a variable, and bad
braking inputs (one line, exit 2, nothing written)."""

import re

import pytest

from conftest import ROOT, run_study, study_refused, sub
from suspopt.cli.main import main

EXAMPLE = (ROOT / "studies" / "minicar_brakes.toml").read_text().replace(
    '"../hardpoints/', f'"{ROOT}/hardpoints/')
FF, H, L = 0.5, 0.35, 2.35


def test_example_study_meets_its_targets_and_verifies(example_run):
    code, doc = example_run("minicar_brakes.toml")[:2]
    assert code == 0, doc and doc["targets"]
    assert doc["status"] == "optimal"
    share = doc["variables"][0]["optimised"]
    # the shortest stop on mu = 1 with the front first up to mu = 1 (+0.01 of margin):
    # the ideal share (b + h mu)/L at mu = 1, laden and unladen alike (one CG)
    assert share == pytest.approx((FF * L + H * 1.0) / L + 0.01, abs=1e-6)
    t = {x["name"]: x for x in doc["targets"]}
    assert all(x["pass"] for x in t.values())
    # the rear piston that makes the rear run at line pressure at that split (laden):
    # T1/T2 = (beta m + 2 I/R^2)/((1 - beta) m + 2 I/R^2), T = n mu_b p A r_e
    e = 2 * 1.0 / 0.343 ** 2
    area = 2 * 962.0 * ((1 - share) * 700 + e) / (share * 700 + e)
    assert doc["variables"][1]["optimised"] == pytest.approx(area, rel=1e-4)
    assert doc["quantities"]["braking.rear_line_pressure_bar"] == pytest.approx(
        doc["quantities"]["braking.line_pressure_bar"], rel=1e-6)
    # the front-lock line at that share: mu b / (beta L - mu h)
    j = FF * L / (share * L - H)
    for name in ("braking.max_decel_g", "braking.max_decel_g@unladen"):
        assert t[name]["predicted"] == pytest.approx(j, rel=1e-6)
        assert t[name]["verified"] == pytest.approx(j, abs=0.01)     # the lock test
    # the stop simulation has drag and rolling resistance that the closed form leaves
    # out: it stops shorter, by less than their share of the deceleration
    d = t["braking.distance_m"]
    assert d["verified"] < d["predicted"] < 1.03 * d["verified"]
    # seed 001 ch. 6: about 780 N m a front wheel at 1 g, 57 bar, a 20 mm master cylinder
    assert t["braking.line_pressure_bar"]["verified"] == pytest.approx(57.0, abs=1.5)
    assert doc["quantities"]["braking.master_cylinder_bore_mm"] == pytest.approx(20.0, abs=0.3)
    # Eqs. 31-32 with the resized rear piston: 7.85e-6 m3 over 2 c (2 A_front + A_rear)
    assert doc["quantities"]["braking.fluid_volume_ratio"] == pytest.approx(
        7.854e-6 / (2 * 0.7e-3 * (2 * 962e-6 + area * 1e-6)), rel=1e-3)
    # MFDD of the simulated stop: below mu g, above the closed form's decel less 2 %
    assert 0.97 * j * 9.80665 < doc["quantities"]["braking.mfdd_m_per_s2"] < 9.80665


def test_a_sizing_input_as_a_decision_variable(tmp_path):
    """The master-cylinder bore moved by IPOPT until the 450 N pedal force makes the line
    pressure: D = sqrt(4 F τ / (π p)) with p at the limit (seed 001 Eq. 30)."""
    text = EXAMPLE.replace(
        '[[variables]]\npath = "brakes.front_share"\nlower = 0.50\nupper = 0.85',
        '[[variables]]\npath = "brakes.master_cylinder_bore_mm"\nlower = 15.0\nupper = 30.0')
    text = re.sub(r"\[\[targets\]\].*?(?=\[solver\])", "", text, flags=re.S)
    text = text.replace("[solver]", '[[targets]]\nquantity = "braking.pedal_force_N"\n'
                        'equal = 450.0\ntolerance = 5.0\n\n[solver]')
    text = text.replace('[[variables]]                      # the rear piston sized so '
                        'that no valve is needed\npath = "brakes.rear_piston_area_mm2"\n'
                        'lower = 400.0\nupper = 2000.0\n', "")
    code, doc, _ = run_study(tmp_path, text)
    assert code == 0, doc and doc["targets"]
    assert len(doc["variables"]) == 1
    share = 0.60                                    # the study's own, not moved here
    m, r, iw = 700.0, 0.343, 1.0
    jmax = min(FF * L / (share * L - H), (1 - FF) * L / ((1 - share) * L + H))
    torque = r * share * m * jmax * 9.80665 / 2 + iw * jmax * 9.80665 / r
    p = torque / (2 * 0.3 * 2 * 962e-6 * 0.119)
    bore = (4 * 450.0 * 4.0 / (3.141592653589793 * p)) ** 0.5 * 1000
    assert doc["variables"][0]["optimised"] == pytest.approx(bore, rel=1e-4)




CASES = [
    ("unknown brakes key", sub("pad_mu = 0.3", "pad_friction = 0.3"),
     r"brakes\.pad_friction: unknown key"),
    ("negative piston area", sub("front_piston_area_mm2 = 962.0",
                                 "front_piston_area_mm2 = -962.0"),
     r"brakes\.front_piston_area_mm2: Input should be greater than 0"),
    ("mu range above 2", sub("mu_range = [0.3, 1.0]", "mu_range = [0.3, 2.5]"),
     r"braking: .*mu_range \[0\.3, 2\.5\] reaches above a friction of 2"),
    ("line pressure without sizing", sub("pad_mu = 0.3\n", ""),
     r"targets\[5\]\.quantity: braking\.rear_pressure_ratio needs brakes\.pad_mu"),
    ("no ride rate for the stop", lambda s: s.replace("spring_rate_N_per_mm = 32.9\n", "")
     .replace("rear_ride_rate_N_per_mm = 16.99\n", ""),
     r"braking: the stop simulation needs a ride rate"),
    ("text for a share", sub("front_share = 0.60", 'front_share = "0.6"'),
     r"brakes\.front_share: '0\.6' is text, not a number"),
    ("abs as a number", sub("abs = true", "abs = 1.5"), r"braking\.abs"),
]


@pytest.mark.parametrize("name,edit,pattern", CASES, ids=[c[0] for c in CASES])
@pytest.mark.parametrize("command", ["check", "run"])
def test_bad_braking_input(capsys, tmp_path, name, edit, pattern, command):
    study_refused(capsys, tmp_path, edit(EXAMPLE), pattern, command)


def test_braking_target_without_load_state_mass(capsys, tmp_path):
    """A study without load states has no mass: a braking target is refused at load."""
    text = (ROOT / "studies" / "minicar_front_kinematics.toml").read_text().replace(
        '"../hardpoints/', f'"{ROOT}/hardpoints/')
    text = text.replace("[solver]", '[braking]\nfront_ride_rate_N_per_mm = 12.6\n\n'
                        '[[targets]]\nquantity = "braking.max_decel_g"\nmin = 0.5\n\n[solver]')
    f = tmp_path / "study.toml"
    f.write_text(text)
    code = main(["check", str(f), "--quiet"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1
    assert re.search(r"targets\[8\]\.quantity: braking\.max_decel_g needs "
                     r"load_states\.design\.mass_kg", err[0]), err[0]


def test_nlp_derivatives_against_finite_differences(tmp_path):
    """The example's NLP (braking targets of the front share and the rear piston):
    IPOPT's gradient and constraint Jacobian against central differences of f and g,
    at a share clear of the lock-order switch."""
    import casadi as ca
    import numpy as np

    from suspopt.optimise.transcription import transcribe
    from suspopt.study.loader import load_study

    f = tmp_path / "study.toml"
    f.write_text(EXAMPLE)
    problem = load_study(f).problem()
    tr = transcribe(problem)
    x = tr.x0.copy()
    for k, v in enumerate(problem.variables):        # share 0.68, rear piston 1100 mm2
        x[k] = ({"brakes.front_share": 0.68}.get(v.path, 1100.0) - v.baseline) / v.scale
    fg = ca.Function("fg", [tr.x], ca.substitute([tr.f, tr.g], [tr.p], [ca.DM(tr.p0)]))
    d = tr.derivatives
    grad = np.array(d["grad_f"](x, tr.p0)[1]).ravel()
    jac = np.array(d["jac_g"](x, tr.p0)[1])
    for k in range(len(problem.variables)):
        e = np.zeros_like(x)
        e[k] = 1e-6
        fp, gp = (np.array(a).ravel() for a in fg(x + e))
        fm, gm = (np.array(a).ravel() for a in fg(x - e))
        assert grad[k] == pytest.approx((fp[0] - fm[0]) / 2e-6, rel=1e-5, abs=1e-8)
        np.testing.assert_allclose(jac[:, k], (gp - gm) / 2e-6, rtol=1e-5, atol=1e-7)
    assert np.abs(jac[:, :len(problem.variables)]).max() > 1e-3


def test_braking_quantities_of_a_front_heavy_state(tmp_path):
    """The quantity set on a state with a ≠ b (the example's laden state moved to 60 %
    front, CG 450 mm: a = 0.94 m, b = 1.41 m), against hand formulas: the ideal share
    (b + h·μ)/L, the margin at μ_max per load state, the lock limit μ·a/((1-β)·L + μ·h)
    (rear first at β = 0.60 < 0.791), the distance of the ramp-then-constant profile,
    the capsize a/h and the front line pressure of Eq. 29."""
    import numpy as np

    from suspopt.optimise.numeric import numeric_context
    from suspopt.optimise.quantities import resolve
    from suspopt.study.loader import load_study

    text = EXAMPLE.replace("[load_states.laden]\nmass_kg = 700.0\nfront_fraction = 0.50\n"
                           "cg_height_mm = 350.0",
                           "[load_states.laden]\nmass_kg = 700.0\nfront_fraction = 0.60\n"
                           "cg_height_mm = 450.0")
    assert "front_fraction = 0.60" in text
    f = tmp_path / "study.toml"
    f.write_text(text)
    problem = load_study(f).problem()
    ctx = numeric_context(problem)

    def q(name):
        return np.ravel(np.asarray(resolve(name, tuple(problem.axles), problem.states)
                                   .evaluate(ctx), float))
    a, b, h, L, share, g = 0.94, 1.41, 0.45, 2.35, 0.60, 9.80665
    ideal = (b + h * 1.0) / L                                    # 0.7915 at mu_max = 1
    assert q("braking.front_lock_margin@laden")[0] == pytest.approx(share - ideal)
    margins = q("braking.front_lock_margin")                     # laden, unladen
    assert sorted(margins) == pytest.approx(sorted([share - ideal,
                                                    share - (1.175 + 0.35) / L]))
    j = a / ((1 - share) * L + h)                                # rear lock at mu = 1
    assert j < b / (share * L - h)
    assert q("braking.max_decel_g@laden")[0] == pytest.approx(j)
    assert q("braking.efficiency@laden")[0] == pytest.approx(j)
    v, tb, lag = 100 / 3.6, 0.2, 0.06
    dist = v * lag + v * tb - j * g * tb ** 2 / 6 + (v - j * g * tb / 2) ** 2 / (2 * j * g) \
        - j * g * lag ** 2 / 2
    assert q("braking.distance_m@laden")[0] == pytest.approx(dist)
    assert q("braking.capsize_decel_g@laden")[0] == pytest.approx(a / h)
    torque = 0.343 * share * 700 * j * g / 2 + 1.0 * j * g / 0.343
    assert q("braking.line_pressure_bar@laden")[0] == pytest.approx(
        torque / (2 * 0.3 * 2 * 962e-6 * 0.119) / 1e5)
