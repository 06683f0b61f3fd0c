"""The height adjuster's physics (seed 000): power screw, DC motor, the lift.

References are written here independently: hand-computed Shigley-form values (stated),
Shigley's Example 8-1, the ISO 2904 thread table, the state space's own steady state,
the energy balance of the simulated lift, and finite differences of the exact
derivatives.
"""

import math

import casadi as ca
import numpy as np
import pytest

from suspopt.dynamics import adjuster as ad
from suspopt.dynamics import motor as dc
from suspopt.dynamics import screw as sc
from suspopt.dynamics.motor import CATALOGUE


def ref_screw(d, P, n, mu, alpha_deg, trapezoidal=True):
    """Shigley's thread with the thread angle, the algebraic form:
    η = (cos α_n − μ tan λ)/(cos α_n + μ cot λ); λ, φ' in degrees."""
    dm = d - P / 2 if trapezoidal else d
    lam = math.atan(n * P / (math.pi * dm))
    an = math.atan(math.tan(math.radians(alpha_deg)) * math.cos(lam))
    eta = (math.cos(an) - mu * math.tan(lam)) / (math.cos(an) + mu / math.tan(lam))
    return math.degrees(lam), math.degrees(math.atan(mu / math.cos(an))), eta


def design(**over):
    """The seed 000 front design of these tests (see test_seed000_prototype_range)."""
    m = CATALOGUE["pm12-190"]
    p = dict(load_N=3120.0, lift_mm=50.0, supply_voltage_V=12.0, diameter_mm=70.0,
             pitch_mm=10.0, starts=1, friction=0.10, wall_mm=2.0, ball_diameter_mm=0.0,
             collar_friction=0.003, collar_diameter_mm=80.0, reduction=40.0,
             reduction_efficiency=0.90, screw_inertia_kg_cm2=6.0,
             damper_tube_diameter_mm=50.0)
    p |= {k: getattr(m, k) for k in ("k_t_N_m_per_A", "k_e_V_s_per_rad", "resistance_ohm",
                                     "inductance_mH", "inertia_kg_cm2", "no_load_current_A",
                                     "rated_current_A", "rated_power_W")}
    return p | over


def cf(p, kind="trapezoidal"):
    return {k: float(v) for k, v in ad.closed_form(kind, p).items()}


# -- the power screw ------------------------------------------------------------------
@pytest.mark.parametrize("d,P,n,mu,lam,phi,eta,locks", [
    # hand-computed (seed 003 digest, fixture power_screw_reference.csv, checked again):
    (40, 7, 1, 0.10, 3.4933, 5.9099, 0.3686, True),     # Tr 40x7
    (20, 4, 1, 0.10, 4.0461, 5.9097, 0.4030, True),     # Tr 20x4
    (60, 9, 1, 0.05, 2.9549, 2.9629, 0.4980, True),     # marginal: λ just below φ'
    (60, 12, 3, 0.10, 11.9808, 5.9022, 0.6577, False),  # 3-start, lead 36 mm
])
def test_trapezoidal_efficiency_hand_values(d, P, n, mu, lam, phi, eta, locks):
    l_ref, p_ref, e_ref = ref_screw(d, P, n, mu, 15.0)
    assert (l_ref, p_ref, e_ref) == pytest.approx((lam, phi, eta), abs=5e-4)
    q = cf(design(diameter_mm=float(d), pitch_mm=float(P), starts=n, friction=mu))
    assert q["lead_angle_deg"] == pytest.approx(lam, abs=1e-3)
    assert q["friction_angle_deg"] == pytest.approx(phi, abs=1e-3)
    assert q["efficiency_raise"] == pytest.approx(e_ref, rel=1e-12)
    assert q["efficiency_raise"] == pytest.approx(eta, abs=5e-4)
    assert (q["self_locking_margin_deg"] >= 0) == locks
    assert (q["efficiency_back"] <= 0) == locks


def test_shigley_example_8_1():
    """Shigley's Mechanical Engineering Design, Example 8-1: square thread (α = 0),
    32 mm x 4 mm, double start, f = f_c = 0.08, d_c = 40 mm, F = 6.4 kN: d_m = 30 mm,
    l = 8 mm, T_R = 15.94 (thread) + 10.24 (collar) = 26.18 N m, T_L(thread) = -0.466
    N m (not self-locking), efficiency 0.311."""
    lam = sc.lead_angle(sc.lead_mm(4.0, 2), 32.0 - 2.0)
    phi = sc.friction_angle(0.08, 0.0, lam)
    t_r = sc.torque_raise_N_m(6400.0, 30.0, lam, phi)
    t_l = sc.torque_lower_N_m(6400.0, 30.0, lam, phi)
    t_c = sc.collar_torque_N_m(6400.0, 0.08, 40.0)
    assert t_r == pytest.approx(15.94, abs=0.005)
    assert t_c == pytest.approx(10.24, abs=0.005)
    assert t_l == pytest.approx(-0.466, abs=0.0005)
    assert 6400.0 * 0.008 / (2 * math.pi * (t_r + t_c)) == pytest.approx(0.311, abs=5e-4)
    # the same through the adjuster model, collar included in the screw efficiency
    # (kind "ball" has α = 0 and d_m = d: give it the square thread's d_m)
    q = cf(design(load_N=6400.0, diameter_mm=30.0, pitch_mm=4.0, starts=2, friction=0.08,
                  collar_friction=0.08, collar_diameter_mm=40.0, ball_diameter_mm=2.0),
           kind="ball")
    assert q["screw_torque_N_m"] == pytest.approx(26.18, abs=0.01)
    assert q["efficiency_screw"] == pytest.approx(0.311, abs=5e-4)


def test_ball_screw_efficiency():
    """Ball screw 32 x 10, rolling friction 0.005: λ = 5.6806°, η = tan λ/tan(λ + ρ) =
    0.95167, back-drive tan(λ − ρ)/tan λ = 0.94926 (reversible)."""
    q = cf(design(diameter_mm=32.0, pitch_mm=10.0, friction=0.005, ball_diameter_mm=6.35,
                  collar_friction=0.0), kind="ball")
    assert q["lead_angle_deg"] == pytest.approx(5.6806, abs=1e-4)
    assert q["efficiency_raise"] == pytest.approx(0.95167, abs=1e-5)
    assert q["efficiency_back"] == pytest.approx(0.94926, abs=1e-5)
    assert q["self_locking_margin_deg"] < 0
    assert q["minor_diameter_mm"] == pytest.approx(32.0 - 6.35)


def test_self_locking_implies_efficiency_below_half():
    """Over a grid of diameters, pitches, starts, friction and thread angles: every
    self-locking screw (λ ≤ φ') has η_s < 0.5; at λ = φ' the efficiency is
    (1 − tan² φ')/2; back-drive efficiency ≤ 0 exactly when self-locking."""
    d, P, n, mu = np.meshgrid(np.linspace(10, 120, 23), np.linspace(1.5, 20, 20),
                              [1, 2, 3, 4], np.linspace(0.05, 0.20, 7), indexing="ij")
    keep = P < 0.45 * d
    d, P, n, mu = d[keep], P[keep], n[keep], mu[keep]
    locking = 0
    for alpha in (0.0, 15.0):
        lam = np.arctan(n * P / (np.pi * (d - P / 2)))
        an = np.arctan(np.tan(np.radians(alpha)) * np.cos(lam))
        phi = np.arctan(mu / np.cos(an))
        eta = np.tan(lam) / np.tan(lam + phi)
        locks = lam <= phi
        locking += locks.sum()
        assert np.all(eta[locks] < 0.5)
        back = np.tan(lam - phi) / np.tan(lam)
        assert np.array_equal(back <= 0, locks)
        # the package's functions on the same grid, mapped
        s = ca.SX.sym("s", 4)
        lam_s = sc.lead_angle(s[2] * s[1], s[0] - s[1] / 2)
        phi_s = sc.friction_angle(s[3], alpha, lam_s)
        f = ca.Function("f", [s], [ca.vertcat(sc.efficiency_raise(lam_s, phi_s),
                                              sc.efficiency_lower(lam_s, phi_s))])
        out = np.array(f.map(len(d))(np.vstack([d, P, n, mu])))
        assert np.allclose(out[0], eta, rtol=1e-12, atol=0)
        assert np.array_equal(out[1] <= 0, locks)
    assert 100 < locking < 2 * len(d)          # the grid has both kinds
    phi = np.radians(np.linspace(1, 15, 50))
    assert np.allclose(np.tan(phi) / np.tan(2 * phi), (1 - np.tan(phi) ** 2) / 2)
    assert np.all((1 - np.tan(phi) ** 2) / 2 < 0.5)


def test_thread_force_balance_matches_closed_forms():
    """The nut's force balance on a thread element, solved as a linear system, gives the
    raising torque F d_m/2 tan(λ + φ') and the lowering torque F d_m/2 tan(φ' − λ)."""
    for d, P, n, mu, alpha in [(40, 7, 1, 0.1, 15), (60, 12, 3, 0.1, 15), (32, 4, 2, 0.08, 0),
                               (25, 5, 1, 0.15, 15)]:
        dm = d - P / 2
        lam = sc.lead_angle(n * P, dm)
        phi = sc.friction_angle(mu, alpha, lam)
        up, down = sc.thread_force_balance(5000.0, dm, n * P, alpha, mu)
        assert float(up) == pytest.approx(sc.torque_raise_N_m(5000.0, dm, lam, phi), rel=1e-12)
        assert float(down) == pytest.approx(sc.torque_lower_N_m(5000.0, dm, lam, phi),
                                            rel=1e-10, abs=1e-12)


@pytest.mark.parametrize("d,P,d2,d3", [
    # ISO 2904 basic dimensions: pitch and minor diameters of the external thread
    (8, 1.5, 7.25, 6.2), (16, 4, 14.0, 11.5), (20, 4, 18.0, 15.5), (24, 5, 21.5, 18.5),
    (32, 6, 29.0, 25.0), (40, 7, 36.5, 32.0), (70, 10, 65.0, 59.0), (100, 12, 94.0, 87.0),
    (120, 14, 113.0, 104.0)])
def test_iso_trapezoidal_profile(d, P, d2, d3):
    assert sc.trapezoidal_mean_diameter_mm(d, P) == pytest.approx(d2)
    assert sc.trapezoidal_minor_diameter_mm(d, P) == pytest.approx(d3)
    assert sc.is_standard_trapezoidal(d, P)
    assert sc.size_warning(d, P) is None
    assert "nearest Tr 80x10" in sc.size_warning(78.98, 10.93)


# -- the motor and the lift ---------------------------------------------------------------
def test_catalogue_is_consistent():
    """Each motor: k_t = k_e (SI), and its rated power is the mechanical output at the
    rated current on its torque-speed line (within 1.5 %), below the maximum power."""
    for m in CATALOGUE.values():
        assert m.k_t_N_m_per_A == m.k_e_V_s_per_rad
        v, r, k = m.voltage_V, m.resistance_ohm, m.k_t_N_m_per_A
        p = k * (m.rated_current_A - m.no_load_current_A) * (v - r * m.rated_current_A) / k
        assert p == pytest.approx(m.rated_power_W, rel=0.015)
        assert p < v ** 2 / (4 * r)
        assert m.rated_current_A < 0.3 * v / r          # well below stall


def test_motor_steady_state_exact():
    """At I = T_r/k_t, ω = (V − R T_r/k_t)/k_e the state space is at rest (both
    derivatives zero), and the simulated lift ends on that current and speed."""
    for m in CATALOGUE.values():
        t_r = 0.4
        i = t_r / m.k_t_N_m_per_A
        w = (12.0 - m.resistance_ohm * t_r / m.k_t_N_m_per_A) / m.k_e_V_s_per_rad
        dw, di = dc.rhs(w, i, 12.0, t_r, m.k_t_N_m_per_A, m.k_e_V_s_per_rad,
                        m.resistance_ohm, 1e-3 * m.inductance_mH, 1e-4 * m.inertia_kg_cm2)
        assert abs(dw) < 1e-9 * w and abs(di) < 1e-9 * i
        assert dc.steady_state(12.0, t_r, m.k_t_N_m_per_A, m.k_e_V_s_per_rad,
                               m.resistance_ohm) == pytest.approx((i, w), rel=1e-15)
    p = design()
    s = ad.simulate("trapezoidal", p)
    # the resisting torque, independently: thread F d_m/2 tan(λ+φ'), collar, reduction
    lam_, phi_, _ = ref_screw(70, 10, 1, 0.10, 15.0)
    t_screw = 3120.0 * 0.0325 * math.tan(math.radians(lam_ + phi_)) + 3120 * 0.003 * 0.040
    t_r = t_screw / (40.0 * 0.90) + p["k_t_N_m_per_A"] * p["no_load_current_A"]
    assert s["running_current_A"] == pytest.approx(t_r / p["k_t_N_m_per_A"], rel=1e-9)
    w_end = s["speed_rad_s"][-1]
    assert w_end == pytest.approx((12.0 - p["resistance_ohm"] * t_r / p["k_t_N_m_per_A"])
                                  / p["k_e_V_s_per_rad"], rel=1e-8)


def test_required_power_formula():
    """Seed 000: P_req = F_n/η_tot · s/t; F_n = 4000 N, s = 50 mm, t = 5 s, η_tot = 0.30
    (the digest's illustrative inputs) is 133.33 W."""
    assert ad.required_power_W(4000.0, 0.30, 50.0, 5.0) == pytest.approx(133.333, abs=0.01)


def test_lift_energy_balance():
    """The simulated lift conserves energy: supply energy = work on the load through the
    screw and reduction (F s / η_tot, i.e. P_req·t) + motor friction + R∫I² + the
    kinetic and magnetic energy at the end."""
    p = design()
    s = ad.simulate("trapezoidal", p)
    q = cf(p)
    t, i, w = s["t"], s["current_A"], s["speed_rad_s"]
    k_t, r = p["k_t_N_m_per_A"], p["resistance_ohm"]
    # to the lift's end: append the final state
    t_end = s["lift_time_s"]
    load_work = q["required_power_W"] * t_end           # F s/η_tot
    angle = (50.0 / q["lead_mm"]) * 2 * math.pi * 40.0  # motor turns for the lift
    friction = k_t * p["no_load_current_A"] * angle
    # the hold phase (rotor at rest) is before t[0]: its copper loss from its current
    hold = np.linspace(0, t[0], 2001)
    tau_e = 1e-3 * p["inductance_mH"] / r
    i_hold = 12.0 / r * (1 - np.exp(-hold / tau_e))
    copper = r * (np.trapezoid(i_hold ** 2, hold) + np.trapezoid(i ** 2, t)
                  + i[-1] ** 2 * (t_end - t[-1]))
    kinetic = 0.5 * q["inertia_kg_m2"] * w[-1] ** 2
    magnetic = 0.5 * 1e-3 * p["inductance_mH"] * i[-1] ** 2
    total = load_work + friction + copper + kinetic + magnetic
    assert total == pytest.approx(s["energy_J"], rel=2e-4)


@pytest.mark.parametrize("over", [
    {},                                                        # over-damped start
    {"inertia_kg_cm2": 0.02, "screw_inertia_kg_cm2": 0.0, "inductance_mH": 2.0},  # under
    {"reduction": 12.0, "pitch_mm": 6.0, "starts": 2},
    {"load_N": 1500.0, "supply_voltage_V": 13.5},
])
def test_closed_form_matches_simulation(over):
    """The condensed lift (steady speed, the exact start-up corrections, the peak of the
    linear second-order response) against the integrated state space."""
    p = design(**over)
    q, s = cf(p), ad.simulate("trapezoidal", p)
    for k in ("lift_time_s", "mean_current_A", "mean_power_W", "energy_J", "peak_current_A",
              "running_current_A"):
        assert q[k] == pytest.approx(s[k], rel=1e-7), k
    # the peak lies between the running current and the stall current V/R
    assert q["running_current_A"] < q["peak_current_A"] < p["supply_voltage_V"] / \
        p["resistance_ohm"]


def test_seed000_prototype_range():
    """A realistic front design for seed 000's prototype lands in the range it measured:
    mean current 17–21 A and mean power 200–250 W at 12 V. Inputs: a 3120 N screw load
    (an A-segment front corner: (1100 kg x 0.62 / 2 − 35 kg) x g over a spring motion
    ratio 0.961), a hollow Tr 70x10 single-start screw (μ 0.10) around a 50 mm damper
    tube, thrust bearing μ 0.003 at 80 mm, 40:1 belt + gear reduction at 90 %, the
    catalogue's pm12-190 motor (k_t = k_e = 0.025, R = 0.10 Ω, L = 0.08 mH,
    J = 0.6 kg cm², I_0 = 2.5 A), 12 V."""
    p = design()
    s = ad.simulate("trapezoidal", p)
    assert 17.0 <= s["mean_current_A"] <= 21.0
    assert 200.0 <= s["mean_power_W"] <= 250.0
    assert 2.0 < s["lift_time_s"] < 6.0                  # a few seconds for 50 mm
    q = cf(p)
    assert q["self_locking_margin_deg"] > 0 and q["efficiency_raise"] < 0.5
    assert q["bore_clearance_mm"] == pytest.approx(70 - 10 - 1 - 4 - 50)


# -- exact derivatives ----------------------------------------------------------------------
VARS = ("diameter_mm", "pitch_mm", "reduction", "k_t_N_m_per_A", "resistance_ohm",
        "friction", "inertia_kg_cm2", "load_N")
OUTS = ("lift_time_s", "mean_power_W", "energy_J", "peak_current_A", "efficiency_raise",
        "self_locking_margin_deg", "bore_clearance_mm", "mean_current_A", "required_power_W")


@pytest.mark.parametrize("over", [{}, {"inertia_kg_cm2": 0.02, "screw_inertia_kg_cm2": 0.0,
                                       "inductance_mH": 2.0}])
def test_derivatives_match_finite_differences(over):
    base = design(**over)
    x = ca.SX.sym("x", len(VARS))
    p = dict(base) | {k: x[j] for j, k in enumerate(VARS)}
    out = ad.closed_form("trapezoidal", p)
    y = ca.vertcat(*(out[k] for k in OUTS))
    f = ca.Function("f", [x], [y, ca.jacobian(y, x)])
    x0 = np.array([base[k] for k in VARS], float)
    y0, jac = (np.array(v) for v in f(x0))
    assert np.allclose(y0.ravel(), [cf(base)[k] for k in OUTS], rtol=1e-12)
    for j in range(len(VARS)):
        h = 1e-6 * abs(x0[j])
        e = np.zeros_like(x0)
        e[j] = h
        fd = (np.array(f(x0 + e)[0]) - np.array(f(x0 - e)[0])).ravel() / (2 * h)
        scale = np.abs(y0.ravel()) / abs(x0[j]) + 1e-9
        assert np.all(np.abs(jac[:, j] - fd) <= 1e-5 * scale + 1e-6 * np.abs(fd)), VARS[j]


# -- the fuller lift (the verification model) ------------------------------------------------
def screw_ref(p, direction=1):
    """The screw + collar torque per newton of load, Shigley's closed forms written here
    (raise F d_m/2 tan(λ+φ'), lower F d_m/2 tan(φ'−λ)), N·m/N."""
    dm = p["diameter_mm"] - p["pitch_mm"] / 2
    lam_d, phi_d, _ = ref_screw(p["diameter_mm"], p["pitch_mm"], p["starts"], p["friction"],
                                15.0)
    lam, phi = math.radians(lam_d), math.radians(phi_d)
    thread = math.tan(lam + phi) if direction > 0 else math.tan(phi - lam)
    return 0.5e-3 * dm * thread + p["collar_friction"] * 0.5e-3 * p["collar_diameter_mm"]


def test_thread_drive_torque_shigley_example_8_1():
    """The lift model's force-balance torque (eliminated by hand, no friction angle) on
    Shigley's Example 8-1 (square thread 32x4 double start, f = 0.08, 6.4 kN): raising
    15.94 N m, lowering −0.466 N m."""
    assert float(sc.thread_drive_torque_N_m(6400.0, 30.0, 8.0, 0.0, 0.08, 1.0)) == \
        pytest.approx(15.94, abs=0.005)
    assert float(sc.thread_drive_torque_N_m(6400.0, 30.0, 8.0, 0.0, 0.08, -1.0)) == \
        pytest.approx(-0.466, abs=0.0005)
    # a 30° trapezoidal thread against Shigley's algebraic efficiency form
    lam, _, eta = ref_screw(40, 7, 1, 0.1, 15.0)
    t = float(sc.thread_drive_torque_N_m(1000.0, 36.5, 7.0, 15.0, 0.1, 1.0))
    assert 1000.0 * 7e-3 / (2 * math.pi * t) == pytest.approx(eta, rel=1e-12)


@pytest.mark.parametrize("direction", ["raise", "lower"])
def test_first_order_limit(direction):
    """Constant load, no current limit, a negligible inductance: the lift against the
    first-order analytic solution J ω̇ = k_t (V − k_e ω)/R − T_r,
    ω = ω_ss (1 − e^{−t/τ})
    with τ = R J/(k_t k_e), travel gear·ω_ss (t − τ (1 − e^{−t/τ})), charge
    (T_r t + J ω)/k_t; the resisting torque from Shigley's raising or lowering torque."""
    p = design(inductance_mH=1e-5)
    s = ad.simulate("trapezoidal", p, direction=direction)
    k_t, k_e, r, v = (p[k] for k in ("k_t_N_m_per_A", "k_e_V_s_per_rad", "resistance_ohm",
                                     "supply_voltage_V"))
    sign = 1 if direction == "raise" else -1
    t_r = 3120.0 * screw_ref(p, sign) / (40.0 * 0.90) + k_t * p["no_load_current_A"]
    lead = 10.0
    j = 1e-4 * (p["inertia_kg_cm2"] + (6.0 + 3120.0 / 9.80665 * (1e-1 * lead / (2 * math.pi))
                                       ** 2) / 40.0 ** 2)
    w_ss = (v - r * t_r / k_t) / k_e
    tau = r * j / (k_t * k_e)
    gear = lead / (2 * math.pi * 40.0)
    from scipy.optimize import brentq
    t = brentq(lambda t: gear * w_ss * (t - tau * (1 - math.exp(-t / tau))) - 50.0, 0, 100)
    assert s["lift_time_s"] == pytest.approx(t, rel=2e-6)
    assert s["speed_rad_s"][-1] == pytest.approx(w_ss * (1 - math.exp(-t / tau)), rel=1e-5)
    charge = (t_r * t + j * w_ss * (1 - math.exp(-t / tau))) / k_t
    assert s["energy_J"] == pytest.approx(v * charge, rel=2e-6)
    assert s["work_J"] == pytest.approx(3120.0 * 0.050, rel=1e-9)


def rising(lift=50.0, f0=3120.0, rise=0.06):
    """A load rising (convexly) by ``rise`` over the lift: F(s), and its nodes."""
    def f(s):
        return f0 * (1 + rise * (0.6 * s / lift + 0.4 * (s / lift) ** 2))
    return f, f(ad.load_nodes_mm(lift))


@pytest.mark.parametrize("limit,direction", [(None, "raise"), (45.0, "raise"),
                                              (45.0, "lower")])
def test_fuller_lift_conserves_energy(limit, direction):
    """A rising load and the supply's current limit: the supply's energy = copper loss
    R∫I² + motor friction + the seat's work ∫F ds through the screw (Shigley's torques,
    with the collar) and the reduction + the kinetic and magnetic energy at the end, each
    integrated here from the time series (trapezoid) and the load written here."""
    p = design()
    f, nodes = rising()
    s = ad.simulate("trapezoidal", p, load=nodes, current_limit_A=limit, direction=direction)
    k_t, r = p["k_t_N_m_per_A"], p["resistance_ohm"]
    ind = 1e-3 * p["inductance_mH"]
    t, i, w = s["t"], s["current_A"], s["speed_rad_s"]
    if limit is not None:
        assert s["peak_current_A"] == pytest.approx(limit, rel=1e-6)
    # the hold: the current rises towards min(V/R, I_lim) with the rotor at rest
    hold = np.linspace(0, t[0], 4001)
    i_hold = min(12.0 / r, limit or math.inf) * (1 - np.exp(-hold * r / ind))
    assert i_hold[-1] == pytest.approx(i[0], rel=1e-8)
    copper = r * (np.trapezoid(i_hold ** 2, hold) + np.trapezoid(i ** 2, t))
    ss = np.linspace(0, 50.0, 20001)
    seat = np.trapezoid(f(ss), ss) * 1e-3                       # ∫F ds, J
    assert s["work_J"] == pytest.approx(seat, rel=1e-9)
    sign = 1 if direction == "raise" else -1
    screw_eff = 10.0e-3 / (2 * math.pi * screw_ref(p, sign))    # work per screw work
    mech = seat / (screw_eff * 0.90)
    friction = k_t * p["no_load_current_A"] * 50.0 / (10.0 / (2 * math.pi * 40.0))
    kinetic = 0.5 * float(ad.inertia_kg_m2(p | {"load_N": float(f(0 if sign > 0 else 50))},
                                           10.0)) * w[-1] ** 2
    magnetic = 0.5 * ind * i[-1] ** 2
    total = copper + friction + mech + kinetic + magnetic
    assert total == pytest.approx(s["energy_J"], rel=3e-4)
    # the supply's energy is what the applied voltage delivers
    v_hold = min(12.0, r * (limit or math.inf))
    supplied = v_hold * np.trapezoid(i_hold, hold) + np.trapezoid(s["voltage_V"] * i, t)
    assert supplied == pytest.approx(s["energy_J"], rel=3e-4)


def test_rising_load_makes_the_verification_differ():
    """A 6 % load rise over the lift: the fuller lift differs measurably from the closed
    form (which holds the start load), and matches the quasi-steady integral written
    here (steady current and speed at each seat position, plus the start-up's hold and
    lag from the closed form at the start load) to 0.05 %."""
    p = design()
    f, nodes = rising()
    s = ad.simulate("trapezoidal", p, load=nodes)
    q = cf(p)
    k_t, k_e, r = p["k_t_N_m_per_A"], p["k_e_V_s_per_rad"], p["resistance_ohm"]
    ss = np.linspace(0, 50.0, 4001)
    i_ss = (f(ss) * screw_ref(p) / 36.0 + k_t * p["no_load_current_A"]) / k_t
    speed = (12.0 - r * i_ss) / k_e * 10.0 / (2 * math.pi * 40.0)       # mm/s
    dt = 1.0 / speed
    t_move = np.trapezoid(dt, ss)
    charge = np.trapezoid(i_ss * dt, ss)
    t_cf_start = q["lift_time_s"] - 50.0 / q["lift_speed_mm_per_s"]     # hold + lag
    e_cf_start = q["energy_J"] - 12.0 * q["running_current_A"] * 50.0 / \
        q["lift_speed_mm_per_s"]
    assert s["lift_time_s"] == pytest.approx(t_move + t_cf_start, rel=5e-4)
    assert s["energy_J"] == pytest.approx(12.0 * charge + e_cf_start, rel=5e-4)
    d_time = s["lift_time_s"] / q["lift_time_s"] - 1
    d_energy = s["energy_J"] / q["energy_J"] - 1
    d_run = s["running_current_A"] / q["running_current_A"] - 1
    assert 0.002 < d_time < 0.01             # measured: +0.46 %
    assert 0.02 < d_energy < 0.04            # measured: +2.69 %
    assert 0.04 < d_run < 0.07               # measured: +5.23 % (the end load, 6 % up)


def test_a_current_limit_clips_the_start_up():
    """A 45 A supply limit: the start-up peak (105 A unlimited) is clipped to the limit,
    and the lift takes longer than the closed form (which knows no limit) says."""
    p = design()
    q, s = cf(p), ad.simulate("trapezoidal", p, current_limit_A=45.0)
    assert q["peak_current_A"] > 100.0
    assert s["peak_current_A"] == pytest.approx(45.0, rel=1e-8)
    assert s["current_A"].max() <= 45.0 * (1 + 1e-8)
    assert s["lift_time_s"] / q["lift_time_s"] - 1 > 0.003      # measured: +0.38 %
    # a limit below the running current cannot lift it
    stuck = ad.simulate("trapezoidal", p, current_limit_A=0.9 * q["running_current_A"])
    assert stuck["lift_time_s"] == math.inf
