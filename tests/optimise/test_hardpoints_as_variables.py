"""Hardpoints as NLP decision variables: IPOPT meets kinematic targets, the numeric
solver confirms them independently (issue 2, item 6)."""

import casadi as ca
import numpy as np
import pytest

from suspopt.geometry import load_hardpoints, save_hardpoints
from suspopt.kinematics.model import model_for
from suspopt.kinematics.axle import Axle
from suspopt.kinematics.solver import CornerSolver

STATIONS = (-40.0, -20.0, 20.0, 40.0)          # travel stations with closure constraints
MOVES = [("lca_front.z", 25.0), ("lca_rear.z", 25.0), ("uca_front.z", 25.0),
         ("uca_rear.z", 25.0), ("tierod_inner.x", 40.0), ("tierod_inner.y", 40.0),
         ("tierod_inner.z", 40.0)]
TOE_BAND = 0.25                                 # deg, |toe| at the stations


def optimise(hp):
    m = model_for(hp)
    base = CornerSolver(hp)
    p0 = m.pack(hp)
    idx = [m.layout.index(n) for n, _ in MOVES]
    dx = ca.SX.sym("dx", len(MOVES))
    p = ca.SX(ca.DM(p0))
    for k, i in enumerate(idx):
        p[i] = p0[i] + dx[k]
    Q = ca.SX.sym("Q", 6, len(STATIONS))
    design = m.metrics_expr(np.zeros(6), 0.0, 0.0, 0.0, p)
    g, lbg, ubg = [], [], []
    for j, z in enumerate(STATIONS):                       # kinematic closure
        g.append(m.closure_expr(Q[:, j], z, 0.0, p))
        lbg += [0.0] * 6
        ubg += [0.0] * 6
        toe = m.metrics_expr(Q[:, j], z, 0.0, 0.0, p)["toe_deg"]
        g.append(toe)
        lbg.append(-TOE_BAND)
        ubg.append(TOE_BAND)
    g += [design["camber_gain_deg_per_mm"], design["rc_height_mm"],
          design["bump_steer_deg_per_mm"]]
    lbg += [-0.050, 75.0, -0.002]
    ubg += [-0.050, 75.0, 0.002]
    x = ca.vertcat(dx, ca.vec(Q))
    nlp = {"x": x, "f": ca.sumsqr(dx), "g": ca.vertcat(*g)}
    solver = ca.nlpsol("demo", "ipopt", nlp, {"ipopt.print_level": 0, "print_time": False,
                                              "ipopt.tol": 1e-10})
    q0 = base.solve(np.array(STATIONS)).q
    bounds = np.array([b for _, b in MOVES])
    lbx = np.concatenate([-bounds, -np.inf * np.ones(q0.size)])
    ubx = np.concatenate([bounds, np.inf * np.ones(q0.size)])
    sol = solver(x0=np.concatenate([np.zeros(len(MOVES)), q0.ravel(order="F")]),
                 lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg)
    assert solver.stats()["success"], solver.stats()["return_status"]
    moved = np.array(sol["x"][:len(MOVES)]).ravel()
    new_points = {}
    for (name, _), d in zip(MOVES, moved):
        point, axis = name.split(".")
        new_points.setdefault(point, hp[point].copy())
        new_points[point]["xyz".index(axis)] += d
    return hp.replace(new_points), moved, bounds


def test_ipopt_moves_hardpoints_to_kinematic_targets(minicar, tmp_path):
    before = CornerSolver(minicar).design()
    assert before["camber_gain_deg_per_mm"] == pytest.approx(-0.058, abs=0.001)
    assert before["rc_height_mm"] == pytest.approx(99, abs=1.0)

    hp, moved, bounds = optimise(minicar)
    assert np.all(np.abs(moved) <= bounds + 1e-8)
    assert np.abs(moved).max() > 1.0                # it really had to move something

    # independent confirmation: the optimised hardpoint file, written and read back, in a
    # fresh numeric solver; the derivatives re-derived by central differences
    save_hardpoints(hp, tmp_path / "optimised.toml")
    s = CornerSolver(load_hardpoints(tmp_path / "optimised.toml"))
    d = s.design()
    assert d["camber_gain_deg_per_mm"] == pytest.approx(-0.050, abs=1e-7)
    assert d["rc_height_mm"] == pytest.approx(75.0, abs=1e-6)
    assert abs(d["bump_steer_deg_per_mm"]) <= 0.002 + 1e-9
    h = 1e-3
    fd = Axle(s).sweep(np.array([-h, h])).table
    assert (fd["camber_deg"][1] - fd["camber_deg"][0]) / (2 * h) == pytest.approx(-0.050, abs=1e-6)
    assert abs((fd["toe_deg"][1] - fd["toe_deg"][0]) / (2 * h)) <= 0.002 + 1e-6
    # the closure stations: the continuation sweep respects the toe band there
    df = Axle(s).sweep(np.array(STATIONS)).table
    assert (df["toe_deg"].abs() <= TOE_BAND + 1e-7).all()
