"""Brake balance, braking distance, MFDD and brake sizing against the seeds' closed
forms and published numbers, second formulations (brute-force searches, scipy
integrations) and finite differences of the exact CasADi derivatives."""

import math

import casadi as ca
import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from suspopt.dynamics import brake_balance as bb
from suspopt.dynamics import brake_sizing as bs
from suspopt.dynamics import braking_distance as bd

G = 9.80665            # the project's standard gravity (the seeds round it to 9.81)
# seed 001 minicar: a = b = 1175 mm, h = 350 mm, L = 2350 mm
FF, H, L = 0.5, 0.35, 2.35


# -- seed 000 "Braking - ideal case" ------------------------------------------------------
@pytest.mark.parametrize("mu", [0.3, 0.8, 1.2])
def test_ideal_stop_time_and_distance(mu):
    V1, V2 = 30.0, 12.0
    a = mu * G
    assert float(bd.stopping_distance(V1, a)) == pytest.approx(V1 ** 2 / (2 * mu * G))
    assert float(bd.time_to_speed(V1, 0.0, a)) == pytest.approx(V1 / (mu * G))
    assert float(bd.distance_to_speed(V1, V2, a)) == pytest.approx(
        (V1 ** 2 - V2 ** 2) / (2 * mu * G))
    assert float(bd.time_to_speed(V1, V2, a)) == pytest.approx((V1 - V2) / (mu * G))


@pytest.mark.parametrize("mu,grade_pct", [(0.8, 0.0), (1.0, 0.0), (0.5, 8.0), (0.9, -6.0)])
def test_ideal_tyre_forces(mu, grade_pct):
    """Seed 000: F_x1 = μ·m·g/l·[b·cos α - h·sin α + h·μ_x ...] written with V̇ = -(μ cos
    α + sin α)·g; on the level F_x1 = μ·m·g·(b + h·μ)/l, F_x2 = μ·m·g·(a - h·μ)/l."""
    m = 700.0
    al = math.atan(grade_pct / 100)
    a_, b_ = (1 - FF) * L, FF * L
    j = mu * math.cos(al) + math.sin(al)
    f1 = mu * m * G * (b_ * math.cos(al) - H * math.sin(al) + H * j) / L
    f2 = mu * m * G * (a_ * math.cos(al) + H * math.sin(al) - H * j) / L
    got = bb.ideal_forces(m, mu, FF, H, L, math.atan(grade_pct / 100))
    assert float(got[0]) == pytest.approx(f1) and float(got[1]) == pytest.approx(f2)
    if grade_pct == 0:
        assert f1 == pytest.approx(mu * m * G * (b_ + H * mu) / L)
    # the vehicle's balance: tyre forces decelerate it at j less the grade
    assert f1 + f2 == pytest.approx(m * G * (j - math.sin(al)))
    # both axles at μ: the ideal share is (b + h μ)/L on any grade
    assert f1 / (f1 + f2) == pytest.approx(float(bb.ideal_front_share(mu, FF, H, L)))


def test_ideal_parabola():
    """Seed 000's parabola (F1 + F2)² + m·g·cos²α·(F1·a/h - F2·b/h) = 0 holds at the ideal
    forces for every μ, and not off it."""
    m = 625.0
    for mu in np.linspace(0.1, 1.4, 8):
        f1, f2 = (float(f) for f in bb.ideal_forces(m, mu, FF, H, L))
        r = float(bb.ideal_parabola_residual(f1, f2, m, FF, H, L))
        assert abs(r) < 1e-9 * (f1 + f2) ** 2
        # seed 001 Eq. 27 with positive forces: (F1 + F2)² - m g (F1 a/h - F2 b/h) = 0
        a_, b_ = (1 - FF) * L, FF * L
        assert (f1 + f2) ** 2 - m * G * (f1 * a_ / H - f2 * b_ / H) == pytest.approx(
            0.0, abs=1e-6 * (f1 + f2) ** 2)
        off = float(bb.ideal_parabola_residual(1.1 * f1, f2, m, FF, H, L))
        assert abs(off) > 1e-3 * f1 ** 2


def test_seed001_ideal_distribution():
    """Seed 001 §5.4 / Table 31: 65 % front, bias 1.84 (exact 1.848) at 1 g."""
    share = float(bb.ideal_front_share(1.0, FF, H, L))
    assert share == pytest.approx((1.175 + 0.35) / 2.35) and round(share, 2) == 0.65
    assert float(bb.bias_ratio(share)) == pytest.approx(1.848, abs=0.001)
    assert round(float(bb.bias_ratio(share)), 2) in (1.84, 1.85)
    assert float(bb.share_from_ratio(bb.bias_ratio(share))) == pytest.approx(share)


def _lock_by_search(share, mu, ff, h, wb, grade, axle):
    """Brute force: the smallest j at which the axle's force share reaches μ·F_z."""
    m = 1.0
    a_, b_ = (1 - ff) * wb, ff * wb

    def excess(j):          # numpy arrays or floats
        fb = m * G * (j - math.sin(grade))
        fz1 = m * G * (b_ * math.cos(grade) - h * math.sin(grade) + h * j) / wb
        fz2 = m * G * (a_ * math.cos(grade) + h * math.sin(grade) - h * j) / wb
        return share * fb - mu * fz1 if axle == "front" else (1 - share) * fb - mu * fz2
    js = np.linspace(math.sin(grade) + 1e-9, 3.0, 30001)
    ex = excess(js)
    k = np.argmax(ex >= 0)
    if ex[k] < 0:
        return math.inf
    return brentq(excess, js[k - 1], js[k])


@pytest.mark.parametrize("share,mu,grade_pct", [(0.65, 1.0, 0.0), (0.55, 0.3, 0.0),
                                                (0.75, 0.8, 5.0), (0.60, 1.1, -4.0),
                                                (0.50, 0.3, 0.0), (0.68, 0.65, 10.0)])
def test_lock_lines_and_order(share, mu, grade_pct):
    gr = math.atan(grade_pct / 100)
    jf = _lock_by_search(share, mu, FF, H, L, gr, "front")
    jr = _lock_by_search(share, mu, FF, H, L, gr, "rear")
    assert float(bb.front_lock_decel_g(share, mu, FF, H, L, gr)) == pytest.approx(jf, rel=1e-6)
    assert float(bb.rear_lock_decel_g(share, mu, FF, H, L, gr)) == pytest.approx(jr, rel=1e-6)
    assert float(bb.max_decel_g(share, mu, FF, H, L, gr)) == pytest.approx(min(jf, jr),
                                                                            rel=1e-6)
    assert bb.locking_order(share, mu, FF, H, L) == (1 if jf < jr else -1)
    ideal = mu * math.cos(gr) + math.sin(gr)
    assert float(bb.braking_efficiency(share, mu, FF, H, L, gr)) == pytest.approx(
        min(jf, jr) / ideal, rel=1e-6)
    assert min(jf, jr) <= ideal + 1e-9                  # never beyond the ideal


def test_lock_lines_in_the_force_plane():
    """Seed 000 in its sign convention (braking forces and μ_x negative): front lock
    F_x1 = μ_x(m g b - h F_x2)/((1 + μ_x h/l) l); rear lock, from F_z2 = (m g a +
    h (F_x1 + F_x2))/l, F_x2 = μ_x(m g a + h F_x1)/((1 - μ_x h/l) l) (the seed's printed
    signs of this one are garbled). The lines cross on the parabola."""
    m, mu = 700.0, 0.8
    mux = -mu
    a_, b_ = (1 - FF) * L, FF * L
    for f1 in (1000.0, 3000.0):
        front, rear = (float(x) for x in bb.lock_lines(mu, m, FF, H, L, f1))
        F1, F2 = -f1, -front
        assert F1 == pytest.approx(mux * (m * G * b_ - H * F2) / ((1 + mux * H / L) * L))
        F2r = -rear
        assert F2r == pytest.approx(mux * (m * G * a_ + H * F1) / ((1 - mux * H / L) * L))
    f1, f2 = (float(f) for f in bb.ideal_forces(m, mu, FF, H, L))
    front, rear = (float(x) for x in bb.lock_lines(mu, m, FF, H, L, f1))
    assert front == pytest.approx(f2) and rear == pytest.approx(f2)


def test_capsizing_limits():
    """Seed 000: F_x2 = 0 when F_x1 = m·g·a/h (forward), F_x1 = 0 when F_x2 = m·g·b/h
    (reverse); the rear normal load vanishes at j = a/h."""
    m = 700.0
    a_, b_ = (1 - FF) * L, FF * L
    j = float(bb.capsize_decel_g(FF, H, L))
    assert j == pytest.approx(a_ / H)
    assert float(bb.normal_loads(m, FF, H, L, j)[1]) == pytest.approx(0.0, abs=1e-9)
    f_fwd, f_rev = bb.capsize_forces(m, FF, H, L)
    assert f_fwd == pytest.approx(m * G * a_ / H) and f_rev == pytest.approx(m * G * b_ / H)


def test_front_lock_margin_over_the_mu_range():
    """The margin at μ_max is the least over the range, and its sign says whether the
    front locks first at every μ of the range (brute-force lock searches)."""
    for share in (0.60, 0.645, 0.655, 0.72):
        mus = np.linspace(0.3, 1.0, 15)
        front_first = [_lock_by_search(share, mu, FF, H, L, 0.0, "front")
                       <= _lock_by_search(share, mu, FF, H, L, 0.0, "rear") for mu in mus]
        margin = float(bb.front_lock_margin(share, 1.0, FF, H, L))
        assert (margin >= 0) == all(front_first)
        assert margin == pytest.approx(min(share - (FF * L + H * mu) / L for mu in mus))


# -- distances with build-up and lag ---------------------------------------------------
def _profile_distance(V, v_end, a, t_r, t_b, lag, dt=1e-5):
    """Independent reference: integrate the lagged ramp profile numerically."""
    t = np.arange(0.0, 30.0, dt)
    ramp = a * np.clip((t - t_r) / t_b, 0, 1) if t_b > 0 else a * (t >= t_r)
    if lag > 0:          # exact first-order lag of the sampled profile
        e = math.exp(-dt / lag)
        out = np.empty_like(ramp)
        acc = 0.0
        for i, r in enumerate(ramp):
            acc = r + (acc - r) * e
            out[i] = acc
        ramp = out
    v = V - np.concatenate([[0.0], np.cumsum((ramp[1:] + ramp[:-1]) / 2 * dt)])
    s = np.concatenate([[0.0], np.cumsum((v[1:] + v[:-1]) / 2 * dt)])
    k = np.argmax(v <= v_end)
    return float(np.interp(v_end, [v[k], v[k - 1]], [s[k], s[k - 1]]))


@pytest.mark.parametrize("V,a,t_r,t_b,lag", [(25.0, 9.81, 0.0, 0.4, 0.0),
                                            (27.78, 7.0, 1.0, 0.2, 0.0),
                                            (27.78, 9.6, 0.3, 0.2, 0.06),
                                            (5.0, 9.81, 0.0, 2.0, 0.0)])
def test_stopping_distance_against_integration(V, a, t_r, t_b, lag):
    ref = _profile_distance(V, 0.0, a, t_r, t_b, lag, dt=1e-4 if lag else 1e-5)
    assert float(bd.stopping_distance(V, a, t_r, t_b, lag)) == pytest.approx(ref, abs=2e-3)
    ref2 = _profile_distance(V, 0.5 * V, a, t_r, t_b, lag, dt=1e-4 if lag else 1e-5)
    assert float(bd.distance_to_speed(V, 0.5 * V, a, t_r, t_b, lag)) == pytest.approx(
        ref2, abs=2e-3)


def test_seed001_straight_line_braking():
    """Seed 001 §5.4: about 37 m from 90 km/h at 1 g; constant 1 g alone gives 31.9 m,
    the rest is the brake ramp-up (0.3 to 0.5 s)."""
    V = 90 / 3.6
    assert float(bd.stopping_distance(V, G)) == pytest.approx(31.86, abs=0.01)
    for t_b in (0.3, 0.4, 0.5):
        s = float(bd.stopping_distance(V, G, 0.0, t_b))
        assert s == pytest.approx(37.0, abs=2.0)
        assert s == pytest.approx(_profile_distance(V, 0.0, G, 0.0, t_b, 0.0), abs=2e-3)


def test_seed003_brake_test():
    """Seed 003: from 100 km/h at 3 m/s²: 128.60 m in 9.259 s."""
    V = 100 / 3.6
    assert float(bd.stopping_distance(V, 3.0)) == pytest.approx(128.60, abs=0.01)
    assert float(bd.time_to_speed(V, 0.0, 3.0)) == pytest.approx(9.259, abs=0.001)


def test_mfdd():
    """R13-H: constant deceleration gives MFDD = a; with a long build-up that reaches
    into the 0.8 v0 - 0.1 v0 band, the formula on an integrated trace."""
    V = 100 / 3.6
    assert float(bd.mfdd(V, 7.5, 0.5, 0.3)) == pytest.approx(7.5)
    # 5 s ramp: the speed band starts inside it
    t = np.arange(0, 20, 1e-4)
    acc = 7.5 * np.clip(t / 5.0, 0, 1)
    v = V - np.concatenate([[0.0], np.cumsum((acc[1:] + acc[:-1]) / 2 * 1e-4)])
    s = np.concatenate([[0.0], np.cumsum((v[1:] + v[:-1]) / 2 * 1e-4)])
    keep = v > 0
    ref = bd.mfdd_from_trace(v[keep] * 3.6, s[keep], 100.0)
    vb, ve = 80.0, 10.0
    sb = np.interp(-vb, -v[keep] * 3.6, s[keep])
    se = np.interp(-ve, -v[keep] * 3.6, s[keep])
    assert ref == pytest.approx((vb ** 2 - ve ** 2) / (25.92 * (se - sb)))
    assert float(bd.mfdd(V, 7.5, 0.0, 5.0)) == pytest.approx(ref, rel=1e-4)


@pytest.mark.parametrize("drag,roll,grade_pct,t_r,t_b", [(0.69, 0.006, 0.0, 0.0, 0.0),
                                                        (0.69, 0.006, 0.0, 1.0, 0.3),
                                                        (0.0, 0.0, 0.0, 0.5, 0.2),
                                                        (0.8, 0.01, 6.0, 0.2, 0.4),
                                                        (0.5, 0.0, 0.0, 0.7, 0.2)])
def test_distance_with_resistances(drag, roll, grade_pct, t_r, t_b):
    """Closed form + RK4 against scipy on dv/dt = -(brake(t) + ½ρCxS v²/m + f g cos α +
    g sin α), stopped at 1 m/s."""
    m, V, ab = 700.0, 27.78, 6.0
    al = math.atan(grade_pct / 100)

    def f(t, y):
        brake = ab * min(max((t - t_r) / t_b, 0.0), 1.0) if t_b > 0 else ab * (t >= t_r)
        return [y[1], -(brake + 0.5 * 1.2 * drag * y[1] ** 2 / m + roll * G * math.cos(al)
                        + G * math.sin(al))]
    ev = lambda t, y: y[1] - 1.0  # noqa: E731
    ev.terminal = True
    sol = solve_ivp(f, (0, 60), [0.0, V], events=ev, rtol=1e-11, atol=1e-11, max_step=0.01)
    got = float(bd.distance_resisted(V, 1.0, ab, m, t_r, t_b, drag, 1.2, roll, al))
    assert got == pytest.approx(sol.y_events[0][0][0], abs=1e-4)
    if drag == 0 and roll == 0 and grade_pct == 0:
        plain = float(bd.distance_to_speed(V, 1.0, ab, t_r, t_b))
        assert got == pytest.approx(plain, abs=1e-6)


# -- seed 001 ch. 6 brake sizing --------------------------------------------------------
def test_seed001_brake_hydraulics():
    """Eqs. 29-32: 780 N·m with 2 pads, 2 pistons of 9.62e-4 m², μ_b = 0.3, r_e = 119 mm
    -> 56.8 bar (57); 450 N × 4 -> D = 20 mm; ΔV_p = 4.04e-6 m³; ΔV_mc = 7.85e-6 m³."""
    A = 9.62e-4
    p = float(bs.line_pressure(780.0, 2, 0.3, 2 * A, 0.119))
    assert p / 1e5 == pytest.approx(780 / (2 * 0.3 * 2 * A * 0.119) / 1e5)
    assert round(p / 1e5) == 57
    assert float(bs.disc_torque(p, 2, 0.3, 2 * A, 0.119)) == pytest.approx(780.0)
    assert float(bs.line_pressure(400.0, 2, 0.3, A, 0.119)) / 1e5 == pytest.approx(58.2,
                                                                                   abs=0.1)
    D = float(bs.master_cylinder_bore(57e5, 450.0, 4.0)) * 1000
    assert D == pytest.approx(20.05, abs=0.01)
    assert float(bs.pedal_force(57e5, D / 1000, 4.0)) == pytest.approx(450.0)
    assert float(bs.caliper_volume(0.7e-3, 2 * A, A)) == pytest.approx(4.04e-6, abs=0.01e-6)
    assert float(bs.master_cylinder_volume(0.020, 0.100, 4.0)) == pytest.approx(
        7.85e-6, abs=0.01e-6)


# -- exact derivatives for the NLP ---------------------------------------------------------
def test_casadi_derivatives_against_finite_differences():
    """The NLP relations' CasADi derivatives (share, μ, CG height, front fraction) match
    central differences of the same functions, on both sides of the lock-order switch."""
    x = ca.SX.sym("x", 4)                 # share, mu, h, ff
    share, mu, h, ff = x[0], x[1], x[2], x[3]
    j = bb.max_decel_g(share, mu, ff, h, L, 0.03)
    outs = ca.vertcat(j, bb.front_lock_margin(share, mu, ff, h, L),
                      bd.stopping_distance(27.78, j * G, 0.3, 0.2, 0.06),
                      bd.mfdd(27.78, j * G, 0.3, 0.2, 0.06),
                      bb.braking_efficiency(share, mu, ff, h, L, 0.03),
                      bd.distance_resisted(27.78, 0.0, j * G, 700.0, 0.3, 0.2, 0.69, 1.2,
                                           0.006, 0.03),
                      # the line pressure of the front callipers (bar) and the bore (mm)
                      bs.line_pressure(0.343 * share * 700 * j * G / 2, 2, 0.3,
                                       2 * 962e-6 * h / 0.35, 0.119) / 1e5,
                      1000 * bs.master_cylinder_bore(
                          bs.line_pressure(0.343 * share * 700 * j * G / 2, 2, 0.3,
                                           2 * 962e-6 * h / 0.35, 0.119), 450.0, 4.0))
    f = ca.Function("f", [x], [outs])
    J = ca.Function("J", [x], [ca.jacobian(outs, x)])
    for x0 in ([0.70, 0.9, 0.35, 0.5], [0.58, 0.9, 0.35, 0.5], [0.66, 0.4, 0.5, 0.55]):
        x0 = np.array(x0)
        exact = np.array(J(x0))
        fd = np.zeros_like(exact)
        for k in range(4):
            e = np.zeros(4)
            e[k] = 1e-6
            fd[:, k] = (np.array(f(x0 + e)) - np.array(f(x0 - e))).ravel() / 2e-6
        assert np.allclose(exact, fd, rtol=1e-5, atol=1e-6), (x0, exact, fd)


# -- a != b (issue 18 item 13) ------------------------------------------------------------
# Everything above is seed 001's 50/50 minicar, where a = b: a mutant swapping them
# survived. Here a front-heavy sedan, 60 % front, h/L = 0.204, against hand formulas
# with a and b written out (Gillespie, "Fundamentals of Vehicle Dynamics", ch. 3:
# W_f = W·c/L + (W/g)·(h/L)·D_x with c the CG-to-rear-axle distance, here b).
M2, FF2, H2, L2 = 1500.0, 0.6, 0.55, 2.7
A2, B2 = 1.08, 1.62          # m: CG to the front axle, CG to the rear axle


def test_axle_distances_and_loads_front_heavy():
    assert bb.axle_distances(FF2, L2) == pytest.approx((A2, B2))
    f1, f2 = (float(f) for f in bb.normal_loads(M2, FF2, H2, L2, 0.0))
    assert (f1, f2) == pytest.approx((M2 * G * 0.6, M2 * G * 0.4))
    f1, f2 = (float(f) for f in bb.normal_loads(M2, FF2, H2, L2, 0.8))
    assert f1 == pytest.approx(M2 * G * (1.62 + 0.55 * 0.8) / 2.7)        # 11 224 N
    assert f2 == pytest.approx(M2 * G * (1.08 - 0.55 * 0.8) / 2.7)
    # on a 6 % upgrade: W_f = W·(b·cos α - h·sin α)/L + m·j·g·h/L
    al = math.atan(0.06)
    f1, f2 = (float(f) for f in bb.normal_loads(M2, FF2, H2, L2, 0.5, al))
    assert f1 == pytest.approx(M2 * G * (1.62 * math.cos(al) - 0.55 * math.sin(al)
                                         + 0.55 * 0.5) / 2.7)
    assert f2 == pytest.approx(M2 * G * (1.08 * math.cos(al) + 0.55 * math.sin(al)
                                         - 0.55 * 0.5) / 2.7)


@pytest.mark.parametrize("z,share", [(1.0, 0.803704), (0.3, 0.661111), (0.0, 0.6)])
def test_ideal_share_front_heavy(z, share):
    """(b + z·h)/L: the front's static share plus z·h/L; both axles at the friction
    z at once (the ideal forces' split), and on the seed 001 parabola (Eq. 27)."""
    assert float(bb.ideal_front_share(z, FF2, H2, L2)) == pytest.approx(share, abs=1e-6)
    assert float(bb.ideal_front_share(z, FF2, H2, L2)) == pytest.approx((B2 + z * H2) / L2)
    if z > 0:
        f1, f2 = (float(f) for f in bb.ideal_forces(M2, z, FF2, H2, L2))
        assert f1 / (f1 + f2) == pytest.approx(share, abs=1e-6)
        assert f1 + f2 == pytest.approx(M2 * G * z)
        assert (f1 + f2) ** 2 - M2 * G * (f1 * A2 / H2 - f2 * B2 / H2) == pytest.approx(
            0.0, abs=1e-9 * (f1 + f2) ** 2)
        assert float(bb.ideal_parabola_residual(f1, f2, M2, FF2, H2, L2)) == pytest.approx(
            0.0, abs=1e-9 * (f1 + f2) ** 2)


@pytest.mark.parametrize("share,first,j_front,j_rear", [
    # front: μ·b/(β·L - μ·h); rear: μ·a/((1-β)·L + μ·h), μ = 1
    (0.75, "rear", 1.62 / (0.75 * 2.7 - 0.55), 1.08 / (0.25 * 2.7 + 0.55)),
    (0.85, "front", 1.62 / (0.85 * 2.7 - 0.55), 1.08 / (0.15 * 2.7 + 0.55))])
def test_lock_limits_front_heavy(share, first, j_front, j_rear):
    """Lock decelerations, order, margin and efficiency by hand: β = 0.75 locks the rear
    at 0.8816 g (the ideal share at μ = 1 is 0.8037), β = 0.85 the front at 0.9284 g."""
    assert float(bb.front_lock_decel_g(share, 1.0, FF2, H2, L2)) == pytest.approx(j_front)
    assert float(bb.rear_lock_decel_g(share, 1.0, FF2, H2, L2)) == pytest.approx(j_rear)
    assert float(bb.max_decel_g(share, 1.0, FF2, H2, L2)) == pytest.approx(min(j_front, j_rear))
    assert bb.locking_order(share, 1.0, FF2, H2, L2) == (1 if first == "front" else -1)
    margin = share - (1.62 + 0.55) / 2.7
    assert float(bb.front_lock_margin(share, 1.0, FF2, H2, L2)) == pytest.approx(margin)
    assert (margin > 0) == (first == "front")
    assert float(bb.braking_efficiency(share, 1.0, FF2, H2, L2)) == pytest.approx(
        min(j_front, j_rear))
    # and a brute-force search of the loads agrees
    jf = _lock_by_search(share, 1.0, FF2, H2, L2, 0.0, "front")
    jr = _lock_by_search(share, 1.0, FF2, H2, L2, 0.0, "rear")
    assert (jf, jr) == pytest.approx((j_front, j_rear), rel=1e-6)


def test_lock_limits_front_heavy_on_a_grade():
    """On a 5 % downgrade (α < 0): β·(j - sin α)·L = μ·(b·cos α - h·sin α + h·j) and
    (1-β)·(j - sin α)·L = μ·(a·cos α + h·sin α - h·j), solved by hand for j."""
    al, share, mu = math.atan(-0.05), 0.78, 0.7
    c, s = math.cos(al), math.sin(al)
    jf = (share * 2.7 * s + mu * (1.62 * c - 0.55 * s)) / (share * 2.7 - mu * 0.55)
    jr = ((1 - share) * 2.7 * s + mu * (1.08 * c + 0.55 * s)) / ((1 - share) * 2.7 + mu * 0.55)
    assert float(bb.front_lock_decel_g(share, mu, FF2, H2, L2, al)) == pytest.approx(jf)
    assert float(bb.rear_lock_decel_g(share, mu, FF2, H2, L2, al)) == pytest.approx(jr)
    assert float(bb.max_decel_g(share, mu, FF2, H2, L2, al)) == pytest.approx(min(jf, jr))
    assert float(bb.braking_efficiency(share, mu, FF2, H2, L2, al)) == pytest.approx(
        min(jf, jr) / (mu * c + s))


def test_capsize_and_lock_lines_front_heavy():
    """Capsizing at j = a/h = 1.9636 g; seed 000's lock lines with a ≠ b (front lock
    F_x1 = μ·(m·g·b + h·(F_x1 + F_x2))/L, rear lock F_x2 = μ·(m·g·a - h·(F_x1 + F_x2))/L)
    cross at the ideal forces."""
    assert float(bb.capsize_decel_g(FF2, H2, L2)) == pytest.approx(1.08 / 0.55)
    fwd, rev = bb.capsize_forces(M2, FF2, H2, L2)
    assert (fwd, rev) == pytest.approx((M2 * G * 1.08 / 0.55, M2 * G * 1.62 / 0.55))
    mu, w = 0.8, M2 * G
    for f1 in (2000.0, 6000.0):
        front, rear = (float(x) for x in bb.lock_lines(mu, M2, FF2, H2, L2, f1))
        assert f1 == pytest.approx(mu * (w * B2 + H2 * (f1 + front)) / L2)
        assert rear == pytest.approx(mu * (w * A2 - H2 * (f1 + rear)) / L2)
    f1, f2 = (float(f) for f in bb.ideal_forces(M2, mu, FF2, H2, L2))
    front, rear = (float(x) for x in bb.lock_lines(mu, M2, FF2, H2, L2, f1))
    assert front == pytest.approx(f2) and rear == pytest.approx(f2)


def test_wheel_torques_and_rear_ratio_front_heavy():
    """Per wheel T = R·β·m·a/2 + I_w·a/R front and R·(1-β)·m·a/2 + I_w·a/R rear; the
    rear pressure ratio their quotient over the torque coefficients' (by hand, β = 0.7,
    1500 kg, R = 0.33 m, I_w = 1.2 kg m², 0.9 g, K = 650 / 320 N·m/MPa)."""
    acc = 0.9 * G
    t1 = 0.33 * 0.7 * 1500 * acc / 2 + 1.2 * acc / 0.33
    t2 = 0.33 * 0.3 * 1500 * acc / 2 + 1.2 * acc / 0.33
    assert float(bs.wheel_torque_for_decel(acc, 0.7, 1500.0, 0.33, 1.2)) == pytest.approx(t1)
    assert float(bs.wheel_torque_for_decel(acc, 0.3, 1500.0, 0.33, 1.2)) == pytest.approx(t2)
    ratio = (t2 / 320e-6) / (t1 / 650e-6)
    assert float(bs.rear_pressure_ratio(0.7, 1500.0, 0.33, 1.2, 650e-6, 320e-6)) == \
        pytest.approx(ratio)


@pytest.mark.parametrize("grade_pct", [8.0, -8.0])
def test_capsize_on_a_grade(grade_pct):
    """The rear wheels lift (F_z2 = 0) at j = (a·cos α + h·sin α)/h: on an 8 % upgrade
    later, downhill sooner (Gillespie's grade loads, by hand), and the normal loads give
    zero there."""
    al = math.atan(grade_pct / 100)
    j = (1.08 * math.cos(al) + 0.55 * math.sin(al)) / 0.55
    assert float(bb.capsize_decel_g(FF2, H2, L2, al)) == pytest.approx(j)
    assert (j > 1.08 / 0.55) == (grade_pct > 0)
    assert float(bb.normal_loads(M2, FF2, H2, L2, j, al)[1]) == pytest.approx(0.0, abs=1e-9)


# -- survivors of a mutation run (mutmut over brake_balance/brake_sizing) -------------------
def test_front_lock_with_a_small_denominator():
    """β·L - μ·h below 1 m (β = 0.5 on the minicar at μ = 1: 0.825 m): the front lock
    line μ·b/(β·L - μ·h) = 1.4242 g still holds (a threshold of 1 on the denominator
    survived every test)."""
    assert float(bb.front_lock_decel_g(0.5, 1.0, FF, H, L)) == pytest.approx(1.175 / 0.825)
    assert float(bb.front_lock_decel_g(0.5, 1.0, FF, H, L)) == pytest.approx(
        _lock_by_search(0.5, 1.0, FF, H, L, 0.0, "front"), rel=1e-6)
    # and where the front never locks (β·L <= μ·h) it is infinite
    assert math.isinf(float(bb.front_lock_decel_g(0.1, 1.0, FF, H, L)))


def test_at_the_ideal_share_both_axles_lock_together():
    """At exactly the ideal share (the margin 0.0) both lock at j = μ: the maximum is μ
    (not a stand-in value), the order is a tie (0), and the derivative is the front lock
    line's, as documented."""
    for mu in (1.0, 0.6):
        share = float(bb.ideal_front_share(mu, FF2, H2, L2))
        assert float(bb.front_lock_margin(share, mu, FF2, H2, L2)) == 0.0
        assert float(bb.max_decel_g(share, mu, FF2, H2, L2)) == pytest.approx(mu)
        assert bb.locking_order(share, mu, FF2, H2, L2) == 0
    x = ca.SX.sym("x")
    share = float(bb.ideal_front_share(1.0, FF2, H2, L2))
    d = ca.Function("d", [x], [ca.jacobian(bb.max_decel_g(x, 1.0, FF2, H2, L2), x)])
    df = ca.Function("df", [x], [ca.jacobian(bb.front_lock_decel_g(x, 1.0, FF2, H2, L2), x)])
    assert float(d(share)) == pytest.approx(float(df(share)))
    # d/dβ of μ·b/(β·L - μ·h) = -μ·b·L/(β·L - μ·h)²
    assert float(d(share)) == pytest.approx(-1.62 * 2.7 / (share * 2.7 - 0.55) ** 2)


def test_ideal_decel_level_by_default():
    """μ·cos α + sin α, and μ on the level when no grade is given."""
    assert float(bb.ideal_decel_g(0.8)) == pytest.approx(0.8)
    assert float(bb.ideal_decel_g(0.8, math.atan(0.1))) == pytest.approx(
        (0.8 + 0.1) / math.sqrt(1.01))


def test_seed000_parabola_on_a_grade():
    """Seed 000 on a grade: its ideal forces F_x1 = μ_x·(m·g/l)·(b·cos α - h·μ_x), F_x2 =
    μ_x·(m·g/l)·(a·cos α + h·μ_x) (μ_x < 0 braking; the h·sin α terms dropped as small)
    lie on its parabola (F_x1 + F_x2)² + m·g·cos²α·(F_x1·a/h - F_x2·b/h) = 0."""
    al = math.atan(0.12)
    for mu in (0.3, 0.9):
        mux = -mu
        f1 = mux * M2 * G / L2 * (B2 * math.cos(al) - H2 * mux)
        f2 = mux * M2 * G / L2 * (A2 * math.cos(al) + H2 * mux)
        r = float(bb.ideal_parabola_residual(-f1, -f2, M2, FF2, H2, L2, al))
        assert abs(r) < 1e-9 * (f1 + f2) ** 2
        assert abs(float(bb.ideal_parabola_residual(-1.1 * f1, -f2, M2, FF2, H2, L2, al))) \
            > 1e-3 * f1 ** 2


def test_brake_hydraulics_with_a_booster():
    """Eq. 30 with a vacuum booster of gain 3: the master-cylinder force is 450 N × 4 × 3
    = 5400 N, the bore sqrt(4·5400/(π·57 bar)) = 34.73 mm, and back to 450 N."""
    assert float(bs.master_cylinder_force(450.0, 4.0, 3.0)) == pytest.approx(5400.0)
    assert float(bs.master_cylinder_force(450.0, 4.0)) == pytest.approx(1800.0)
    D = float(bs.master_cylinder_bore(57e5, 450.0, 4.0, 3.0))
    assert D == pytest.approx(math.sqrt(4 * 5400.0 / (math.pi * 57e5)))
    assert D * 1000 == pytest.approx(34.73, abs=0.01)
    assert float(bs.pedal_force(57e5, D, 4.0, 3.0)) == pytest.approx(450.0)
    assert float(bs.pedal_force(57e5, 0.020, 4.0, 3.0)) == pytest.approx(
        57e5 * math.pi * 0.02 ** 2 / 4 / 12.0)


def _profile_time(V, v_end, a, t_r, t_b, lag, dt=1e-5):
    """Independent reference: the time at which the lagged ramp profile's speed falls
    to v_end (the same integration as :func:`_profile_distance`)."""
    t = np.arange(0.0, 30.0, dt)
    ramp = a * np.clip((t - t_r) / t_b, 0, 1) if t_b > 0 else a * (t >= t_r)
    if lag > 0:
        e = math.exp(-dt / lag)
        out = np.empty_like(ramp)
        acc = 0.0
        for i, r in enumerate(ramp):
            acc = r + (acc - r) * e
            out[i] = acc
        ramp = out
    v = V - np.concatenate([[0.0], np.cumsum((ramp[1:] + ramp[:-1]) / 2 * dt)])
    k = np.argmax(v <= v_end)
    return float(np.interp(v_end, [v[k], v[k - 1]], [t[k], t[k - 1]]))


@pytest.mark.parametrize("V,v_end,a,t_r,t_b,lag", [(27.78, 0.0, 7.0, 1.0, 0.4, 0.0),
                                                   (27.78, 12.0, 9.0, 0.3, 0.2, 0.06),
                                                   (25.0, 24.5, 9.81, 0.5, 0.4, 0.0),
                                                   (5.0, 0.0, 9.81, 0.0, 2.0, 0.0)])
def test_time_with_build_up_against_integration(V, v_end, a, t_r, t_b, lag):
    """Time to a speed with reaction, build-up and lag, ending after the build-up or
    inside it (25 -> 24.5 m/s within a 0.4 s ramp at 9.81 m/s²; 5 m/s stopped inside a 2 s
    one), against the integrated profile."""
    dt = 1e-4 if lag else 1e-5
    assert float(bd.time_to_speed(V, v_end, a, t_r, t_b, lag)) == pytest.approx(
        _profile_time(V, v_end, a, t_r, t_b, lag, dt), abs=2e-4)


def test_mfdd_with_lag_and_defaults():
    """R13-H MFDD of the lagged profile against the integrated profile's distances at
    0.8·v0 and 0.1·v0 (the lag settled and the build-up over before 0.8·v0, as the
    closed form's lag needs); a plain constant deceleration by default."""
    V, a = 100 / 3.6, 7.5
    assert float(bd.mfdd(V, a)) == pytest.approx(a)
    assert float(bd.mfdd(10.0, 9.81)) == pytest.approx(9.81)    # (a 1 s ramp would reach
    # into its band)
    for t_r, t_b, lag in ((0.3, 0.2, 0.06), (0.0, 0.5, 0.03)):
        sb = _profile_distance(V, 0.8 * V, a, t_r, t_b, lag, dt=1e-4)
        se = _profile_distance(V, 0.1 * V, a, t_r, t_b, lag, dt=1e-4)
        ref = ((0.8 * V) ** 2 - (0.1 * V) ** 2) / (2 * (se - sb))
        assert float(bd.mfdd(V, a, t_r, t_b, lag)) == pytest.approx(ref, rel=2e-4)


def test_distance_resisted_plain_and_without_drag():
    """By default no reaction, ramp, drag or rolling: V²/(2a); rolling resistance alone
    adds f·g to the deceleration, to any end speed: (V² - v²)/(2·(a + f·g))."""
    V = 27.78
    assert float(bd.distance_resisted(V, 0.0, 6.0, 700.0)) == pytest.approx(V ** 2 / 12.0)
    got = float(bd.distance_resisted(V, 5.0, 6.0, 700.0, rolling=0.01))
    assert got == pytest.approx((V ** 2 - 25.0) / (2 * (6.0 + 0.01 * G)))

    # in the ramp: half a metre per second off within a 0.4 s build-up to 9.81 m/s²
    assert float(bd.distance_to_speed(V, V - 0.5, 9.81, 0.5, 0.4)) == pytest.approx(
        _profile_distance(V, V - 0.5, 9.81, 0.5, 0.4, 0.0), abs=2e-4)
    # drag at the default air density is drag at 1.2 kg/m³
    assert float(bd.distance_resisted(V, 0.0, 6.0, 700.0, 0.5, 0.2, 0.69)) == pytest.approx(
        float(bd.distance_resisted(V, 0.0, 6.0, 700.0, 0.5, 0.2, 0.69, 1.2)))


def test_distance_resisted_without_drag_by_hand():
    """No drag, rolling resistance 0.01 on a 5 % upgrade (A = f·g·cos α + g·sin α),
    0.8 s reaction, a 0.3 s build-up of 6 m/s², to 2 m/s: piecewise constant and linear
    decelerations, each phase by hand."""
    V, t_r, t_b, b, v_end = 27.78, 0.8, 0.3, 6.0, 2.0
    al = math.atan(0.05)
    A = 0.01 * G * math.cos(al) + G * math.sin(al)
    v1, s1 = V - A * t_r, V * t_r - A * t_r ** 2 / 2                  # coasting
    v2 = v1 - A * t_b - b * t_b / 2                                    # the build-up
    s2 = v1 * t_b - A * t_b ** 2 / 2 - b * t_b ** 2 / 6
    s3 = (v2 ** 2 - v_end ** 2) / (2 * (A + b))                        # full braking
    got = float(bd.distance_resisted(V, v_end, b, 700.0, t_r, t_b, 0.0, 1.2, 0.01, al))
    assert got == pytest.approx(s1 + s2 + s3, rel=1e-9)


def test_resistance_deceleration_by_hand():
    """½·ρ·CxS·V²/m + f·g·cos α + g·sin α at 25 m/s, 1000 kg, 0.7 m², ρ 1.2, f 0.01, 5 %
    (and only the drag term by default)."""
    g, al = 9.80665, math.atan(0.05)
    assert float(bd.resistance_decel(25.0, 1000.0, 0.7, 1.2, 0.01, al)) == pytest.approx(
        0.5 * 1.2 * 0.7 * 625.0 / 1000.0 + 0.01 * g * math.cos(al) + g * math.sin(al))
    assert float(bd.resistance_decel(25.0, 1000.0)) == 0.0
    assert float(bd.resistance_decel(25.0, 1000.0, 0.7)) == pytest.approx(0.2625)
