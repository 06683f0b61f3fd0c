"""Full-vehicle ride model against independent references: decoupled closed forms in a
symmetric car, Newton–Euler equations written out here and integrated by scipy,
rigid-body steady state, the wheelbase delay, spectral vs time-domain RMS, finite
differences."""

from __future__ import annotations

import dataclasses
import math

import casadi as ca
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from suspopt.dynamics import road
from suspopt.dynamics.full_car import frequency_response as fr
from suspopt.dynamics.full_car import modal, model
from suspopt.dynamics.full_car import time_response as tr
from suspopt.dynamics.vehicle import AxleData, Seat, Vehicle
from suspopt.errors import InputError


def _car(body_kg, a_m, b_m, front, rear, seat=None, **kw):
    """The vehicle record of seed 003's way of giving a ride model: a body of
    ``body_kg`` (the sprung mass less the seat) with its CG ``a_m``/``b_m`` behind/ahead
    of the axles; the whole mass and its front share follow from it, the seat and the
    unsprung corners (written out here)."""
    L = a_m + b_m
    sprung = body_kg + (0.0 if seat is None else seat.mass_kg)
    mass = sprung + 2 * (front.unsprung_mass_kg + rear.unsprung_mass_kg)
    ff = (sprung * b_m / L + 2 * front.unsprung_mass_kg) / mass
    return Vehicle(mass, ff, 0.5, L, front, rear, seat=seat, **kw)


def _build(base, over):
    base = dict(base)
    for axle in ("front", "rear"):
        base[axle] = AxleData(**{**base[axle], **over.pop(axle, {})})
    base.update(over)
    return _car(**base)


def _symmetric(**over):
    axle = dict(track_m=1.5, wheel_rate_N_per_m=22e3, damping_N_s_per_m=1800.0,
                tyre_rate_N_per_m=200e3, unsprung_mass_kg=38.0, bar_N_m_per_rad=20e3)
    return _build(dict(body_kg=1200.0, pitch_inertia_kg_m2=1500.0, roll_inertia_kg_m2=420.0,
                       a_m=1.3, b_m=1.3, front=axle, rear=axle), over)


def _sedan(**over):
    return _build(dict(body_kg=1400.0, pitch_inertia_kg_m2=2100.0, roll_inertia_kg_m2=500.0,
                       a_m=1.2, b_m=1.5, driver_x_m=0.25, driver_y_m=0.37,
                       front=dict(track_m=1.55, wheel_rate_N_per_m=25e3,
                                  damping_N_s_per_m=2200.0, tyre_rate_N_per_m=220e3,
                                  unsprung_mass_kg=40.0, bar_N_m_per_rad=30e3,
                                  tyre_damping_N_s_per_m=100.0),
                       rear=dict(track_m=1.53, wheel_rate_N_per_m=28e3,
                                 damping_N_s_per_m=2000.0, tyre_rate_N_per_m=230e3,
                                 unsprung_mass_kg=35.0, bar_N_m_per_rad=10e3,
                                 tyre_damping_N_s_per_m=80.0)), over)


def _roots_2dof(m_body, m_u, k, c, kt):
    """Eigenvalues of the damped 2-DOF oscillator body–wheel–ground (written here)."""
    M = np.diag([m_body, m_u])
    C = np.array([[c, -c], [-c, c]])
    K = np.array([[k, -k], [-k, k + kt]])
    A = np.block([[np.zeros((2, 2)), np.eye(2)],
                  [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    lam = np.linalg.eigvals(A)
    return lam[lam.imag > 0]


def test_symmetric_car_modes_decouple_into_closed_forms():
    """a = b, equal axles and bars: heave is a quarter car with m_s/4 per corner, pitch
    one with I_yy/(4a²), roll one with I_xx/t² and the bar adding 2K_bar/t² to each
    corner's rate, and the warp of the wheels alone has ω² = (k + k_t + 2K_bar/t²)/m_u."""
    p = _symmetric()
    k, c, kt, mu = 22e3, 1800.0, 200e3, 38.0
    t, a, Kb = 1.5, 1.3, 20e3
    lam = np.concatenate([
        _roots_2dof(1200.0 / 4, mu, k, c, kt),
        _roots_2dof(1500.0 / (4 * a ** 2), mu, k, c, kt),
        _roots_2dof(420.0 / t ** 2, mu, k + 2 * Kb / t ** 2, c, kt),
        np.roots([mu, c, k + kt + 2 * Kb / t ** 2])[:1]])
    ref_fn = np.sort(np.abs(lam) / (2 * np.pi))
    ms = modal.modes(p)
    assert len(ms) == 7
    np.testing.assert_allclose([m.natural_frequency_hz for m in ms], ref_fn, rtol=1e-9)
    ref_zeta = (-lam.real / np.abs(lam))[np.argsort(np.abs(lam))]
    np.testing.assert_allclose([m.damping_ratio for m in ms], ref_zeta, rtol=1e-7)
    assert [m.kind for m in ms[:3]] == ["heave", "pitch", "roll"]
    # undamped frequencies of the same subsystems
    und = lambda mb, kk: np.sort(np.abs(np.sqrt(np.linalg.eigvals(np.linalg.solve(
        np.diag([mb, mu]), np.array([[kk, -kk], [-kk, kk + kt]]))))) / (2 * np.pi))
    assert modal.mode_of_kind(ms, "heave").undamped_frequency_hz == pytest.approx(
        und(300.0, k)[0], rel=1e-9)
    assert modal.mode_of_kind(ms, "roll").undamped_frequency_hz == pytest.approx(
        und(420.0 / t ** 2, k + 2 * Kb / t ** 2)[0], rel=1e-9)


def test_seat_on_a_held_body():
    """The 8th DOF: with the body practically immovable, the seat is a 1-DOF
    oscillator, f = √(k_p/m_p)/2π, ζ = c_p/(2√(k_p m_p))."""
    seat = Seat(mass_kg=85.0, stiffness_N_per_m=55e3, damping_N_s_per_m=900.0,
                   x_m=0.3, y_m=0.35)
    p = _symmetric(body_kg=1e9, pitch_inertia_kg_m2=1e9, roll_inertia_kg_m2=1e9,
                   seat=seat)
    m = modal.mode_of_kind(modal.modes(p), "seat")
    assert m.natural_frequency_hz == pytest.approx(math.sqrt(55e3 / 85.0) / (2 * math.pi),
                                                   rel=1e-6)
    assert m.damping_ratio == pytest.approx(900.0 / (2 * math.sqrt(55e3 * 85.0)), rel=1e-6)


def _newton_euler_rhs(p: Vehicle, road_fn, speed):
    """The equations of motion written force by force (seed 003 Eq. 1–18 in ISO 8855
    signs, plus the bars): P_i = k s_i + c ṡ_i (+ bar) pushes the body up at corner
    (x_i, y_i), s_i = z_wheel − (z − x_i θ + y_i φ); the tyre pushes the wheel up by
    k_t (r − z_w) + c_t (ṙ − ż_w); the seat spring pulls seat and body together."""
    body, a, b = p.body
    f, r = p.front, p.rear
    xs = [a, a, -b, -b]
    ys = [f.track_m / 2, -f.track_m / 2, r.track_m / 2, -r.track_m / 2]
    ks = [f.wheel_rate_N_per_m] * 2 + [r.wheel_rate_N_per_m] * 2
    cs = [f.damping_N_s_per_m] * 2 + [r.damping_N_s_per_m] * 2
    kts = [f.tyre_rate_N_per_m] * 2 + [r.tyre_rate_N_per_m] * 2
    cts = [f.tyre_damping_N_s_per_m] * 2 + [r.tyre_damping_N_s_per_m] * 2
    mws = [f.unsprung_mass_kg] * 2 + [r.unsprung_mass_kg] * 2
    bars = [(f.bar_N_m_per_rad, f.track_m), (r.bar_N_m_per_rad, r.track_m)]
    L = p.wheelbase_m
    n = model.n_dof(p)
    eps = 1e-7

    def rhs(t, y):
        q, v = y[:n], y[n:]
        z, th, ph = q[:3]
        zd, thd, phd = v[:3]
        xr = np.array([speed * t] * 2 + [speed * t - L] * 2)
        r = np.array([road_fn(x) for x in xr])
        rd = np.array([(road_fn(x + eps) - road_fn(x - eps)) / (2 * eps) * speed for x in xr])
        s = [q[3 + i] - (z - xs[i] * th + ys[i] * ph) for i in range(4)]
        sd = [v[3 + i] - (zd - xs[i] * thd + ys[i] * phd) for i in range(4)]
        P = [ks[i] * s[i] + cs[i] * sd[i] for i in range(4)]
        for axle, (Kb, tr) in enumerate(bars):
            fb = Kb / tr ** 2 * (s[2 * axle] - s[2 * axle + 1])
            P[2 * axle] += fb
            P[2 * axle + 1] -= fb
        acc = np.zeros(n)
        Fz, My, Mx = sum(P), -sum(xs[i] * P[i] for i in range(4)), sum(ys[i] * P[i] for i in range(4))
        if p.seat is not None:
            st = p.seat
            zb = z - st.x_m * th + st.y_m * ph
            zbd = zd - st.x_m * thd + st.y_m * phd
            Fp = st.stiffness_N_per_m * (q[7] - zb) + st.damping_N_s_per_m * (v[7] - zbd)
            acc[7] = -Fp / st.mass_kg
            Fz, My, Mx = Fz + Fp, My - st.x_m * Fp, Mx + st.y_m * Fp
        acc[0] = Fz / body
        acc[1] = My / p.pitch_inertia_kg_m2
        acc[2] = Mx / p.roll_inertia_kg_m2
        for i in range(4):
            tyre = kts[i] * (r[i] - q[3 + i]) + cts[i] * (rd[i] - v[3 + i])
            acc[3 + i] = (tyre - P[i]) / mws[i]
        return np.concatenate([v, acc])
    return rhs


@pytest.mark.parametrize("with_seat", [False, True])
def test_bump_run_matches_newton_euler_integrated_by_scipy(with_seat):
    """The exact-discretisation run over seed 003's bump (haversine: smooth enough for
    an adaptive integrator) against solve_ivp of the force-by-force equations, the
    rear road input delayed through the road function itself."""
    seat = Seat(80.0, 60e3, 800.0, 0.25, 0.37) if with_seat else None
    p = _sedan(seat=seat)
    bump = road.SpeedBump(shape="haversine", start_m=0.5)
    V = 30 / 3.6
    res = tr.bump_response(p, 30.0, bump, t_end_s=1.5, dt_max_s=5e-4)
    n = model.n_dof(p)
    sol = solve_ivp(_newton_euler_rhs(p, lambda x: float(bump(x)), V), (0, res.t_s[-1]),
                    np.zeros(2 * n), t_eval=res.t_s, rtol=1e-9, atol=1e-12, max_step=2e-3,
                    method="DOP853")
    q_ref = sol.y[:n].T
    scale = np.abs(q_ref).max(axis=0)
    np.testing.assert_allclose(res.q, q_ref, atol=2e-4 * scale.max())
    np.testing.assert_allclose(res.q[:, 1], q_ref[:, 1], atol=1e-3 * scale[1])
    # accelerations from the independent equations at the run's states
    rhs = _newton_euler_rhs(p, lambda x: float(bump(x)), V)
    for k in (400, 900, 1800):
        acc = rhs(res.t_s[k], sol.y[:, k])[n:]
        assert res.heave_acc_m_s2[k] == pytest.approx(acc[0], abs=2e-3 * res.peak("heave_acc_m_s2"))
        assert res.pitch_acc_rad_s2[k] == pytest.approx(acc[1], abs=2e-3 * res.peak("pitch_acc_rad_s2"))


def test_rear_input_is_the_front_input_delayed_by_the_wheelbase():
    """The road under each tyre on the run's grid: front at V·t, rear at V·t − L
    (evaluated independently here); the step fits L/V an integer number of times."""
    p = _sedan()
    V = 30 / 3.6
    bump = road.SpeedBump(start_m=2.0)
    dt, steps = tr.time_grid(V, p.wheelbase_m, 3.0, 1e-3)
    assert dt <= 1e-3 and dt * steps == pytest.approx(p.wheelbase_m / V, rel=1e-12)
    res = tr.bump_response(p, 30.0, bump, t_end_s=3.0)
    t = res.t_s
    np.testing.assert_allclose(res.road_m[:, 0], bump(V * t), atol=1e-15)
    np.testing.assert_allclose(res.road_m[:, 2], bump(V * t - p.wheelbase_m), atol=1e-12)
    first = lambda col: t[np.argmax(res.road_m[:, col] > 0)]
    assert first(2) - first(0) == pytest.approx(p.wheelbase_m / V, abs=dt)
    # symmetric bump across the road and a car symmetric left/right in all but the
    # driver: the two sides travel the same
    np.testing.assert_allclose(res.travel_m[:, 0], res.travel_m[:, 1], atol=1e-9)


def test_raised_road_is_a_rigid_translation():
    """Steady state: a road raised by h under all four wheels (a ramp then a plateau)
    leaves the car raised by h with no pitch, roll, travel or dynamic tyre load (no
    element is strained by a rigid translation)."""
    p = _sedan(seat=Seat(80.0, 60e3, 800.0, 0.25, 0.37))
    h = 0.05
    ramp = lambda x: h * np.clip(np.asarray(x) / 3.0, 0.0, 1.0)
    res = tr.ride_response(p, 10.0, ramp, t_end_s=12.0, dt_max_s=2e-3)
    end = res.q[-1]
    np.testing.assert_allclose(end[[0, 3, 4, 5, 6, 7]], h, atol=1e-6)
    np.testing.assert_allclose(end[1:3], 0.0, atol=1e-6)
    np.testing.assert_allclose(res.travel_m[-1], 0.0, atol=1e-6)
    np.testing.assert_allclose(res.tyre_load_N[-1], 0.0, atol=1e-2)


def test_undamped_free_vibration_conserves_energy():
    """With no damping, the exact discretisation keeps ½q̇ᵀMq̇ + ½qᵀKq constant over a
    free vibration from a displaced start (a discretisation that is not exact drifts)."""
    from suspopt.dynamics import lti
    undamped = dict(damping_N_s_per_m=0.0, tyre_damping_N_s_per_m=0.0)
    p = _sedan(front=undamped, rear=dict(undamped), seat=Seat(80.0, 60e3, 0.0, 0.25, 0.37))
    A, B, Cy, Dy = tr.state_space(p)
    M, _, K, _, _ = (np.array(X) for X in model.matrices(p))
    n = model.n_dof(p)
    x0 = np.zeros(2 * n)
    x0[:n] = [0.03, 0.01, -0.02, 0.005, -0.004, 0.002, 0.001, 0.02]
    x, _ = lti.simulate(A, B, Cy, Dy, np.zeros((5001, 8)), 2e-3, x0=x0)
    E = 0.5 * np.einsum("ki,ij,kj->k", x[:, n:], M, x[:, n:]) + \
        0.5 * np.einsum("ki,ij,kj->k", x[:, :n], K, x[:, :n])
    assert np.ptp(E) < 1e-9 * E[0]
    assert E[0] == pytest.approx(0.5 * x0[:n] @ K @ x0[:n])


@pytest.mark.parametrize("f0", [1.7, 9.0])
def test_track_frf_is_the_steady_state_response_to_a_sine_road(f0):
    """A sinusoidal left track (right flat): after the transient every output is
    Re(H·A e^{iωt}) with H of track_frf, the rear tyre seeing the front's road L/V later
    (a delay of the wrong sign, or none, changes amplitude and phase)."""
    p = _sedan(seat=Seat(80.0, 60e3, 800.0, 0.25, 0.37))
    V, A = 15.0, 0.01
    sine = road.RandomRoad(np.array([f0 / V]), np.array([A]), np.array([0.0]))
    flat = lambda x: np.zeros_like(np.asarray(x, dtype=float))
    res = tr.ride_response(p, V, sine, flat, t_end_s=14.0, dt_max_s=5e-4)
    H = fr.track_frf(p, V, [f0], "left")
    t = res.t_s
    keep = t >= t[-1] - math.floor(6.0 * f0) / f0          # whole periods after 8 s
    w = 2 * np.pi * f0
    basis = np.column_stack([np.cos(w * t[keep]), -np.sin(w * t[keep])])

    def amplitude(y):                                       # y ≈ Re(Y e^{iωt})
        a, b = np.linalg.lstsq(basis, y[keep], rcond=None)[0]
        return complex(a, b)

    runs = {"heave_acceleration": res.heave_acc_m_s2, "pitch_acceleration": res.pitch_acc_rad_s2,
            "roll_acceleration": res.roll_acc_rad_s2, "driver_acceleration": res.driver_acc_m_s2,
            "travel_fl": res.travel_m[:, 0], "travel_rl": res.travel_m[:, 2],
            "travel_rr": res.travel_m[:, 3], "tyre_load_rl": res.tyre_load_N[:, 2],
            "tyre_load_fr": res.tyre_load_N[:, 1]}
    for key, y in runs.items():
        h = complex(float(H[key][0]), float(H[key][1])) * A
        assert abs(amplitude(y) - h) < 5e-4 * abs(h), key   # FOH: (ω dt)²/12 ≈ 7e-5 at 9 Hz


def test_spectral_rms_matches_a_random_road_run():
    """The frequency-domain RMS (rear input e^{−iωτ} of the front, independent left and
    right tracks) against a time-domain run over seeded ISO 8608 class-C tracks
    at 60 km/h: the realisation's phase cross-terms leave an error of a few per cent
    over 80 s (seeds 1, 2, 3, 11: all within 4.7 %), 8 % allowed."""
    p = _sedan()
    V = 60 / 3.6
    gd = road.road_class_gd_n0("C")
    band = (0.05, 2.83)
    f = np.geomspace(band[0] * V, band[1] * V, 300)
    spec = fr.spectral_rms(p, V, gd, f)
    run = tr.random_road_response(p, 60.0, gd, seed=11, t_end_s=80.0, dt_max_s=2e-3,
                                  band=band, comfort_skip_s=5.0)
    k0 = np.searchsorted(run.t_s, 5.0)
    rms = lambda v: np.sqrt(np.mean(v[k0:] ** 2, axis=0))
    assert run.driver_aw_m_s2 == pytest.approx(spec["driver_aw"], rel=0.08)
    assert rms(run.heave_acc_m_s2) == pytest.approx(spec["heave_acceleration"], rel=0.08)
    assert rms(run.pitch_acc_rad_s2) == pytest.approx(spec["pitch_acceleration"], rel=0.08)
    assert rms(run.roll_acc_rad_s2) == pytest.approx(spec["roll_acceleration"], rel=0.08)
    np.testing.assert_allclose(rms(run.travel_m), spec["travel"], rtol=0.08)
    np.testing.assert_allclose(rms(run.tyre_load_N), spec["tyre_load"], rtol=0.08)


def test_identical_tracks_do_not_roll_a_symmetric_car():
    """Identical left and right tracks excite no roll of a left–right symmetric car,
    in the spectrum and in the time domain; each side then carries the same travel."""
    p = _sedan(driver_y_m=0.0)
    V = 15.0
    gd = road.road_class_gd_n0("B")
    f = np.geomspace(0.05 * V, 2.83 * V, 120)
    spec = fr.spectral_rms(p, V, gd, f, identical_tracks=True)
    assert spec["roll_acceleration"] < 1e-9 * spec["pitch_acceleration"]
    run = tr.random_road_response(p, V * 3.6, gd, seed=2, t_end_s=5.0, identical_tracks=True)
    assert np.abs(run.roll_acc_rad_s2).max() < 1e-9 * np.abs(run.pitch_acc_rad_s2).max()
    np.testing.assert_allclose(spec["travel"][0], spec["travel"][1], rtol=1e-9)


def test_spectral_rms_derivatives_match_finite_differences():
    """The full-car spectral RMS is a CasADi expression of the parameters: exact
    derivatives in the front wheel rate and the rear bar against central differences."""
    kf, kb = ca.MX.sym("kf"), ca.MX.sym("kb")         # MX: the NLP usage (one mapped call)
    V = 20.0
    f = np.geomspace(0.5, 30.0, 40)
    ps = _sedan(front=dict(wheel_rate_N_per_m=kf), rear=dict(bar_N_m_per_rad=kb))
    r = fr.spectral_rms(ps, V, 64e-6, f)
    out = ca.vertcat(r["driver_aw"], r["roll_acceleration"], r["travel"][0], r["tyre_load"][3])
    x = ca.vertcat(kf, kb)
    F = ca.Function("F", [x], [out, ca.jacobian(out, x)])
    x0 = np.array([25e3, 10e3])
    J = np.array(F(x0)[1])
    for j, h in enumerate((5.0, 5.0)):
        e = np.zeros(2); e[j] = h
        fd = (np.array(F(x0 + e)[0]) - np.array(F(x0 - e)[0])).ravel() / (2 * h)
        np.testing.assert_allclose(J[:, j], fd, rtol=1e-5, atol=1e-12)
    # and the symbolic expression evaluates to the numeric call's values
    num = fr.spectral_rms(_sedan(), V, 64e-6, f)
    assert float(F(x0)[0][0]) == pytest.approx(num["driver_aw"], rel=1e-10)


def test_matrices_are_symmetric_and_bar_enters_roll_only():
    """M, C, K symmetric; a bar adds K_bar to the roll stiffness of the held-wheel body
    (the axle's roll stiffness by definition) and nothing to heave or pitch."""
    p0, p1 = _sedan(front=dict(bar_N_m_per_rad=0.0)), _sedan()
    M, C, K, Bk, Bc = (np.array(X) for X in model.matrices(p1))
    for X in (M, C, K):
        np.testing.assert_allclose(X, X.T, atol=1e-9)
    dK = np.array(model.matrices(p1)[2]) - np.array(model.matrices(p0)[2])
    assert dK[2, 2] == pytest.approx(30e3, rel=1e-12)
    assert dK[0, 0] == dK[1, 1] == 0.0
    # roll stiffness with the wheels held: springs k t²/2 per axle plus the bars
    Kphi = 25e3 * 1.55 ** 2 / 2 + 28e3 * 1.53 ** 2 / 2 + 30e3 + 10e3
    assert K[2, 2] == pytest.approx(Kphi, rel=1e-12)


def test_flat_ride_check():
    """Olley's rules on two designs; with a = b, equal axles and I_yy = m a b
    (dynamic index 1) heave and pitch share their frequency."""
    good = modal.flat_ride_check(_sedan())
    assert good.rear_to_front == pytest.approx(good.rear_ride_hz / good.front_ride_hz)
    assert good.checks["rear_stiffer"] and good.checks["rear_to_front_in_range"]
    bad = modal.flat_ride_check(_sedan(front=dict(wheel_rate_N_per_m=40e3)))
    assert not bad.checks["rear_stiffer"]
    assert bad.dynamic_index == pytest.approx(2100.0 / (1400.0 * 1.2 * 1.5))
    di1 = modal.flat_ride_check(_symmetric(pitch_inertia_kg_m2=1200.0 * 1.3 * 1.3,
                                        roll_inertia_kg_m2=300.0), max_frequency_hz=1.3)
    assert di1.dynamic_index == pytest.approx(1.0)
    assert di1.pitch_to_heave == pytest.approx(1.0, abs=1e-6)
    assert di1.checks["pitch_heave_close"]
    # front corner sprung mass m b/L/2 as a quarter car (quadratic in ω² written here)
    ms, mu, k, kt = 1400 * 1.5 / 2.7 / 2, 40.0, 25e3, 220e3
    b = ms * (k + kt) + mu * k
    w2 = (b - math.sqrt(b * b - 4 * ms * mu * k * kt)) / (2 * ms * mu)
    assert modal.flat_ride_check(_sedan()).front_ride_hz == pytest.approx(
        math.sqrt(w2) / (2 * math.pi), rel=1e-12)


def test_vehicle_record_from_study_units():
    """Study units (mm, N/mm, N·m/deg) to the record's SI fields by name, written out
    here; the body from the sprung axle loads (775 kg, 50 % front, unsprung 30 / 25 kg
    per corner: sprung 665 kg, front sprung axle 327.5 kg, so a = 2.35·337.5/665 m)."""
    front = AxleData.from_study_units(track_mm=1300.0, unsprung_mass_kg=30.0,
                                      wheel_rate_N_per_mm=13.46, tyre_rate_N_per_mm=200.0,
                                      damping_N_s_per_m=820.0, bar_N_m_per_deg=75.0)
    rear = AxleData.from_study_units(track_mm=1300.0, unsprung_mass_kg=25.0,
                                     wheel_rate_N_per_mm=18.57, tyre_rate_N_per_mm=200.0,
                                     damping_N_s_per_m=1076.0)
    v = Vehicle.from_study_units(mass_kg=775.0, front_fraction=0.5, cg_height_mm=350.0,
                                 wheelbase_mm=2350.0, front=front, rear=rear,
                                 roll_inertia_kg_m2=250.0, pitch_inertia_kg_m2=900.0)
    assert (v.cg_height_m, v.wheelbase_m, front.track_m) == (0.35, 2.35, 1.3)
    assert front.wheel_rate_N_per_m == pytest.approx(13460.0, rel=1e-15)
    assert front.bar_N_m_per_rad == pytest.approx(75.0 * 180 / math.pi, rel=1e-15)
    assert rear.bar_N_m_per_rad == 0.0 and front.damping_N_s_per_m == 820.0
    body, a, b = v.body
    assert body == pytest.approx(665.0)
    assert a == pytest.approx(2.35 * 337.5 / 665.0)
    assert a + b == pytest.approx(2.35)
    # the model's roll stiffness with the wheels held is the study's per-degree figure
    K = np.array(model.matrices(v)[2])
    Kphi_deg = (13460.0 + 18570.0) * 1.3 ** 2 / 2 * math.pi / 180 + 75.0
    assert K[2, 2] * math.pi / 180 == pytest.approx(Kphi_deg, rel=1e-12)
    # the stop reads the same record: each axle's ride rate is wheel and tyre in series
    assert front.ride_rate_N_per_m == pytest.approx(13460.0 * 200e3 / 213460.0, rel=1e-12)
    with pytest.raises(InputError, match="inertia"):
        modal.modes(dataclasses.replace(v, roll_inertia_kg_m2=None))


def test_bad_parameters_are_refused():
    with pytest.raises(InputError, match="no sprung body"):
        modal.modes(_sedan(body_kg=-1.0))
    heavy = _sedan()          # 858 kg on the front axle: 900 kg of unsprung corners
    with pytest.raises(InputError, match="outside the axles"):
        modal.modes(dataclasses.replace(heavy, front=dataclasses.replace(
            heavy.front, unsprung_mass_kg=450.0)))
    with pytest.raises(InputError, match="front.bar_N_m_per_rad"):
        modal.modes(_sedan(front=dict(bar_N_m_per_rad=-5.0)))
    with pytest.raises(InputError, match="seat.mass_kg"):
        modal.modes(_sedan(seat=Seat(0.0, 1e4, 100.0, 0.0, 0.0)))
    with pytest.raises(InputError, match="driver_x_m"):
        modal.modes(_sedan(driver_x_m=float("nan")))
    with pytest.raises(InputError, match="positive"):
        tr.bump_response(_sedan(), speed_kmh=0.0)
    assert model.check(_sedan(front=dict(damping_N_s_per_m=0.0)))
