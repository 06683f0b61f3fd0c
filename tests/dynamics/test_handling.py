"""The condensed steady-state cornering (:mod:`suspopt.dynamics.handling`) against the
ramp steer's nonlinear steady states (:mod:`suspopt.dynamics.steady_state`) and the
bicycle model's limiting cases."""

from __future__ import annotations

import math

import numpy as np
import pytest

from suspopt.dynamics import handling as hd
from suspopt.dynamics import roll
from suspopt.dynamics.springs import G
from suspopt.dynamics.steady_state import SteadyTyre, SteadyWheel, ramp_steer
from suspopt.dynamics.tyre_lateral import cornering_stiffness_N_per_rad

AY = np.round(np.arange(0.0, 0.401, 0.025), 3)
MASS, L, A, HALF = 625.0, 2.35, 1.0, 0.65          # kg, m, CG to front axle, half track
U = 80 / 3.6
ZERO_KC = dict.fromkeys(("lateral_toe_deg_per_kN", "lateral_camber_deg_per_kN",
                         "aligning_toe_deg_per_kN_m", "aligning_camber_deg_per_kN_m"), 0.0)


def _car(c_front, c_rear, *, transfer_N_per_g=(0.0, 0.0), trail_mm=0.0, lam=0.0,
         steer_rad_per_g=(0.0, 0.0), kc=ZERO_KC, mu=1.0):
    b = L - A
    wheels = []
    for axle, x, share, c, dF, s in (("front", A, b / L, c_front, transfer_N_per_g[0],
                                      steer_rad_per_g[0]),
                                     ("rear", -b, A / L, c_rear, transfer_N_per_g[1],
                                      steer_rad_per_g[1])):
        f0 = MASS * G * share / 2
        tyre = SteadyTyre(c, f0, lam, pneumatic_trail_mm=trail_mm, peak_mu=mu)
        for side in (1.0, -1.0):
            wheels.append(SteadyWheel(axle, side, x, side * HALF, tyre, kc,
                                      f0 - side * dF * AY, s * AY, np.zeros_like(AY)))
    return wheels


def _loads():
    return hd.axle_lateral_forces_N_per_g(MASS, 1000 * A, 1000 * (L - A))


def test_neutral_steer_yaw_gain_is_U_over_L():
    """Equal W/C, no own steer: K = 0 and r/δ = U/L (closed form and ramp)."""
    w_f, w_r = _loads()
    c_r = 700.0
    c_f = c_r * w_f / w_r                          # equal W/C per tyre
    K = hd.understeer_gradient_rad_per_g(w_f, w_r, 2 * c_f / hd.DEG, 2 * c_r / hd.DEG)
    assert abs(K) < 1e-15
    assert hd.yaw_rate_gain_per_s(U, L, K) == pytest.approx(U / L, rel=1e-12)
    r = ramp_steer(_car(c_f, c_r), MASS, U, L, AY)
    assert abs(r.understeer_rad_per_g()) / hd.DEG < 2e-4           # deg/g
    assert r.yaw_rate_gain_per_s() == pytest.approx(U / L, rel=1e-3)


def test_understeer_characteristic_speed_and_sideslip_against_the_ramp():
    """An understeering car (rear tyres stiffer): the ramp's fitted gradient, yaw gain
    and sideslip within 2 % of the closed forms; v_char = sqrt(g L / K)."""
    w_f, w_r = _loads()
    cf, cr = 2 * 600.0 / hd.DEG, 2 * 800.0 / hd.DEG
    K = hd.understeer_gradient_rad_per_g(w_f, w_r, cf, cr)
    assert K > 0
    r = ramp_steer(_car(600.0, 800.0), MASS, U, L, AY)
    assert r.understeer_rad_per_g() == pytest.approx(K, rel=0.02)
    assert r.yaw_rate_gain_per_s() == pytest.approx(hd.yaw_rate_gain_per_s(U, L, K), rel=0.02)
    assert r.sideslip_rad_per_g() == pytest.approx(
        hd.sideslip_gradient_rad_per_g(U, L - A, w_r, cr), rel=0.02)
    assert hd.characteristic_speed_m_per_s(L, K) == pytest.approx(math.sqrt(G * L / K))
    # the critical speed of the mirror-image oversteerer is the same number
    assert hd.characteristic_speed_m_per_s(L, -K) == pytest.approx(math.sqrt(G * L / K))
    # at the characteristic speed the yaw gain is half the kinematic U/L
    v = hd.characteristic_speed_m_per_s(L, K)
    assert hd.yaw_rate_gain_per_s(v, L, K) == pytest.approx(v / L / 2)


def test_aligning_moments_shift_the_axle_forces():
    """Pneumatic trail: the ramp's yaw balance carries the tyres' aligning moments; the
    closed form's axle forces F_f (a - t) = F_r (b + t) give its gradient within 2 %,
    and leaving them out (the static loads) misses it."""
    t = 40.0
    f_f, f_r = hd.axle_lateral_forces_N_per_g(MASS, 1000 * A, 1000 * (L - A), t, t)
    cf, cr = 2 * 600.0 / hd.DEG, 2 * 800.0 / hd.DEG
    K = hd.understeer_gradient_rad_per_g(f_f, f_r, cf, cr)
    r = ramp_steer(_car(600.0, 800.0, trail_mm=t), MASS, U, L, AY)
    assert r.understeer_rad_per_g() == pytest.approx(K, rel=0.02)
    w_f, w_r = _loads()
    assert abs(r.understeer_rad_per_g() / hd.understeer_gradient_rad_per_g(
        w_f, w_r, cf, cr) - 1) > 0.05


def test_own_steer_and_compliance_steer_signs():
    """Axle steer per g (+ left) enters as −s_f + s_r: a rear that steers into the turn
    (left in a left turn) understeers; lateral-force toe compliance of a corner (toe-in
    under a force toward the centre) steers the axle left by k·F_a/2."""
    w_f, w_r = _loads()
    cf, cr = 2 * 700.0 / hd.DEG, 2 * 700.0 / hd.DEG
    s_r = 0.3 * hd.DEG                                   # rad per g
    K = hd.understeer_gradient_rad_per_g(w_f, w_r, cf, cr, steer_rear_rad_per_g=s_r)
    r = ramp_steer(_car(700.0, 700.0, steer_rad_per_g=(0.0, s_r)), MASS, U, L, AY)
    assert r.understeer_rad_per_g() == pytest.approx(K, rel=0.02)
    kc = dict(ZERO_KC, lateral_toe_deg_per_kN=-0.2)      # toe-out under a force inward
    s_f = hd.axle_compliance_steer_rad_per_g(w_f, -0.2, 0.0, 0.0)
    assert s_f < 0                                       # the front steers out: understeer
    K = hd.understeer_gradient_rad_per_g(w_f, w_r, cf, cr, steer_front_rad_per_g=s_f)
    wheels = _car(700.0, 700.0)
    wheels[:2] = [SteadyWheel(w.axle, w.side, w.x_m, w.y_m, w.tyre, kc, w.load_N,
                              w.angle_rad, w.camber_deg) for w in wheels[:2]]
    r = ramp_steer(wheels, MASS, U, L, AY)
    assert r.understeer_rad_per_g() == pytest.approx(K, rel=0.02)


def test_load_sensitivity_acts_at_second_order():
    """C(F0 ± Δ) sums to 2 C0 (1 − λ Δ²/F0): the gradient at a_y → 0 keeps the linear
    value, the transfer shows as the cubic term lltd_steer_cubic_rad (a tyre far from
    its grip limit and a fast run, so that the Magic Formula's own curvature and the
    track's slip difference r·y/U, which the loads' asymmetry also weighs, stay out)."""
    w_f, w_r = _loads()
    f0 = w_f / 2
    c0 = 700.0 / hd.DEG
    lam, d = 0.3, 900.0                                   # 1/kN, N per g on the front
    c = cornering_stiffness_N_per_rad
    assert c(700.0, f0 + 300, f0, lam) + c(700.0, f0 - 300, f0, lam) == pytest.approx(
        2 * c0 * (1 - lam * 0.3 ** 2 / (f0 / 1000)))
    fast = 300 / 3.6
    base = ramp_steer(_car(700.0, 700.0, mu=50.0), MASS, fast, L, AY)
    r = ramp_steer(_car(700.0, 700.0, transfer_N_per_g=(d, 0.0), lam=lam, mu=50.0), MASS,
                   fast, L, AY)
    assert abs(r.understeer_rad_per_g() - base.understeer_rad_per_g()) < 2e-3 * hd.DEG
    odd = np.column_stack([AY, AY ** 3, AY ** 5])
    cubic = np.linalg.lstsq(odd, r.steer_rad - base.steer_rad, rcond=None)[0][1]
    assert cubic == pytest.approx(hd.lltd_steer_cubic_rad(w_f, c0, lam, f0, d), rel=0.05)


def _axle(k_s, k_t, m_s, *, rc=0.0, m_u=0.0, track=1300.0, r=300.0, gain=0.0, c2=0.0):
    return roll.AxleRoll(k_s, k_t, m_s, m_u, track, rc, r, gain, 1.0, c2)


def test_roll_with_tyres_without_roll_centres_is_the_condensed_gradient():
    """No roll centre and no unsprung mass: the tyres carry only the elastic moment,
    and the roll is roll_gradient_deg_per_g on the series stiffnesses, the suspension
    its share K_a/K_s."""
    axles = {"front": _axle(300.0, 2500.0, 280.0), "rear": _axle(150.0, 2500.0, 270.0)}
    phi, phi_s, transfer = roll.roll_with_tyres(550.0, 400.0, axles)
    k = {a: roll.series_roll_stiffness(ax.stiffness_N_m_per_rad * hd.DEG,
                                       ax.tyre_N_m_per_rad * hd.DEG) for a, ax in axles.items()}
    assert phi == pytest.approx(roll.roll_gradient_deg_per_g(550.0, 400.0, sum(k.values())),
                                rel=1e-12)
    for a in axles:
        assert phi_s[a] == pytest.approx(k[a] / (300.0 if a == "front" else 150.0) * phi,
                                         rel=1e-12)
        assert transfer[a] == pytest.approx(k[a] * phi / 1.3, rel=1e-12)


def test_roll_of_a_swing_axle_against_its_exact_potential():
    """A swing axle in front view (both half-shafts pivoted at one point on the centre
    plane at the roll-centre height, rigid tyres, contacts pinned): the body turns
    about the pivot, the springs (wheel rate at the contacts, preloaded with the static
    load) and the weight in their exact trigonometric potential, minimised at small a_y;
    the statics' closed form gives the same slope, the static loads through the roll
    centre stabilising by g·m·h_rc."""
    from scipy.optimize import minimize

    m, h_s, h_rc, t, k_w = 500.0, 0.5, 0.12, 1.3, 30e3          # kg, m, m, m, N/m

    def potential(x, ay):
        phi, h = x
        z_r = t / 2 * np.sin(phi) - h * np.cos(phi) + h_rc      # body-frame travels
        z_l = -t / 2 * np.sin(phi) - h * np.cos(phi) + h_rc
        spring = m * G / 2 * (z_r + z_l) + k_w / 2 * (z_r ** 2 + z_l ** 2)
        return m * G * (h + (h_s - h_rc) * np.cos(phi) - ay * (h_s - h_rc) * np.sin(phi)) \
            + spring

    ay = 1e-3
    x = minimize(potential, [0.0, h_rc], args=(ay,), method="BFGS", tol=1e-14,
                 options={"gtol": 1e-12}).x
    k_s = k_w * t ** 2 / 2 * hd.DEG                                   # N m/deg
    # one axle as two identical halves of the car; the wheels' couples: none (c2 = 0,
    # the travel measured at the contact, no unsprung mass)
    axles = {a: _axle(k_s / 2, 1e12, m / 2, rc=1000 * h_rc, track=1000 * t)
             for a in ("front", "rear")}
    phi, phi_s, _ = roll.roll_with_tyres(m, 1000 * h_s, axles)
    assert phi == pytest.approx(np.degrees(x[0]) / ay, rel=5e-4)     # measured: 8e-5
    assert phi_s["front"] == pytest.approx(phi, rel=1e-9)
    arm = m * G * (h_s - h_rc)
    assert phi == pytest.approx(np.degrees(arm / (k_s / hd.DEG - arm + m * G * h_rc)),
                                rel=1e-6)
