"""The nonlinear handling model against closed forms: the linear bicycle's transfer
function (derived here, by polynomial algebra), the steady-state understeer gradient
with roll steer, roll camber and compliance steer, mirror symmetry, the driver on a
straight line and the ISO 3888-2 lane change; the ISO 7401 measures on a synthetic
second-order response."""

import math

import numpy as np
import pytest
from scipy import signal

from suspopt.dynamics.handling_sim.events import (iso3888_2_lanes, lane_change, ramp_steer,
                                                  step_measures, step_steer)
from suspopt.dynamics.handling_sim.params import AxleHandling, HandlingVehicle
from suspopt.dynamics.handling_sim.simulate import Driver, Path, simulate

G = 9.80665


def axle(cs, k_roll, hrc, **kw):
    return AxleHandling.from_practical_units(
        cornering_stiffness_N_per_deg=cs, peak_mu=1.0, shape_factor=1.3,
        relaxation_length_mm=kw.pop("sigma_mm", 300.0), track_mm=1300.0,
        roll_stiffness_N_m_per_deg=k_roll, roll_centre_height_mm=hrc, **kw)


def minicar(front=None, rear=None, hs=0.38):
    """Seed 001-sized: 700 kg, a = b = 1.175 m, 1.3 m tracks, 556 kg sprung at 0.38 m,
    steering ratio 1/16; front tyres 300 N/deg, rear 350 N/deg per tyre."""
    front = front or axle(300.0, 600.0, 100.0, load_sensitivity=0.7, unsprung_mass_kg=72.0,
                          unsprung_cg_height_mm=300.0, roll_damping_N_m_s_per_deg=40.0)
    rear = rear or axle(350.0, 500.0, 120.0, load_sensitivity=0.7, unsprung_mass_kg=72.0,
                        unsprung_cg_height_mm=300.0, roll_damping_N_m_s_per_deg=40.0)
    return HandlingVehicle(700.0, 0.5, 2.35, 556.0, hs, 1 / 16, front, rear)


def bicycle_car(sigma_mm):
    """No roll coupling (sprung CG on the roll axis), load-insensitive tyres."""
    f = axle(300.0, 600.0, 100.0, sigma_mm=sigma_mm)
    r = axle(350.0, 500.0, 100.0, sigma_mm=sigma_mm)
    return minicar(f, r, hs=0.10)


def bicycle_tf(v: HandlingVehicle, U: float):
    """Yaw rate per road-wheel steer of the linear 2-DOF bicycle with first-order slip
    lags L(s) = 1 + (σ/U)·s, derived by Cramer's rule on
      m·(s·V + U·R) = Y_f + Y_r,  I_z·s·R = a·Y_f − b·Y_r,
      Y_f = C_f·(δ − (V + a·R)/U)/L_f,  Y_r = −C_r·(V − b·R)/(U·L_r)."""
    P = np.polynomial.polynomial
    m, Iz, a, b = v.mass_kg, v.yaw_inertia, v.a, v.b
    Cf = 2 * v.front.cornering_stiffness_N_per_rad
    Cr = 2 * v.rear.cornering_stiffness_N_per_rad
    Lf = np.array([1.0, v.front.relaxation_length_m / U])      # ascending powers
    Lr = np.array([1.0, v.rear.relaxation_length_m / U])
    LL = P.polymul(Lf, Lr)
    A11 = P.polyadd(P.polymul([0, m], LL), (Cf * Lr + Cr * Lf) / U)
    A12 = P.polyadd(m * U * LL, (a * Cf * Lr - b * Cr * Lf) / U)
    A21 = (a * Cf * Lr - b * Cr * Lf) / U
    A22 = P.polyadd(P.polymul([0, Iz], LL), (a * a * Cf * Lr + b * b * Cr * Lf) / U)
    det = P.polysub(P.polymul(A11, A22), P.polymul(A12, A21))
    num = P.polysub(P.polymul(A11, a * Cf * Lr), P.polymul(A21, Cf * Lr))
    return num[::-1], det[::-1]


@pytest.mark.parametrize("sigma_mm", [30.0, 300.0])   # 30 mm: U/σ·DT ≈ 0.7
def test_small_step_matches_the_linear_bicycle_transfer_function(sigma_mm):
    U = 80 / 3.6
    v = bicycle_car(sigma_mm)
    sw = 1e-3
    run = simulate(v, U, 3.0, steer=lambda t: sw + 0 * t)
    num, den = bicycle_tf(v, U)
    _, r_ref = signal.step(signal.lti(num, den), T=run.t)
    r_ref = r_ref * sw * v.steering_ratio
    scale = abs(r_ref[-1])
    assert np.max(np.abs(run["r"] - r_ref)) <= 1e-3 * scale
    # the transfer function's own steady state is the closed form U/(L + K·U²)
    K = v.linear_understeer_rad_per_m_s2()
    assert r_ref[-1] / (sw * v.steering_ratio) == pytest.approx(U / (2.35 + K * U ** 2),
                                                                rel=1e-3)


def test_left_and_right_steps_mirror():
    v = minicar()
    left = step_steer(v, 80 / 3.6, math.radians(27))
    right = step_steer(v, 80 / 3.6, -math.radians(27))
    for name in ("r", "ay", "phi", "Y", "vy", "fz_fl"):
        other = {"fz_fl": "fz_fr"}.get(name, name)
        sign = 1 if name.startswith("fz") else -1
        assert np.allclose(right.run[other], sign * left.run[name], rtol=0,
                           atol=1e-9 * np.max(np.abs(left.run[name])))
    assert right.yaw_rate.response_time_s == pytest.approx(left.yaw_rate.response_time_s,
                                                           abs=1e-9)


def steady_understeer(v: HandlingVehicle) -> float:
    """K = d(δ − L·r/U)/da_y of the linear two-axle car with roll: per axle the slip
    α = (F/2 − C_γ·κ·φ)/C_α of each tyre carrying half the axle's m·a_y share, the
    wheels steered by ε·φ and cs·F/2, φ = m_s·e·a_y/(K_φ − m_s·g·e)."""
    m, a, b, L = v.mass_kg, v.a, v.b, v.wheelbase_m
    f, r = v.front, v.rear
    h_ra = f.roll_centre_height_m + (r.roll_centre_height_m - f.roll_centre_height_m) * a / L
    e = v.sprung_cg_height_m - h_ra
    ms = v.sprung_mass_kg
    phi_g = ms * e / (f.roll_stiffness_N_m_per_rad + r.roll_stiffness_N_m_per_rad - ms * G * e)
    Ff, Fr = m * b / L / 2, m * a / L / 2          # per tyre per unit a_y
    Cf, Cr = f.cornering_stiffness_N_per_rad, r.cornering_stiffness_N_per_rad
    return (Ff / Cf - Fr / Cr
            - phi_g * (f.camber_stiffness_N_per_rad * f.roll_camber / Cf
                       - r.camber_stiffness_N_per_rad * r.roll_camber / Cr
                       + f.roll_steer - r.roll_steer)
            - f.compliance_steer_rad_per_N * Ff + r.compliance_steer_rad_per_N * Fr)


@pytest.mark.parametrize("corner", [False, True])
def test_ramp_steer_gradient_is_the_closed_form(corner):
    kw_f = kw_r = {}
    if corner:
        kw_f = dict(roll_steer_deg_per_deg=-0.08, roll_camber_deg_per_deg=-0.6,
                    camber_stiffness_N_per_deg=40.0, compliance_steer_deg_per_kN=-0.15)
        kw_r = dict(roll_steer_deg_per_deg=0.05, roll_camber_deg_per_deg=-0.3,
                    camber_stiffness_N_per_deg=45.0, compliance_steer_deg_per_kN=0.05)
    v = minicar(axle(300.0, 600.0, 100.0, **kw_f), axle(350.0, 500.0, 120.0, **kw_r))
    K = steady_understeer(v)
    if not corner:
        W = v.mass_kg * G / 2
        tyres_only = (W / 600.0 - W / 700.0) / G        # W_f/C_f − W_r/C_r, deg per m/s²
        assert math.degrees(K) == pytest.approx(tyres_only, rel=1e-12)
    rs = ramp_steer(v, 80 / 3.6)
    assert rs.understeer_rad_per_m_s2 == pytest.approx(K, rel=0.02)


def test_driver_on_a_straight_line_has_zero_error():
    v = minicar()
    run = simulate(v, 60 / 3.6, 10.0, driver=Driver(), path=Path(0.0))
    assert np.max(np.abs(run["Y"])) == 0.0
    assert np.max(np.abs(run["delta_sw"])) == 0.0
    assert run["X"][-1] == pytest.approx(60 / 3.6 * 10.0, rel=1e-12)


def test_driver_settles_on_an_offset_straight_line():
    v = minicar()
    run = simulate(v, 60 / 3.6, 10.0, driver=Driver(), path=Path(0.5))
    assert abs(run["Y"][-1] - 0.5) < 1e-4
    assert abs(run["psi"][-1]) < 1e-5


def test_iso3888_2_lane_change_at_60_kmh_clears_the_cones():
    v = minicar()
    lc = lane_change(v, 60 / 3.6, width_m=1.5, length_m=3.2, front_overhang_m=0.6)
    assert lc.cones_hit == 0
    assert 0.3 * G < lc.peak_lateral_acceleration < 1.0 * G
    # the car is in the exit lane at its end
    exit_ = lc.lanes[2]
    X, Y = lc.run["X"], lc.run["Y"]
    k = np.searchsorted(X, exit_.x1)
    assert exit_.y_right + 0.75 < Y[k] < exit_.y_left - 0.75


def test_iso3888_2_layout():
    entry, avoid, exit_ = iso3888_2_lanes(1.5)
    assert entry.y_left - entry.y_right == pytest.approx(1.9)
    assert avoid.y_right - entry.y_left == pytest.approx(1.0)
    assert avoid.y_left - avoid.y_right == pytest.approx(2.5)
    assert exit_.y_left - exit_.y_right == pytest.approx(3.0)     # 1.3·1.5 + 0.25 < 3
    assert (entry.x1, avoid.x0, avoid.x1, exit_.x0, exit_.x1) == (12, 25.5, 36.5, 49, 61)


def test_iso7401_measures_of_a_second_order_response():
    """y = 1 − e^(−ζωt)(cos ω_d t + ζ/√(1−ζ²) sin ω_d t): overshoot e^(−ζπ/√(1−ζ²)),
    peak at π/ω_d; the 90 % time from the closed form solved by bisection."""
    z, wn, t50 = 0.5, 8.0, 0.2
    wd = wn * math.sqrt(1 - z * z)
    t = np.arange(0, 6, 1e-4)
    tt = np.clip(t - t50, 0, None)
    y = 1 - np.exp(-z * wn * tt) * (np.cos(wd * tt) + z / math.sqrt(1 - z * z) * np.sin(wd * tt))
    m = step_measures(t, 3.0 * y, t50)
    assert m.steady == pytest.approx(3.0, rel=1e-6)
    assert m.overshoot == pytest.approx(math.exp(-z * math.pi / math.sqrt(1 - z * z)), abs=1e-6)
    assert m.peak_response_time_s == pytest.approx(math.pi / wd, abs=2e-4)
    from scipy.optimize import brentq
    f = lambda s: 1 - math.exp(-z * wn * s) * (math.cos(wd * s) + z / math.sqrt(1 - z * z) * math.sin(wd * s)) - 0.9
    assert m.response_time_s == pytest.approx(brentq(f, 1e-6, math.pi / wd), abs=1e-6)
