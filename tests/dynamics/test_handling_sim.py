"""The nonlinear handling model against closed forms: the linear bicycle's transfer
function (derived here, by polynomial algebra), the steady-state understeer gradient
with roll steer, roll camber and compliance steer, mirror symmetry, the driver on a
straight line and the ISO 3888-2 lane change; the ISO 7401 measures on a synthetic
second-order response."""

import math
from dataclasses import replace

import numpy as np
import pytest
from scipy import signal

from suspopt.dynamics.roll import AxleRoll, roll_with_tyres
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
    front = front or axle(300.0, 600.0, 100.0, load_sensitivity_per_kN=0.175, unsprung_mass_kg=72.0,
                          unsprung_cg_height_mm=300.0, roll_damping_N_m_s_per_deg=40.0)
    rear = rear or axle(350.0, 500.0, 120.0, load_sensitivity_per_kN=0.175, unsprung_mass_kg=72.0,
                        unsprung_cg_height_mm=300.0, roll_damping_N_m_s_per_deg=40.0)
    return HandlingVehicle(700.0, 0.5, 2.35, 556.0, hs, 1 / 16, front, rear)


def bicycle_car(sigma_mm):
    """No roll coupling (sprung CG on the roll axis), load-insensitive tyres."""
    f = axle(300.0, 600.0, 100.0, sigma_mm=sigma_mm)
    r = axle(350.0, 500.0, 100.0, sigma_mm=sigma_mm)
    return minicar(f, r, hs=0.10)


def bicycle_tf(v: HandlingVehicle, U: float):
    """Yaw rate and lateral acceleration per road-wheel steer (numerators, common
    denominator; descending powers) of the linear 2-DOF bicycle with first-order slip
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
    num_r = P.polysub(P.polymul(A11, a * Cf * Lr), P.polymul(A21, Cf * Lr))
    num_v = P.polysub(P.polymul(Cf * Lr, A22), P.polymul(A12, a * Cf * Lr))
    num_ay = P.polyadd(P.polymul([0, 1], num_v), U * num_r)     # a_y = s·V + U·R
    return num_r[::-1], num_ay[::-1], det[::-1]


@pytest.mark.parametrize("sigma_mm", [60.0, 300.0])   # 60 mm: nearly none, U/σ·DT ≈ 0.37
def test_small_step_matches_the_linear_bicycle_transfer_function(sigma_mm):
    U = 80 / 3.6
    v = bicycle_car(sigma_mm)
    sw = 1e-3
    run = simulate(v, U, 3.0, steer=lambda t: sw + 0 * t)
    num_r, num_ay, den = bicycle_tf(v, U)
    _, r_ref = signal.step(signal.lti(num_r, den), T=run.t)
    _, ay_ref = signal.step(signal.lti(num_ay, den), T=run.t)
    r_ref = r_ref * sw * v.steering_ratio
    ay_ref = ay_ref * sw * v.steering_ratio
    assert np.max(np.abs(run["r"] - r_ref)) <= 1e-3 * abs(r_ref[-1])
    assert np.max(np.abs(run["ay"] - ay_ref)) <= 1e-3 * abs(ay_ref[-1])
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


def roll_per_m_s2(v: HandlingVehicle, kappa=(0.0, 0.0), kt=(1e15, 1e15)):
    """(body roll, {axle: suspension roll}) per m/s², rad: the closed form
    :func:`suspopt.dynamics.roll.roll_with_tyres` (verified against the roll ramp on
    the kinematics) on the record's numbers, its camber gain from the roll camber κ
    the record was made from (camber (κ + 1)·φ at the travel −φ·t/2: −2·(κ+1)/t)."""
    axles = {}
    for name, ax, k, tyre in zip(("front", "rear"), (v.front, v.rear), kappa, kt):
        share = v.front_share if name == "front" else 1 - v.front_share
        gain = -2 * (k + 1) / ax.track_m                       # rad per m of travel
        axles[name] = AxleRoll(ax.roll_stiffness_N_m_per_rad * math.pi / 180,
                               tyre * math.pi / 180, v.mass_kg * share - ax.unsprung_mass_kg,
                               ax.unsprung_mass_kg / 2, ax.track_m * 1000,
                               ax.roll_centre_height_m * 1000, ax.unsprung_cg_height_m * 1000,
                               math.degrees(gain) / 1000)
    h = (v.sprung_mass_kg * v.sprung_cg_height_m + v.front.unsprung_mass_kg
         * v.front.unsprung_cg_height_m + v.rear.unsprung_mass_kg
         * v.rear.unsprung_cg_height_m) / v.mass_kg
    phi, phi_s, _ = roll_with_tyres(v.mass_kg, h * 1000, axles)
    return math.radians(phi) / G, {a: math.radians(x) / G for a, x in phi_s.items()}


def steady_understeer(v: HandlingVehicle, eps=(0.0, 0.0), kappa=(0.0, 0.0)) -> float:
    """K = d(δ − L·r/U)/da_y of the linear two-axle car with roll: per axle the slip
    α = (F/2 − C_γ·κ·φ)/C_α of each tyre carrying half the axle's m·a_y share, the
    wheels steered by ε·φ and cs·F/2, φ the closed form's (:func:`roll_per_m_s2`, rigid
    tyres); ``eps`` and ``kappa`` the (front, rear) roll steer and roll camber the
    record was made from."""
    m, a, b, L = v.mass_kg, v.a, v.b, v.wheelbase_m
    f, r = v.front, v.rear
    phi_g = roll_per_m_s2(v, kappa)[0]
    Ff, Fr = m * b / L / 2, m * a / L / 2          # per tyre per unit a_y
    Cf, Cr = f.cornering_stiffness_N_per_rad, r.cornering_stiffness_N_per_rad
    return (Ff / Cf - Fr / Cr
            - phi_g * (f.camber_stiffness_N_per_rad * kappa[0] / Cf
                       - r.camber_stiffness_N_per_rad * kappa[1] / Cr
                       + eps[0] - eps[1])
            - f.steer_over_force * Ff + r.steer_over_force * Fr)


@pytest.mark.parametrize("corner", [False, True])
def test_ramp_steer_gradient_is_the_closed_form(corner):
    kw_f = kw_r = {}
    if corner:
        kw_f = dict(roll_steer_deg_per_deg=-0.08, roll_camber_deg_per_deg=-0.6,
                    camber_stiffness_N_per_deg=40.0, compliance_steer_deg_per_kN=-0.15)
        kw_r = dict(roll_steer_deg_per_deg=0.05, roll_camber_deg_per_deg=-0.3,
                    camber_stiffness_N_per_deg=45.0, compliance_steer_deg_per_kN=0.05)
    v = minicar(axle(300.0, 600.0, 100.0, **kw_f), axle(350.0, 500.0, 120.0, **kw_r))
    K = steady_understeer(v, (-0.08, 0.05), (-0.6, -0.3)) if corner else steady_understeer(v)
    if not corner:
        W = v.mass_kg * G / 2
        tyres_only = (W / 600.0 - W / 700.0) / G        # W_f/C_f − W_r/C_r, deg per m/s²
        assert math.degrees(K) == pytest.approx(tyres_only, rel=1e-12)
    U = 80 / 3.6
    rs = ramp_steer(v, U)
    assert rs.understeer_rad_per_m_s2 == pytest.approx(K, rel=0.02)
    phi_g = roll_per_m_s2(v, (-0.6, -0.3) if corner else (0.0, 0.0))[0]
    assert rs.roll_rad_per_m_s2 == pytest.approx(phi_g, rel=0.02)
    if not corner:
        # sideslip of the bicycle: β = b·r/U − α_r, α_r = m·a/(L·C_r)·a_y
        beta = v.b / U ** 2 - v.mass_kg * v.a / (v.wheelbase_m * 700.0 / math.radians(1))
        assert rs.sideslip_rad_per_m_s2 == pytest.approx(beta, rel=0.02)


def test_roll_steer_and_camber_lookups_act_by_their_slope_at_zero():
    """Lookups (deg over deg) that are the coefficients of the corner case plus a cubic:
    at small a_y the gradient is the closed form's with the coefficients; a lookup
    whose slope at zero differs moves it by the closed form's roll-steer term."""
    def cubic(c, k=0.5):
        phi = np.linspace(-4.0, 4.0, 9)
        return tuple(phi), tuple(c * phi + k * c * phi ** 3 / 16)
    kw_f = dict(roll_camber_deg_per_deg=cubic(-0.6), camber_stiffness_N_per_deg=40.0)
    kw_r = dict(roll_camber_deg_per_deg=cubic(-0.3), camber_stiffness_N_per_deg=45.0)
    coeff = minicar(axle(300.0, 600.0, 100.0, roll_steer_deg_per_deg=-0.08,
                         roll_camber_deg_per_deg=-0.6, camber_stiffness_N_per_deg=40.0),
                    axle(350.0, 500.0, 120.0, roll_steer_deg_per_deg=0.05,
                         roll_camber_deg_per_deg=-0.3, camber_stiffness_N_per_deg=45.0))
    looked = minicar(axle(300.0, 600.0, 100.0, roll_steer_deg_per_deg=cubic(-0.08), **kw_f),
                     axle(350.0, 500.0, 120.0, roll_steer_deg_per_deg=cubic(0.05), **kw_r))
    K = steady_understeer(coeff, (-0.08, 0.05), (-0.6, -0.3))
    assert ramp_steer(looked, 80 / 3.6).understeer_rad_per_m_s2 == pytest.approx(K, rel=0.02)
    # a two-point lookup of twice the front roll steer: the term −φ'·Δε
    twice = minicar(axle(300.0, 600.0, 100.0, roll_steer_deg_per_deg=((-1.0, 1.0), (0.16, -0.16)),
                         roll_camber_deg_per_deg=-0.6, camber_stiffness_N_per_deg=40.0),
                    coeff.rear)
    assert ramp_steer(twice, 80 / 3.6).understeer_rad_per_m_s2 == pytest.approx(
        steady_understeer(coeff, (-0.16, 0.05), (-0.6, -0.3)),
        rel=0.02)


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
    assert lc.cones_hit == 0 and lc.attempts == 1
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
    from scipy.optimize import brentq
    z, wn, t50 = 0.5, 8.0, 0.2
    wd, q = wn * math.sqrt(1 - z * z), z / math.sqrt(1 - z * z)

    def y(s):
        return 1 - np.exp(-z * wn * s) * (np.cos(wd * s) + q * np.sin(wd * s))
    t = np.arange(0, 6, 1e-4)
    m = step_measures(t, 3.0 * y(np.clip(t - t50, 0, None)), t50)
    assert m.steady == pytest.approx(3.0, rel=1e-6)
    assert m.overshoot == pytest.approx(math.exp(-z * math.pi / math.sqrt(1 - z * z)),
                                        abs=1e-6)
    assert m.peak_response_time_s == pytest.approx(math.pi / wd, abs=2e-4)
    t90 = brentq(lambda s: y(s) - 0.9, 1e-6, math.pi / wd)
    assert m.response_time_s == pytest.approx(t90, abs=1e-6)


def test_steady_loads_carry_the_overturning_moment():
    """In the steady state of a step steer the four loads hold the weight, and their
    moment about the centre line is the whole car's overturning moment (a conservation
    check, not the load-transfer formula): m_s·a_y·h_s + m_s·g·e·φ (the sprung CG
    moved sideways by the roll) + Σ m_u·a_y·h_u, with a_y = ΣF_y/m."""
    v = minicar()
    r = step_steer(v, 80 / 3.6, math.radians(27)).run
    fz = {w: r[f"fz_{w}"][-1] for w in ("fl", "fr", "rl", "rr")}
    fy = sum(r[f"fy_{w}"][-1] for w in ("fl", "fr", "rl", "rr"))
    phi = r["phi"][-1]
    assert sum(fz.values()) == pytest.approx(v.mass_kg * G, rel=1e-12)
    moment = ((fz["fr"] - fz["fl"]) * v.front.track_m + (fz["rr"] - fz["rl"]) * v.rear.track_m) / 2
    ay = fy / v.mass_kg
    h_ra = 0.100 + (0.120 - 0.100) * v.a / v.wheelbase_m
    e = v.sprung_cg_height_m - h_ra
    expected = (v.sprung_mass_kg * (ay * v.sprung_cg_height_m + G * e * phi)
                + 2 * 72.0 * ay * 0.300)
    assert moment == pytest.approx(expected, rel=1e-3)
    assert ay > 0.4 * G


def test_bad_record_is_refused_by_name():
    from suspopt.errors import InputError
    from suspopt.dynamics.handling_sim.params import params_vector
    v = minicar()
    bad = HandlingVehicle(700.0, 1.2, 2.35, 556.0, 0.38, 1 / 16, v.front, v.rear)
    with pytest.raises(InputError, match="front_share"):
        params_vector(bad, 20.0)


def test_neutral_car_has_the_kinematic_yaw_gain():
    """Equal W/C front and rear, no roll steer or camber: the steady yaw rate per
    road-wheel steer is U/L (the limiting case of the closed form)."""
    f = axle(350.0, 600.0, 100.0, load_sensitivity_per_kN=0.175)
    r = axle(350.0, 500.0, 120.0, load_sensitivity_per_kN=0.175)
    v = minicar(f, r)
    U = 60 / 3.6
    s = step_steer(v, U, math.radians(2.0), duration_s=6.0)
    assert s.yaw_rate_gain_per_s / v.steering_ratio == pytest.approx(U / 2.35, rel=2e-3)


def test_path_s_curve_is_two_parabolas():
    """Half the offset at mid-transition, curvature 4·Δy/ℓ² on each half, flat outside."""
    p = Path(0.2, ((10.0, 30.0, 3.0),))
    x = np.array([0.0, 10.0, 15.0, 20.0, 25.0, 30.0, 40.0])
    y = p.y(x)
    assert np.allclose(y, [0.2, 0.2, 0.2 + 2 * 3.0 / 16, 1.7, 3.2 - 2 * 3.0 / 16, 3.2, 3.2],
                       rtol=0, atol=1e-12)
    h = 1e-3
    y0, y1, y2 = p.y(np.array([14.0 - h, 14.0, 14.0 + h]))
    assert (y0 - 2 * y1 + y2) / h ** 2 == pytest.approx(4 * 3.0 / 20.0 ** 2, rel=1e-5)


def test_tyres_in_series_roll_the_body_as_the_closed_form():
    """Compliant tyres (k_t·t²/2 per axle): the time-domain ramp steer's roll and each
    axle's load transfer against :func:`suspopt.dynamics.roll.roll_with_tyres` (its
    statics solved in closed form and checked against the roll ramp on the kinematics),
    and more roll than on rigid tyres."""
    kt = 200e3 * 1.3 ** 2 / 2                                   # N m/rad, each axle
    f = replace(axle(300.0, 600.0, 100.0, unsprung_mass_kg=72.0, unsprung_cg_height_mm=300.0),
                tyre_roll_stiffness_N_m_per_rad=kt)
    r = replace(axle(350.0, 500.0, 120.0, unsprung_mass_kg=72.0, unsprung_cg_height_mm=300.0),
                tyre_roll_stiffness_N_m_per_rad=kt)
    v = minicar(f, r)
    phi, _ = roll_per_m_s2(v, kt=(kt, kt))
    rs = ramp_steer(v, 80 / 3.6)
    assert rs.roll_rad_per_m_s2 == pytest.approx(phi, rel=5e-3)
    # the loads: the run's transfer against a_y over the fit range, per axle
    run, sel = rs.run, (rs.run["ay"] >= 0.3) & (rs.run["ay"] <= 1.2)
    for ax, t in (("f", f.track_m), ("r", r.track_m)):
        transfer = (run[f"fz_{ax}r"] - run[f"fz_{ax}l"]) / 2
        slope = np.polyfit(run["ay"][sel], transfer[sel], 1)[0]
        axles = {}
        for name, a_ in (("front", f), ("rear", r)):
            share = v.front_share if name == "front" else 1 - v.front_share
            axles[name] = AxleRoll(a_.roll_stiffness_N_m_per_rad * math.pi / 180,
                                   kt * math.pi / 180, v.mass_kg * share - 72.0, 36.0,
                                   1300.0, a_.roll_centre_height_m * 1000, 300.0,
                                   math.degrees(-2 / 1.3) / 1000)
        h = (v.sprung_mass_kg * v.sprung_cg_height_m + 144.0 * 0.3) / v.mass_kg
        closed = roll_with_tyres(v.mass_kg, h * 1000, axles)[2]["front" if ax == "f" else "rear"]
        assert slope == pytest.approx(closed / G, rel=5e-3), ax
    rigid = ramp_steer(minicar(replace(f, tyre_roll_stiffness_N_m_per_rad=None),
                               replace(r, tyre_roll_stiffness_N_m_per_rad=None)), 80 / 3.6)
    assert rs.roll_rad_per_m_s2 > 1.05 * rigid.roll_rad_per_m_s2


def test_lane_change_tries_drivers_until_one_clears():
    """A late-previewing driver touches cones (its own run's body-rectangle test); the
    next one clears them and is the run reported, after two attempts."""
    v = minicar()
    late = Driver(preview_time_s=0.6)
    lc = lane_change(v, 60 / 3.6, 1.5, 3.2, 0.6, drivers=(late, Driver()))
    assert (lc.cones_hit, lc.attempts, lc.driver) == (0, 2, Driver())
    alone = lane_change(v, 60 / 3.6, 1.5, 3.2, 0.6, drivers=(late,))
    assert alone.cones_hit > 0 and alone.driver == late
