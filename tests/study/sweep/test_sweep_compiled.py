"""Every quantity family of a sweep compiled (issue 22, item 2): the spectral comfort
quantities (ISO 2631 weighted acceleration, dynamic tyre loads on the random road) were
left to CasADi's virtual machine; they are now a compiled function mapped over the
designs, with the same values as each design analysed alone and as the frequency
responses solved independently (numpy's pivoted complex solve)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import ROOT
from suspopt.dynamics import road
from suspopt.dynamics.comfort import weighting_gain_squared
from suspopt.dynamics.full_car.model import driver_row, numeric_matrices
from suspopt.dynamics.lti import trapezoid_weights
from suspopt.kinematics.compiled import native_enabled
from suspopt.optimise.numeric import numeric_context
from suspopt.optimise.paths import paths
from suspopt.optimise.quantity_sets.comfort import vehicle_of
from suspopt.study.loader import load_study
from suspopt.study.sweep.evaluate import Analyser, analysis_study, single_point
from suspopt.study.sweep.points import make_plan, point_study

COMFORT = ("ride.weighted_rms_m_s2", "front.tyre_load_rms_N", "rear.tyre_load_rms_N")
# the corners of the rates sweep's grid and one inside (front spring, rear spring, bar)
POINTS = np.array([[20.0, 15.0, 0.0], [45.0, 35.0, 300.0], [32.5, 27.0, 137.5]])


@pytest.fixture(scope="module")
def rates():
    study = load_study(ROOT / "studies" / "minicar_rates_sweep.toml")
    plan = make_plan(study)
    return study, plan, Analyser(study, plan)


def test_every_quantity_function_of_the_sweep_is_compiled(rates):
    """Compiled to C where the machine has a compiler (the project's compile cache);
    without one, both functions are CasADi's VM as every other compiled function is."""
    _, _, a = rates
    assert set(COMFORT) <= {n for n, h in zip(a.names, a.heavy) if h}
    native = native_enabled()
    # kinematics, ride, roll; and the spectral comfort quantities
    for f in (a.F, a.F_heavy):
        assert (f.class_name() == "External") == native, f.class_name()


def test_the_compiled_comfort_values_equal_each_design_alone(rates):
    study, plan, a = rates
    batch = a.run(list(range(len(POINTS))), POINTS)
    assert batch.status == ["ok"] * len(POINTS)
    for k, x in enumerate(POINTS):
        alone, _ = single_point(study, plan, x)
        for j, name in enumerate(a.names):
            assert batch.outputs[k, j] == pytest.approx(alone[name], rel=1e-9), (k, name)


def _driver_aw_by_numpy(study, plan, x) -> float:
    """The driver's Wk-weighted RMS acceleration by another solve: numpy's LU with
    pivoting on the complex dynamic stiffness K - w^2 M + i w C at each frequency (the
    model uses a real 2n x 2n QR in CasADi), the two wheel tracks independent, the rear
    wheels on the front's road delayed by L/V."""
    problem = analysis_study(point_study(study, plan.paths, x)).problem()
    ctx = numeric_context(problem)
    v = vehicle_of(ctx, problem.states[0])
    speed = ctx.input(paths.ride.speed_kmh) / 3.6
    f = np.geomspace(0.3, 40.0, problem.settings.get("ride", {}).get("frequencies", 240))
    M, C, K, Bk, Bc = numeric_matrices(v)
    d = np.asarray(driver_row(v), float).ravel()
    psd = np.zeros(len(f))
    for k, fk in enumerate(f):
        w = 2 * math.pi * fk
        X = np.linalg.solve(K - w ** 2 * M + 1j * w * C, Bk + 1j * w * Bc)
        delay = np.exp(-1j * w * v.wheelbase_m / speed)
        for front, rear in ((0, 2), (1, 3)):          # left track, right track
            psd[k] += abs(-w ** 2 * d @ (X[:, front] + delay * X[:, rear])) ** 2
    G = np.asarray(road.psd_temporal(f, speed, ctx.input(paths.ride.road_gd_n0_m3)),
                   float).ravel()
    return float(np.sqrt(np.sum(trapezoid_weights(f) * weighting_gain_squared(f, "Wk")
                                * psd * G)))


def test_the_compiled_weighted_acceleration_equals_an_independent_solve(rates):
    study, plan, a = rates
    batch = a.run(list(range(len(POINTS))), POINTS)
    j = a.names.index("ride.weighted_rms_m_s2")
    for k, x in enumerate(POINTS):
        assert batch.outputs[k, j] == pytest.approx(_driver_aw_by_numpy(study, plan, x),
                                                    rel=1e-9), k
