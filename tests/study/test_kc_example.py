"""The K&C example (studies/sedan_kc.toml, issue 20 item 6): the bushed sedan front and
five-link rear, run once per session through the command. It solves and every target
is confirmed by the verification (the nonlinear rig on the written corner files); it
moves both hardpoints and bushing rates; the written corner files carry the rates; its
report data has the K&C section, whose force sweeps (the nonlinear rig) agree with its
linear compliance over travel (the KKT solve the optimiser uses), a second formulation."""

import json

import numpy as np
import pytest

from conftest import ROOT
from suspopt.geometry import load_hardpoints
from suspopt.kinematics.compliance import KC, TESTS

STUDY = "sedan_kc.toml"


@pytest.fixture(scope="module")
def run(example_run):
    code, doc, out = example_run(STUDY)
    return code, doc, out, json.loads((out / "report_data.json").read_text())


def test_the_example_solves_and_every_target_is_verified(run):
    code, doc, _, _ = run
    assert code == 0 and doc["status"] == "optimal", doc["status"]
    assert doc["solver"]["message"] == "Solve_Succeeded"
    for t in doc["targets"]:
        assert t["pass"] and t["agrees"], (t["name"], t["predicted"], t["verified"])
        assert t["verification"] == "independent", t["name"]
    # the study's point: the rear's braking compliance steer starts beyond seed 001's
    # 0.14 deg/kN and ends inside it, toe-in kept under a lateral force
    base = json.loads((run[2] / "report_data.json").read_text())["baseline_quantities"]
    assert base["rear.kc.braking_toe_deg_per_kN"] > 0.14
    q = doc["quantities"]
    assert 0.0 <= q["rear.kc.braking_toe_deg_per_kN"] <= 0.14
    assert q["rear.kc.lateral_toe_deg_per_kN"] > 0.0


def test_both_hardpoints_and_bushing_rates_move(run):
    _, doc, out, _ = run
    moved = {v["name"]: v["optimised"] - v["baseline"] for v in doc["variables"]}
    rates = {k: d for k, d in moved.items() if ".bushings." in k}
    points = {k: d for k, d in moved.items() if ".hardpoints." in k}
    assert max(abs(d) for d in points.values()) > 1.0                   # mm
    assert sum(abs(d) > 100.0 for d in rates.values()) >= 3             # N/mm
    # plumbing: the written corner files carry the optimised rates
    for v in doc["variables"]:
        if ".bushings." not in v["name"]:
            continue
        _, axle, _, joint, rate = v["name"].split(".")
        hp = load_hardpoints(out / doc["hardpoint_files"][axle])
        assert getattr(hp.bushings[joint], rate) == pytest.approx(v["optimised"], rel=1e-9)


def test_report_data_k_and_c_section_carries_the_results_numbers(run):
    """Plumbing, not verification: the K&C summary's optimised values are results.json's
    (the verification's, by identity), its baseline ones the baseline's headline record's
    where it has them; the K&C section has every rig test of both designs."""
    _, doc, _, data = run
    kc = data["kc"]["axles"]
    assert set(kc) == {"front", "rear"}
    for axle, part in kc.items():
        design = data["axles"][axle]["design"]
        opt, base = design["optimised"], design["baseline"]
        assert [n for n in opt if ".kc." in n] == [f"{axle}.kc.{k}" for k in KC]
        for a in ("toe_deg", "camber_deg"):
            assert {f"{axle}.{a}.cornering.inner", f"{axle}.{a}.cornering.outer",
                    f"{axle}.{a}.braking"} <= set(opt)
        for n, v in opt.items():
            assert v == doc["quantities"][n], n
            if n in data["baseline_quantities"]:
                assert base[n] == data["baseline_quantities"][n], n
        assert set(part["tests"]["optimised"]) == set(TESTS)


@pytest.mark.parametrize("design", ["baseline", "optimised"])
def test_rig_sweeps_agree_with_the_linear_compliance(run, design):
    """The sweeps' central slope at +-0.5 kN (+-1/6 kN m), Newton on the exact
    Lagrangian, against the linear compliance at the design station (the KKT solve):
    two formulations of the same corner."""
    kc = run[3]["kc"]["axles"]
    pairs = {"lateral": {"toe_deg": "lateral_toe_deg_per_kN",
                         "camber_deg": "lateral_camber_deg_per_kN",
                         "wc_mm": "lateral_compliance_mm_per_kN"},
             "braking": {"toe_deg": "braking_toe_deg_per_kN",
                         "wc_mm": "braking_compliance_mm_per_kN"},
             "traction": {"toe_deg": "traction_toe_deg_per_kN"},
             "aligning": {"toe_deg": "aligning_toe_deg_per_kN_m",
                          "camber_deg": "aligning_camber_deg_per_kN_m"}}
    for axle, part in kc.items():
        z = np.asarray(part["travel_mm"])
        i0 = int(np.argmin(np.abs(z)))
        assert z[i0] == 0.0
        for test, cols in pairs.items():
            sweep = part["tests"][design][test]
            load = np.asarray(sweep["load"])
            j = np.argsort(np.abs(load))[1:3]            # the two loads nearest 0
            assert load[j[0]] == -load[j[1]]
            for col, key in cols.items():
                r = np.asarray(sweep[col], float)
                slope = (r[j[1]] - r[j[0]]) / (load[j[1]] - load[j[0]])
                linear = part["over_travel"][design][key][i0]
                assert slope == pytest.approx(linear, rel=5e-3, abs=2e-4), (axle, test, col)


def test_the_bushed_corner_files_keep_the_rigid_files_geometry():
    """The new files add bushings only: every point of the rigid corner files (which
    the other shipped studies read) is the same."""
    for rigid, bushed in (("sedan_macpherson_front.toml", "sedan_macpherson_front_bushed.toml"),
                          ("sedan_multilink_rear.toml", "sedan_multilink_rear_bushed.toml")):
        a, b = (load_hardpoints(ROOT / "hardpoints" / f) for f in (rigid, bushed))
        assert not a.bushings and b.bushings
        assert set(a.points) == set(b.points)
        for k in a.points:
            np.testing.assert_array_equal(a[k], b[k])
        assert a.wheel == b.wheel and a.spring == b.spring and a.vehicle == b.vehicle
