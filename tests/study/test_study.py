"""Design studies end to end: the example studies meet their targets, verified
independently; the optimum is a local minimum; contradictory targets are diagnosed."""

import json
import math
import tomllib

import numpy as np
import pytest

from conftest import ROOT, knuckle_np
from suspopt.cli.main import main
from suspopt.geometry import load_hardpoints
from suspopt.kinematics.axle import Axle
from suspopt.kinematics.solver import CornerSolver

STUDIES = ROOT / "studies"
EXAMPLES = ["minicar_front_kinematics.toml", "sedan_macpherson_kinematics.toml"]
RESULT_KEYS = {"study", "status", "variables", "targets", "solver", "quantities",
               "hardpoint_files", "suspopt_version", "study_sha256"}


@pytest.fixture(scope="module")
def runs(example_run):
    """Each example study run once through the command (session-wide)."""
    return {name: example_run(name) for name in EXAMPLES}


def study_spec(name):
    return tomllib.loads((STUDIES / name).read_text())


def example_text(name):
    """An example study's text with its hardpoint paths absolute (to copy elsewhere)."""
    return (STUDIES / name).read_text().replace('"../hardpoints/', f'"{ROOT}/hardpoints/')


# -- independent references: numpy geometry and finite differences ------------------------
def contact_point(hp, q):
    """Design contact point carried by the knuckle at pose q (numpy, from DESIGN.md)."""
    wc, sp = hp["wheel_center"], hp["spindle"]
    a = (sp - wc) / np.linalg.norm(sp - wc)
    down = -(np.array([0, 0, 1.0]) - a[2] * a)
    cp0 = wc + hp.wheel.loaded_radius_mm * down / np.linalg.norm(down)
    return knuckle_np(hp, q, cp0), cp0


def fd_reference(hp, h=1e-3):
    """Camber gain, bump steer and the kinematic RC height by central differences of
    re-solved poses (no metric derivative code involved)."""
    s = CornerSolver(hp)
    sol = s.solve(np.array([-h, h]))
    def camber_toe(q):
        wc = knuckle_np(hp, q, hp["wheel_center"])
        sp = knuckle_np(hp, q, hp["spindle"])
        a = (sp - wc) / np.linalg.norm(sp - wc)        # inboard spin axis
        side = hp.side_sign
        return math.degrees(math.asin(a[2])), math.degrees(math.atan2(-a[0], -side * a[1]))
    (c0, t0), (c1, t1) = camber_toe(sol.q[:, 0]), camber_toe(sol.q[:, 1])
    p0, cp0 = contact_point(hp, sol.q[:, 0])
    p1, _ = contact_point(hp, sol.q[:, 1])
    v = (p1 - p0) / (2 * h)
    rc = cp0[1] * v[1] / v[2]
    return {"camber_gain_deg_per_mm": (c1 - c0) / (2 * h),
            "bump_steer_deg_per_mm": (t1 - t0) / (2 * h), "rc_height_mm": rc,
            "toe_deg": None}


@pytest.mark.parametrize("name", EXAMPLES)
def test_example_study_meets_its_targets_and_verification_confirms(runs, name):
    code, doc, out = runs[name]
    assert code == 0
    assert RESULT_KEYS <= set(doc)
    assert doc["status"] == "optimal"
    assert doc["solver"]["kkt"]["return_status"] == "Solve_Succeeded"
    assert all(t["pass"] and t["agrees"] for t in doc["targets"]), doc["targets"]
    assert any(abs(v["optimised"] - v["baseline"]) > 1.0 for v in doc["variables"])
    # the written file, re-read and checked with references that share no metric code
    hp = load_hardpoints(out / doc["hardpoint_files"]["front"])
    ref = fd_reference(hp)
    spec = study_spec(name)
    for t in spec["targets"]:
        metric = t["quantity"].split(".", 1)[1]
        if "over_travel_mm" in t or ref.get(metric) is None:
            continue
        if "equal" in t:
            assert abs(ref[metric] - t["equal"]) <= t["tolerance"] + 1e-6, metric
    # bounds over travel, on a grid denser than both the NLP's and the verification's
    for t in spec["targets"]:
        if "over_travel_mm" not in t:
            continue
        a, b = t["over_travel_mm"]
        z = np.linspace(a, b, 161)
        col = Axle(hp).sweep(z).table[t["quantity"].split(".", 1)[1]]
        assert col.min() >= t["min"] - 1e-3 and col.max() <= t["max"] + 1e-3, t


@pytest.mark.parametrize("name", EXAMPLES)
def test_written_hardpoints_load_back_to_the_optimised_numbers(runs, name):
    code, doc, out = runs[name]
    hp = load_hardpoints(out / doc["hardpoint_files"]["front"])
    raw = tomllib.loads((out / doc["hardpoint_files"]["front"]).read_text())
    src = load_hardpoints(STUDIES / study_spec(name)["axle"]["front"]["hardpoints"])
    assert raw["suspension"]["frame"] == src.suspension.frame      # the input's own frame
    inputs = doc["inputs"]
    for v in doc["variables"]:
        point, axis = v["name"].split(".")[3:5]
        assert hp[point]["xyz".index(axis)] == pytest.approx(v["optimised"], abs=1e-6)
    for path, value in inputs.items():                # ties and fixed points too
        parts = path.split(".")
        if len(parts) == 5 and parts[2] == "hardpoints":
            assert hp[parts[3]]["xyz".index(parts[4])] == pytest.approx(value, abs=1e-6)


def objective(doc, spec, values_at):
    """The documented objective (suspopt.optimise.transcription): sum over equal targets of
    ((v - goal) / tol)^2 (mean over stations) + 1e-3 sum of the squared scaled moves;
    None if a bound is violated at the NLP stations (the perturbation is infeasible)."""
    f = 0.0
    for v in doc["variables"]:
        scale = 0.5 * (v["upper"] - v["lower"])
        f += 1e-3 * ((v["optimised"] - v["baseline"]) / scale) ** 2
    for t in spec["targets"]:
        vals = values_at(t)
        if "equal" in t:
            f += np.mean(((vals - t["equal"]) / t["tolerance"]) ** 2)
        else:
            # the written file keeps 6 decimals: an active bound holds to about 1e-6
            slack = lambda b: 1e-5 * max(1.0, abs(b))  # noqa: E731
            if ("min" in t and vals.min() < t["min"] - slack(t["min"])) or \
                    ("max" in t and vals.max() > t["max"] + slack(t["max"])):
                return None
    return f


@pytest.mark.parametrize("name", EXAMPLES)
def test_optimum_is_a_local_minimum(runs, name):
    """IPOPT's KKT report, and no feasible perturbation of a free variable lowers the
    objective (evaluated by the numeric solver, not the NLP)."""
    code, doc, out = runs[name]
    kkt = doc["solver"]["kkt"]
    assert kkt["primal_infeasibility"] < 1e-8 and kkt["dual_infeasibility"] < 1e-6
    spec = study_spec(name)
    hp0 = load_hardpoints(out / doc["hardpoint_files"]["front"])
    ties = {v["path"]: v.get("tie", []) for v in spec["variables"]}
    station_step = spec.get("solver", {}).get("station_spacing_mm", 5.0)

    def stations(t):
        if "over_travel_mm" not in t:
            return np.array([0.0])
        a, b = t["over_travel_mm"]
        return np.linspace(a, b, int(math.ceil((b - a) / station_step)) + 1)

    def evaluate(doc_vars, hp):
        s = CornerSolver(hp)
        def values_at(t):
            z = stations(t)
            return s.metrics(s.solve(z))[t["quantity"].split(".", 1)[1]].to_numpy()
        return objective({"variables": doc_vars}, spec, values_at)

    f0 = evaluate(doc["variables"], hp0)
    assert f0 is not None and f0 == pytest.approx(doc["solver"]["objective"], rel=1e-5)
    lower_found = []
    for k, v in enumerate(doc["variables"]):
        for sign in (-1.0, 1.0):
            step = sign * 0.01 * 0.5 * (v["upper"] - v["lower"])
            new = v["optimised"] + step
            if not v["lower"] <= new <= v["upper"]:
                continue                                     # not a feasible move
            moved = {}
            for path in [v["name"]] + ties[v["name"]]:
                point, axis = path.split(".")[3:5]
                moved.setdefault(point, hp0[point].copy())["xyz".index(axis)] += step
            vars_ = [dict(w, optimised=new) if j == k else w
                     for j, w in enumerate(doc["variables"])]
            f = evaluate(vars_, hp0.replace(moved))
            if f is not None and f < f0 - 1e-9:
                lower_found.append((v["name"], sign, f0 - f))
    assert lower_found == []


def test_contradictory_targets_are_infeasible_and_named(tmp_path, capsys):
    spec = example_text("minicar_front_kinematics.toml")
    spec += ('\n[[targets]]\nname = "camber gain floor"\n'
             'quantity = "front.camber_gain_deg_per_mm"\nmin = -0.030\n')
    study = tmp_path / "contradiction.toml"
    study.write_text(spec)
    out = tmp_path / "out"
    code = main(["run", str(study), "--out", str(out), "--quiet"])
    err = capsys.readouterr().err
    assert code == 1
    assert "infeasible" in err and "camber gain floor" in err
    assert "front.camber_gain_deg_per_mm" in err
    doc = json.loads((out / "results.json").read_text())     # still writes what it found
    assert doc["status"] == "infeasible"
    assert {"camber gain floor", "front.camber_gain_deg_per_mm"} <= set(doc["conflicts"])
    assert not all(t["pass"] for t in doc["targets"])
    assert (out / doc["hardpoint_files"]["front"]).exists()


def test_analysis_mode_evaluates_and_verifies_the_design_as_given(tmp_path):
    spec = example_text("minicar_front_kinematics.toml")
    spec = spec.replace('mode = "optimise"', 'mode = "analyse"')
    study = tmp_path / "analyse.toml"
    study.write_text(spec)
    code = main(["run", str(study), "--out", str(tmp_path / "out"), "--quiet"])
    doc = json.loads((tmp_path / "out" / "results.json").read_text())
    assert code == 1                                    # the baseline misses camber gain
    assert doc["variables"] == [] and doc["status"] == "optimal"
    t = {t["name"]: t for t in doc["targets"]}
    ref = fd_reference(load_hardpoints(ROOT / "hardpoints" / "minicar_front.toml"))
    gain = t["front.camber_gain_deg_per_mm"]
    assert gain["verified"] == pytest.approx(ref["camber_gain_deg_per_mm"], abs=1e-6)
    assert gain["pass"] is False
    assert doc["quantities"]["front.rc_height_mm"] == pytest.approx(ref["rc_height_mm"], abs=1e-4)


def test_check_and_schema(capsys):
    for name in EXAMPLES:
        assert main(["check", str(STUDIES / name)]) == 0
        assert "ok" in capsys.readouterr().out
    assert main(["schema"]) == 0
    schema = json.loads(capsys.readouterr().out)
    assert {"study", "axle", "variables", "targets"} <= set(schema["properties"])
    assert main(["check", str(STUDIES / EXAMPLES[0]), "--inputs"]) == 0
    listed = capsys.readouterr().out
    assert "axle.front.hardpoints.uca_front.z" in listed and "brakes.front_share" in listed


def test_the_same_study_gives_the_same_numbers(runs, tmp_path):
    code, doc, _ = runs[EXAMPLES[1]]
    main(["run", str(STUDIES / EXAMPLES[1]), "--out", str(tmp_path / "again"), "--quiet"])
    again = json.loads((tmp_path / "again" / "results.json").read_text())
    assert [v["optimised"] for v in again["variables"]] == \
        [v["optimised"] for v in doc["variables"]]
    assert again["study_sha256"] == doc["study_sha256"]


def test_packaging_box_narrows_the_variable_bounds(runs):
    doc = runs["sedan_macpherson_kinematics.toml"][1]
    v = {v["name"]: v for v in doc["variables"]}["axle.front.hardpoints.lca_front.z"]
    # range [-30, 30] about 190 mm, box z in [170, 215]: the intersection
    assert (v["lower"], v["upper"]) == (170.0, 215.0)
    assert v["lower"] <= v["optimised"] <= v["upper"]


def curve_study(tmp_path, extra=""):
    """The minicar study with its toe band replaced by a toe curve (a linear bump steer
    of 0.0015 deg/mm), RMS tolerance 0.01 deg, and no anti-dive band."""
    z = np.linspace(-40.0, 40.0, 17)
    (tmp_path / "toe.csv").write_text("travel_mm,toe_deg\n" + "".join(
        f"{a:g},{0.0015 * a:.6f}\n" for a in z))
    spec = example_text("minicar_front_kinematics.toml")
    spec = spec.replace('over_travel_mm = [-40.0, 40.0]\nmin = -0.10\nmax = 0.10',
                        'curve = "toe.csv"\ntolerance = 0.01')
    # without the anti-dive band: with it the pivots cannot also fit this toe curve
    spec = spec.replace('[[targets]]\nquantity = "front.anti_dive_pct"\nmin = 10.0\n'
                        'max = 40.0\n', '')
    assert "anti_dive" not in spec.split("[[targets]]", 1)[1]
    study = tmp_path / "curve.toml"
    study.write_text(spec + extra)
    return study


def test_curve_target_least_squares(tmp_path):
    study = curve_study(tmp_path)
    code = main(["run", str(study), "--out", str(tmp_path / "out"), "--quiet"])
    doc = json.loads((tmp_path / "out" / "results.json").read_text())
    assert code == 0, doc["targets"]
    t = {t["name"]: t for t in doc["targets"]}["bump steer over travel"]
    assert t["kind"] == "curve"
    # the RMS error over 1 mm stations, recomputed here from the written file
    hp = load_hardpoints(tmp_path / "out" / doc["hardpoint_files"]["front"])
    z = np.arange(-40.0, 40.01, 1.0)
    toe = Axle(hp).sweep(z).table["toe_deg"].to_numpy()
    rms = float(np.sqrt(np.mean((toe - 0.0015 * z) ** 2)))
    assert t["verified"] == pytest.approx(rms, abs=1e-9)
    assert rms <= 0.01
    base = CornerSolver(load_hardpoints(ROOT / "hardpoints" / "minicar_front.toml"))
    before = Axle(base).sweep(z).table["toe_deg"].to_numpy()
    assert rms < 0.5 * np.sqrt(np.mean((before - 0.0015 * z) ** 2))   # it did fit


def test_multi_start_keeps_the_best_and_progress_is_reported(tmp_path):
    from suspopt.study.loader import load_study
    from suspopt.study.runner import evaluate

    spec = example_text("sedan_macpherson_kinematics.toml")
    single = tmp_path / "single.toml"
    single.write_text(spec)
    multi = tmp_path / "multi.toml"
    multi.write_text(spec + "\n[solver]\nmulti_start = 3\nseed = 7\n")
    seen = []
    one = evaluate(load_study(single), progress=lambda k, f, v: seen.append((k, f, v)))
    three = evaluate(load_study(multi))
    assert three.ok and three.nlp.starts == 3
    assert three.nlp.objective <= one.nlp.objective + 1e-9
    assert [k for k, _, _ in seen] == list(range(len(one.nlp.history)))
    assert seen[-1][1] == pytest.approx(one.nlp.objective, rel=1e-12)
    assert seen[-1][2] < 1e-8 < max(v for _, _, v in seen)     # started infeasible


DESIGN_EXAMPLE = f'''
[study]
name = "minicar_full_vehicle"
description = "Seed 001 minicar: geometry, rates and brakes together"
mode = "optimise"
[vehicle]
wheelbase_mm = 2350.0
[load_states.laden]
mass_kg = 775.0
front_fraction = 0.50
cg_height_mm = 350.0
[load_states.unladen]
mass_kg = 625.0
front_fraction = 0.52
cg_height_mm = 330.0
[axle.front]
hardpoints = "{ROOT}/hardpoints/minicar_front.toml"
unsprung_mass_kg = 30.0
tyre_rate_N_per_mm = 200.0
spring_rate_N_per_mm = 32.9
damping_N_s_per_m = 1500.0
arb_N_m_per_deg = 75.0
[brakes]
front_share = 0.65
[braking]
speed_kmh = 100.0
mu = 1.0
mu_range = [0.3, 1.0]
reaction_time_s = 0.0
build_up_time_s = 0.2
[[load_cases]]
name = "braking"
ax_g = -0.8
ay_g = 0.0
vertical_factor = 1.0
[[variables]]
path = "axle.front.hardpoints.uca_front.z"
range = [-25.0, 25.0]
[[variables]]
path = "axle.front.hardpoints.tierod_inner.z"
range = [-20.0, 20.0]
[[variables]]
path = "axle.front.hardpoints.tierod_inner.y"
range = [-20.0, 20.0]
[[variables]]
path = "axle.front.spring_rate_N_per_mm"
lower = 15.0
upper = 60.0
[[targets]]
quantity = "front.camber_gain_deg_per_mm"
equal = -0.050
tolerance = 0.002
[[targets]]
quantity = "front.toe_deg"
over_travel_mm = [-40.0, 40.0]
min = -0.25
max = 0.25
[[targets]]
quantity = "front.anti_dive_pct@unladen"
max = 100.0
[solver]
max_iterations = 300
'''


def test_the_design_page_example_study_runs(tmp_path, capsys):
    """DESIGN.md's study example (with the inner tie-rod point free in y and z as well:
    with the upper pivot alone the toe band cannot hold, which the study reports as
    infeasible):
    the tables whose models arrive later are read, checked and noted; the kinematic
    targets, one at another load state, are met."""
    study = tmp_path / "example.toml"
    study.write_text(DESIGN_EXAMPLE)
    code = main(["run", str(study), "--out", str(tmp_path / "out"), "--quiet"])
    err = capsys.readouterr().err
    doc = json.loads((tmp_path / "out" / "results.json").read_text())
    assert code == 0, (err, doc["targets"])
    assert "[braking]" not in err and "[load_cases]" not in err     # both used now
    # [braking] is used: the stop simulation's lock test (laden: front first, at the
    # front-lock line mu*b/(beta*L - mu*h) = 1.175/(0.65*2.35 - 0.35) g)
    assert doc["quantities"]["braking.max_decel_g"] == pytest.approx(
        1.175 / (0.65 * 2.35 - 0.35), rel=0.01)
    assert doc["inputs"]["braking.speed_kmh"] == 100.0
    assert doc["inputs"]["load_states.unladen.cg_height_mm"] == 330.0
    # anti-dive at the unladen CG: the written file's geometry with h = 330 mm, and the
    # side-view slope from central differences of the contact point (outboard brakes)
    hp = load_hardpoints(tmp_path / "out" / doc["hardpoint_files"]["front"])
    s = CornerSolver(hp)
    sol = s.solve(np.array([-1e-3, 1e-3]))
    p0, _ = contact_point(hp, sol.q[:, 0])
    p1, _ = contact_point(hp, sol.q[:, 1])
    v = (p1 - p0) / 2e-3
    anti_dive = 100 * 0.65 * (2350.0 / 330.0) * v[0] / v[2]
    t = {t["name"]: t for t in doc["targets"]}["front.anti_dive_pct@unladen"]
    assert t["verified"] == pytest.approx(anti_dive, abs=1e-4)
    # the spring rate is an input the kinematic targets do not see: it stays put
    rate = {v["name"]: v for v in doc["variables"]}["axle.front.spring_rate_N_per_mm"]
    assert rate["optimised"] == pytest.approx(32.9, abs=1e-4)   # the barrier nudges it
    raw = tomllib.loads((tmp_path / "out" / doc["hardpoint_files"]["front"]).read_text())
    assert raw["spring"]["rate_N_per_mm"] == pytest.approx(32.9)


@pytest.mark.parametrize("name", EXAMPLES + ["design example",
                                             "sedan_macpherson_sideload.toml"])
def test_structured_derivatives_equal_casadis_own(name, tmp_path):
    """The chain-rule gradient, constraint Jacobian and Hessian of the Lagrangian
    (per-station SX derivatives, mapped) against CasADi's automatic derivatives of the
    assembled NLP, at a perturbed point with random multipliers."""
    import casadi as ca

    from suspopt.optimise.transcription import transcribe
    from suspopt.study.loader import load_study

    if name == "design example":
        path = tmp_path / "example.toml"
        path.write_text(DESIGN_EXAMPLE)             # two load states in one axle
    else:
        path = STUDIES / name
    tr = transcribe(load_study(path).problem())
    rng = np.random.default_rng(3)
    x = tr.x0 + 1e-2 * rng.normal(size=tr.x0.size)
    lam_f, lam_g = 0.7, rng.normal(size=tr.g.numel())
    lf, lg = ca.MX.sym("lf"), ca.MX.sym("lg", tr.g.numel())
    auto = ca.Function("auto", [tr.x, tr.p, lf, lg],
                       [ca.gradient(tr.f, tr.x), ca.jacobian(tr.g, tr.x),
                        ca.triu(ca.hessian(lf * tr.f + ca.dot(lg, tr.g), tr.x)[0])])
    ref = [np.array(a) for a in auto(x, tr.p0, lam_f, lam_g)]
    d = tr.derivatives
    got = [np.array(d["grad_f"](x, tr.p0)[1]), np.array(d["jac_g"](x, tr.p0)[1]),
           np.array(d["hess_lag"](x, tr.p0, lam_f, lam_g))]
    for r, g_ in zip(ref, got):
        assert np.abs(r).max() > 1e-3
        np.testing.assert_allclose(g_, r, rtol=0, atol=1e-9 * np.abs(r).max())


def test_minimax_target_over_travel(tmp_path):
    """maximise over travel = raise the worst (lowest) station: the dense verification
    agrees with the NLP's stations, and moving any variable within its bounds does not
    raise the minimum of the metric over a fine grid."""
    spec = f'''
[study]
name = "minimax"
[axle.front]
hardpoints = "{ROOT}/hardpoints/sedan_macpherson_front.toml"
[[variables]]
path = "axle.front.hardpoints.lca_front.z"
range = [-15.0, 15.0]
[[variables]]
path = "axle.front.hardpoints.lca_rear.z"
range = [-15.0, 15.0]
[[targets]]
name = "worst roll centre"
quantity = "front.rc_height_mm"
over_travel_mm = [-20.0, 20.0]
maximise = 1.0
[[targets]]
quantity = "front.rc_height_mm"
max = 120.0
'''
    study = tmp_path / "minimax.toml"
    study.write_text(spec)
    code = main(["run", str(study), "--out", str(tmp_path / "out"), "--quiet"])
    doc = json.loads((tmp_path / "out" / "results.json").read_text())
    assert code == 0, doc["targets"]
    t = {t["name"]: t for t in doc["targets"]}["worst roll centre"]
    assert t["agrees"] and t["verified"] == pytest.approx(t["predicted"], abs=0.1)
    hp = load_hardpoints(tmp_path / "out" / doc["hardpoint_files"]["front"])
    z = np.linspace(-20.0, 20.0, 81)
    def worst(h):
        return Axle(h).sweep(z).table["rc_height_mm"].min()
    best = worst(hp)
    assert best == pytest.approx(t["verified"], abs=0.05)
    base = worst(load_hardpoints(ROOT / "hardpoints" / "sedan_macpherson_front.toml"))
    assert best > base + 1.0                           # it did raise the worst station
    for v in doc["variables"]:
        point, axis = v["name"].split(".")[3:5]
        for step in (-0.3, 0.3):
            if not v["lower"] <= v["optimised"] + step <= v["upper"]:
                continue
            moved = {point: hp[point] + step * np.eye(3)["xyz".index(axis)]}
            h = hp.replace(moved)
            rc0 = CornerSolver(h).design()["rc_height_mm"]
            if rc0 <= 120.0:                          # still feasible
                assert worst(h) <= best + 0.05, (v["name"], step)


def test_a_suspicious_final_design_warns_in_the_run_and_the_results(tmp_path, capsys):
    """A lower-arm pivot axis 5 mm from its ball joint (motion ratio about -22): the
    study still runs and passes its target, and says the design is suspicious."""
    from suspopt.geometry import save_hardpoints

    hp = load_hardpoints(ROOT / "hardpoints" / "generic_double_wishbone_front.toml")
    bad = hp.replace({"lca_front": np.array([220.0, 740.0, 150.0]),
                      "lca_rear": np.array([-200.0, 740.0, 150.0])})
    save_hardpoints(bad, tmp_path / "bad.toml")
    mr = CornerSolver(bad).design()["spring_mr"]
    (tmp_path / "study.toml").write_text(
        '[study]\nname = "suspicious"\nmode = "analyse"\n[axle.front]\n'
        'hardpoints = "bad.toml"\n[[targets]]\nquantity = "front.kpi_deg"\nmax = 25.0\n')
    code = main(["run", str(tmp_path / "study.toml"), "--out", str(tmp_path / "out"),
                 "--quiet"])
    err = capsys.readouterr().err
    doc = json.loads((tmp_path / "out" / "results.json").read_text())
    assert code == 0 and mr < -20
    assert f"suspopt: warning: front: spring_mr = {mr:.4g} " in err
    assert any(w.startswith(f"front: spring_mr = {mr:.4g} ") for w in doc["warnings"])
    assert main(["run", str(STUDIES / EXAMPLES[0]), "--out", str(tmp_path / "ok"),
                 "--quiet"]) == 0
    assert "warning" not in capsys.readouterr().err      # the examples are plausible


def test_the_run_names_its_phases():
    """evaluate tells its caller when the solve ends and the verification begins (the
    console's status line; issue 22)."""
    from suspopt.study.loader import load_study
    from suspopt.study.runner import evaluate
    phases, iterations = [], []
    r = evaluate(load_study(ROOT / "studies" / "minicar_front_kinematics.toml"),
                 progress=lambda k, f, v: iterations.append(k), phase=phases.append)
    assert r.ok and iterations and len(phases) == 1 and phases[0].startswith("verifying")
