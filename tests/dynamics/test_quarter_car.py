"""Quarter car against independent references: seed 000's closed-form transmissibility
(written out here from the course slides), seed 002's 2-DOF example, seed 001's Eq. 19
and Table 21, a time-domain run on the same random road, finite differences."""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest

from suspopt.dynamics import lti, quarter_car as qc, road

# seed 001 front corner (Table 20): wheel rate 13.46 N/mm, sprung 157 kg, unsprung 18 kg,
# tyre 200 N/mm
MS, MU, K, KT = 157.0, 18.0, 13460.0, 200e3


def _mag(pair):
    return np.hypot(lti.numeric(pair[0]), lti.numeric(pair[1]))


def test_1dof_transmissibility_matches_seed000():
    """Seed 000: |z0/h0| = √((K² + c²ω²)/((K − mω²)² + c²ω²)),
    Φ = arctan(−c m ω³ / (K(K − mω²) + c²ω²))."""
    m, k, c = 400.0, 20e3, 1500.0
    w = np.linspace(0.5, 60.0, 200)
    H = qc.frf_1dof(w, m, k, c)["body_displacement"]
    ref = np.sqrt((k ** 2 + c ** 2 * w ** 2) / ((k - m * w ** 2) ** 2 + c ** 2 * w ** 2))
    np.testing.assert_allclose(_mag(H), ref, rtol=1e-12)
    phase = np.arctan2(lti.numeric(H[1]), lti.numeric(H[0]))
    ref_phase = np.arctan2(-c * m * w ** 3, k * (k - m * w ** 2) + c ** 2 * w ** 2)
    np.testing.assert_allclose(phase, ref_phase, atol=1e-12)
    # acceleration is −ω² times displacement; the ground force is m·z''
    np.testing.assert_allclose(_mag(qc.frf_1dof(w, m, k, c)["body_acceleration"]),
                               w ** 2 * ref, rtol=1e-12)
    np.testing.assert_allclose(_mag(qc.frf_1dof(w, m, k, c)["tyre_load"]),
                               m * w ** 2 * ref, rtol=1e-12)


def test_2dof_transmissibility_matches_seed000():
    """Seed 000, 2-DOF (tyre damping 0): with f(ω) = m_s m_u ω⁴ − [P m_s + K(m_s + m_u)]ω²
    + K P and g(ω) = (m_s + m_u)ω² − P,
    |z_s0/h0| = P √((K² + c²ω²)/(f² + c²ω²g²)),
    |z_u0/h0| = P √((K − m_s ω²)² + c²ω²)/(f² + c²ω²g²)),
    |F_z0/h0| = P ω² √(([K(m_s + m_u) − m_s m_u ω²]² + c²(m_s + m_u)²ω²)/(f² + c²ω²g²)).
    The slide prints c²(m_s + m_u)ω² in the last numerator; it is dimensionally
    inconsistent, and F = ω²(m_s z_s + m_u z_u) gives the square used here."""
    c = 1100.0
    w = np.linspace(0.3, 150.0, 400)
    P = KT
    f = MS * MU * w ** 4 - (P * MS + K * (MS + MU)) * w ** 2 + K * P
    g = (MS + MU) * w ** 2 - P
    den = f ** 2 + c ** 2 * w ** 2 * g ** 2
    zs = P * np.sqrt((K ** 2 + c ** 2 * w ** 2) / den)
    zu = P * np.sqrt(((K - MS * w ** 2) ** 2 + c ** 2 * w ** 2) / den)
    Fz = P * w ** 2 * np.sqrt(((K * (MS + MU) - MS * MU * w ** 2) ** 2
                               + c ** 2 * (MS + MU) ** 2 * w ** 2) / den)
    H = qc.frf_2dof(w, MS, MU, K, c, KT)
    np.testing.assert_allclose(_mag(H["body_displacement"]), zs, rtol=1e-10)
    np.testing.assert_allclose(_mag(H["wheel_displacement"]), zu, rtol=1e-10)
    np.testing.assert_allclose(_mag(H["tyre_load"]), Fz, rtol=1e-9)
    np.testing.assert_allclose(_mag(H["body_acceleration"]), w ** 2 * zs, rtol=1e-10)
    # per unit road velocity: divided by ω in magnitude
    Hv = qc.frf_2dof(w, MS, MU, K, c, KT, per="velocity")
    np.testing.assert_allclose(_mag(Hv["body_displacement"]), zs / w, rtol=1e-10)


def test_2dof_steady_state_and_travel():
    """ω → 0: the car follows the road (z_s/h → 1), no travel, no dynamic load; at any
    ω the travel is z_u − z_s of the two displacement responses (second check by the
    complex FRFs of a direct numpy solve of the seed-000 matrix equation)."""
    c, ct = 1000.0, 150.0
    H = qc.frf_2dof_complex([1e-4], MS, MU, K, c, KT, ct)
    assert abs(H["body_displacement"][0] - 1) < 1e-6
    assert abs(H["suspension_travel"][0]) < 1e-6
    assert abs(H["tyre_load"][0]) < 1e-3
    f = np.array([0.7, 1.4, 5.0, 13.0, 40.0])
    H = qc.frf_2dof_complex(f, MS, MU, K, c, KT, ct)
    for i, wi in enumerate(2 * np.pi * f):
        D = np.array([[K - MS * wi ** 2 + 1j * wi * c, -K - 1j * wi * c],
                      [-K - 1j * wi * c, K + KT - MU * wi ** 2 + 1j * wi * (c + ct)]])
        zs, zu = np.linalg.solve(D, [0.0, KT + 1j * wi * ct])
        assert H["body_displacement"][i] == pytest.approx(zs, rel=1e-10)
        assert H["suspension_travel"][i] == pytest.approx(zu - zs, rel=1e-10)
        assert H["tyre_load"][i] == pytest.approx((KT + 1j * wi * ct) * (1 - zu), rel=1e-10)


def test_seed002_eigenfrequencies():
    """Seed 002 Table 1: M_s 475 kg, M_u 70 kg, K_s 80 kN/m, K_p 300 kN/m. The issue
    quotes ≈ 1.83 Hz and 11.8 Hz; independently, the eigenvalues of the thesis's
    matrices (2.3) M⁻¹K."""
    fb, fh = qc.two_dof_natural_frequencies_hz(475.0, 70.0, 80e3, 300e3)
    assert fb == pytest.approx(1.83, abs=0.005)
    assert fh == pytest.approx(11.8, abs=0.05)
    M = np.diag([475.0, 70.0])
    Kmat = np.array([[80e3, -80e3], [-80e3, 380e3]])
    ref = np.sqrt(np.sort(np.linalg.eigvals(np.linalg.solve(M, Kmat)).real)) / (2 * np.pi)
    np.testing.assert_allclose([fb, fh], ref, rtol=1e-12)


def test_damped_modes_against_limits():
    """Body mode of the 2-DOF car with a rigid tyre is the 1-DOF oscillator:
    f = √(k/m_s)/2π, ζ = c/(2√(k m_s)); the wheel hop of a body held still is
    √((k + k_t)/m_u)/2π with ζ = c/(2√((k + k_t) m_u))."""
    c = 900.0
    (fb, zb), _ = qc.two_dof_modes(MS, MU, K, c, 1e13)
    assert fb == pytest.approx(math.sqrt(K / MS) / (2 * math.pi), rel=1e-5)
    assert zb == pytest.approx(c / (2 * math.sqrt(K * MS)), rel=1e-5)
    _, (fh, zh) = qc.two_dof_modes(1e10, MU, K, c, KT)
    assert fh == pytest.approx(math.sqrt((K + KT) / MU) / (2 * math.pi), rel=1e-6)
    assert zh == pytest.approx(c / (2 * math.sqrt((K + KT) * MU)), rel=1e-6)
    # undamped: the closed-form frequencies
    (f1, z1), (f2, z2) = qc.two_dof_modes(475.0, 70.0, 80e3, 0.0, 300e3)
    assert (f1, f2) == pytest.approx(qc.two_dof_natural_frequencies_hz(475.0, 70.0, 80e3,
                                                                       300e3), rel=1e-10)
    assert z1 == pytest.approx(0.0, abs=1e-12) and z2 == pytest.approx(0.0, abs=1e-12)


def test_optimal_damping_seed_values():
    """Seed 001 Eq. 19 with K_wheel 13.46 N/mm, m_s 157 kg, K_tire 200 N/mm: 1094.9 N·s/m
    (digest, recomputed by hand: √(13460·157/2)·√(226920/200000)); seed 000's 1-DOF
    c_opt = c_cr/(2√2); seed 001 Table 21: C_shk = C_wheel/MR² = 0.82/0.540² = 2.81 and
    1.08/0.639² = 2.64 N·s/mm."""
    assert qc.optimal_damping_2dof(K, MS, KT) == pytest.approx(1094.9, abs=0.1)
    assert qc.optimal_damping_1dof(K, MS) == pytest.approx(
        2 * math.sqrt(K * MS) / (2 * math.sqrt(2)), rel=1e-14)
    assert qc.damper_rate_from_wheel(0.82, 0.540) == pytest.approx(2.81, abs=0.005)
    assert qc.damper_rate_from_wheel(1.08, 0.639) == pytest.approx(2.64, abs=0.01)
    # the 2-DOF optimum tends to the 1-DOF one for a rigid tyre
    assert qc.optimal_damping_2dof(K, MS, 1e12) == pytest.approx(
        qc.optimal_damping_1dof(K, MS), rel=1e-6)


def test_spectral_rms_matches_time_domain_on_the_same_road():
    """RMS from ∫|H|²G df against a time-domain run of the same model over a seeded ISO
    8608 class-C realisation at 60 km/h (state space of the seed-000 matrices, exact
    discretisation). The realisation has deterministic amplitudes and random phases, so
    its error is that of the phase cross-terms not averaging out over the run (seeds
    1–8 over 240 s: within 0.4–1.2 %) and of the discrete spectrum: 3 % on 120 s."""
    V = 60 / 3.6
    gd = road.road_class_gd_n0("C")
    c = 1100.0
    band = (0.05, 2.83)
    f = qc.spectral_grid_hz(V, band, 600)
    spec = qc.quarter_car_spectral_rms(MS, MU, K, c, KT, V, gd, f)

    rr = road.RandomRoad.iso8608(gd, seed=7, band=band, per_decade=150)
    run = qc.time_response(MS, MU, K, c, KT, rr, V, 120.0, dt_s=2e-3, skip_s=10.0)
    skip = int(10 / 2e-3)
    rms = lambda v: float(np.sqrt(np.mean(v[skip:] ** 2)))
    assert rms(run["body_acceleration"]) == pytest.approx(spec["body_acceleration"], rel=0.03)
    assert rms(run["suspension_travel"]) == pytest.approx(spec["suspension_travel"], rel=0.03)
    assert rms(run["tyre_load"]) == pytest.approx(spec["tyre_load"], rel=0.03)
    assert run["weighted_rms"] == pytest.approx(spec["weighted_body_acceleration"], rel=0.03)


def test_time_response_against_a_direct_integration():
    """The quarter car's run over seed 003's bump (haversine) against scipy solve_ivp
    of the seed-002 equations (2.1) written out here, with a tyre damper too."""
    from scipy.integrate import solve_ivp
    c, ct, V = 1100.0, 120.0, 30 / 3.6
    bump = road.SpeedBump(shape="haversine", start_m=0.5)
    run = qc.time_response(MS, MU, K, c, KT, bump, V, 1.2, dt_s=5e-4, c_t=ct)
    eps = 1e-7

    def rhs(t, y):
        zs, zu, vs, vu = y
        h = float(bump(V * t))
        hd = float(bump(V * t + V * eps) - bump(V * t - V * eps)) / (2 * eps)
        fs = K * (zs - zu) + c * (vs - vu)
        return [vs, vu, -fs / MS, (fs - KT * (zu - h) - ct * (vu - hd)) / MU]

    sol = solve_ivp(rhs, (0.0, run["t_s"][-1]), [0, 0, 0, 0], t_eval=run["t_s"],
                    rtol=1e-10, atol=1e-13, max_step=1e-3, method="DOP853")
    zs, zu, vs, vu = sol.y
    acc = np.array([rhs(t, y)[2] for t, y in zip(sol.t, sol.y.T)])
    peak = np.abs(acc).max()
    np.testing.assert_allclose(run["body_acceleration"], acc, atol=1e-3 * peak)
    np.testing.assert_allclose(run["suspension_travel"], zu - zs,
                               atol=1e-3 * np.abs(zu - zs).max())


def test_spectral_rms_function_derivatives_match_finite_differences():
    """The compiled spectral RMS is one CasADi expression; its exact gradient in the
    wheel rate and the damping agrees with central differences."""
    V = 25.0
    f = tuple(qc.spectral_grid_hz(V, points=200))
    F = qc.spectral_rms_function(f)
    k, c = ca.SX.sym("k"), ca.SX.sym("c")
    out = ca.vertcat(*F(MS, MU, k, c, KT, 0.0, V, 256e-6))
    J = ca.Function("J", [k, c], [ca.jacobian(out, ca.vertcat(k, c))])
    val = ca.Function("v", [k, c], [out])
    k0, c0 = 15e3, 1200.0
    Jx = np.array(J(k0, c0))
    for j, (dk, dc) in enumerate(((1.0, 0.0), (0.0, 0.05))):
        fd = (np.array(val(k0 + dk, c0 + dc)) - np.array(val(k0 - dk, c0 - dc))) / (2 * (dk + dc))
        np.testing.assert_allclose(Jx[:, j:j + 1], fd, rtol=1e-5)
    # the closed forms too: optimal damping in k, natural frequency in k
    ks = ca.SX.sym("k")
    for expr, fn in ((qc.optimal_damping_2dof(ks, MS, KT),
                      lambda v: qc.optimal_damping_2dof(v, MS, KT)),
                     (qc.two_dof_natural_frequencies_hz(MS, MU, ks, KT)[0],
                      lambda v: qc.two_dof_natural_frequencies_hz(MS, MU, v, KT)[0])):
        d = float(ca.Function("d", [ks], [ca.jacobian(expr, ks)])(K))
        assert d == pytest.approx((fn(K + 1.0) - fn(K - 1.0)) / 2.0, rel=1e-6)


def test_spectral_rms_numeric_and_symbolic_agree():
    """One expression serves both: float inputs give the value the compiled Function
    gives."""
    V = 20.0
    f = qc.spectral_grid_hz(V, points=150)
    direct = qc.quarter_car_spectral_rms(MS, MU, K, 1000.0, KT, V, 64e-6, f)
    F = qc.spectral_rms_function(tuple(f))
    vals = [float(v) for v in F(MS, MU, K, 1000.0, KT, 0.0, V, 64e-6)]
    assert vals == pytest.approx([direct["body_acceleration"],
                                  direct["weighted_body_acceleration"],
                                  direct["suspension_travel"], direct["tyre_load"]],
                                 rel=1e-12)


def test_rms_scales_with_road_roughness():
    """RMS responses scale with √G_d(n0): class D (4× the PSD of C) doubles them."""
    V = 20.0
    f = qc.spectral_grid_hz(V, points=150)
    rc = qc.quarter_car_spectral_rms(MS, MU, K, 1000.0, KT, V, road.road_class_gd_n0("C"), f)
    rd = qc.quarter_car_spectral_rms(MS, MU, K, 1000.0, KT, V, road.road_class_gd_n0("D"), f)
    for key in rc:
        assert rd[key] == pytest.approx(2 * rc[key], rel=1e-12)


def test_bad_per_is_refused():
    from suspopt.errors import InputError
    with pytest.raises(InputError, match="per"):
        qc.frf_2dof([1.0], MS, MU, K, 1000.0, KT, per="acceleration")
