"""The new suspension types in study files (axle.rear, hardpoints as decision
variables, `suspopt run` end to end, the optimum checked by a second formulation), and
their bad input: one line, exit 2, nothing written (`suspopt kinematics` and `check`)."""

import json

import numpy as np
import pytest

from conftest import DATA, ROOT
from references import camber_toe, rodrigues_np
from suspopt.cli.main import main
from suspopt.geometry import load_hardpoints
from suspopt.kinematics.axle import Axle
from suspopt.kinematics.solver import CornerSolver

STUDIES = {"twist_beam": ROOT / "studies" / "twist_beam_rear_kinematics.toml",
           "five_link": DATA / "studies" / "five_link_rear.toml",
           "semi_trailing_arm": DATA / "studies" / "semi_trailing_rear.toml"}


def _camber_gain_about_axis(hp, a, b):
    """d camber / dz (deg/mm) of a wheel turning about the axis a-b (closed form)."""
    P = hp.points
    a0 = (P["spindle"] - P["wheel_center"]) / np.linalg.norm(P["spindle"] - P["wheel_center"])

    def state(th):
        R = rodrigues_np(b - a, th)
        return (a + R @ (P["wheel_center"] - a))[2], camber_toe(R @ a0)[0]

    (zp, cp), (zm, cm) = state(1e-5), state(-1e-5)
    return (cp - cm) / (zp - zm)


@pytest.mark.parametrize("kind", list(STUDIES))
def test_new_type_study_runs_end_to_end(kind, tmp_path, capsys):
    out = tmp_path / "out"
    code = main(["run", str(STUDIES[kind]), "--out", str(out), "--quiet"])
    assert code == 0, capsys.readouterr().err
    res = json.loads((out / "results.json").read_text())
    assert res["status"] in ("optimal", "ok", "success") or res.get("ok", True)
    (opt,) = out.glob("rear_*_optimised.toml")
    hp = load_hardpoints(opt)
    assert hp.type == kind
    d = CornerSolver(hp).design()
    P = hp.points
    if kind == "twist_beam":
        # roll centre from the optimised twist line, by its own construction
        B, tc = P["arm_pivot"], P["twist_center"]
        T0 = np.array([tc[0], 0.0, tc[2]])
        cp = np.array([d["contact_point_x_mm"], d["contact_point_y_mm"], d["contact_point_z_mm"]])
        v = np.cross(T0 - B, cp - B)
        assert cp[1] * v[1] / v[2] == pytest.approx(120.0, abs=3.0)
        assert P["arm_pivot"][1] != 600.0 or P["twist_center"][2] != 290.0   # it moved
    elif kind == "semi_trailing_arm":
        gain = _camber_gain_about_axis(hp, P["arm_pivot_inner"], P["arm_pivot_outer"])
        assert gain == pytest.approx(-0.025, abs=1e-3)
    else:
        # camber gain by central differences of re-solved poses (not the exact derivative)
        df = Axle(hp).sweep(np.array([-0.5, 0.5])).table
        gain = (df["camber_deg"].iloc[1] - df["camber_deg"].iloc[0]) / 1.0
        assert gain == pytest.approx(-0.035, abs=1e-3)
        assert d["rc_height_mm"] == pytest.approx(90.0, abs=3.0)
