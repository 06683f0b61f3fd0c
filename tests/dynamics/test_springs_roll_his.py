"""Springs, roll, pitch and HIS relations against the seeds' tables and closed forms;
the lateral-acceleration ramp against conservation laws; CasADi derivatives against
finite differences; the minicar rates study end to end."""

import math
import re

import casadi as ca
import numpy as np
import pytest

from conftest import ROOT, study_refused
from suspopt.cli.main import main
from suspopt.dynamics import his, roll, springs
from suspopt.dynamics.roll_ramp import CornerCurves, RampAxle, RollRamp
from suspopt.geometry import load_hardpoints
from suspopt.kinematics.solver import CornerSolver

g = 9.80665
STUDY = ROOT / "studies" / "minicar_rates.toml"


# -- seed 001, Tables 18 and 19 ----------------------------------------------------------
@pytest.mark.parametrize("k_wheel,k_ride,defl,mr,preload", [
    (13.46, 12.61, 13.7, 0.540, 2511.0),     # front
    (18.57, 16.99, 9.9, 0.639, 2122.0),      # rear
])
def test_seed001_table18(k_wheel, k_ride, defl, mr, preload):
    assert springs.series_rate(k_wheel, 200.0) == pytest.approx(k_ride, abs=0.006)
    # Eq. 7 with the passenger's 75 kg over four corners
    assert springs.static_deflection_mm(75 / 4, k_wheel) == pytest.approx(defl, abs=0.05)
    # the preload carries the driver-only sprung corner mass 157 - 18.75 kg
    assert springs.spring_force_N(157 - 18.75, mr) == pytest.approx(preload, abs=1.0)


def test_seed001_eq10_rear_spring_rate():
    # (18.57 - 6.5e-4 * 2122) / 0.639² - 19.31 = 22.79; the thesis prints 22.65 (0.6 %)
    k = springs.spring_rate_for_wheel_rate(18.57, 0.639, 2122.0, 6.5e-4, 19.31)
    assert k == pytest.approx(22.65, rel=0.01)
    back = springs.wheel_rate(k, 0.639, 2122.0, 6.5e-4, 19.31)
    assert back == pytest.approx(18.57, rel=1e-12)


@pytest.mark.parametrize("k_wheel,expected", [(13.46, 198.0), (18.57, 273.0)])
def test_seed001_table19(k_wheel, expected):
    assert roll.wheel_pair_roll_stiffness(k_wheel, 1300.0) == pytest.approx(expected, rel=0.005)


def test_seed001_pitch_gradient():
    # Eqs. 11-13: laden 700 kg, h 350 mm, L 2350 mm, K_ride from Table 18, no anti-dive;
    # 1.72 deg/g by hand (511.4 N per corner over 12.61 and 16.99 N/mm), printed 1.78
    pg = roll.pitch_gradient_deg_per_g(700.0, 350.0, 2350.0, (13.46, 18.57), (200.0, 200.0),
                                       (0.0, 0.0))
    by_hand = math.degrees((700 * g * 0.35 / 2.35 / 2) * (1 / 12.61 + 1 / 16.99) / 2350)
    assert pg == pytest.approx(by_hand, rel=2e-3)
    assert pg == pytest.approx(1.78, rel=0.05)
    # a 100 % anti-dive front and anti-lift rear leave only the tyres
    only_tyres = roll.pitch_gradient_deg_per_g(700.0, 350.0, 2350.0, (13.46, 18.57),
                                               (200.0, 200.0), (100.0, 100.0))
    assert only_tyres == pytest.approx(math.degrees(2 * 700 * g * 0.35 / 2.35 / 2 / 200
                                                    / 2350), rel=1e-12)


# -- seed 002 ---------------------------------------------------------------------------
def test_seed002_roll_gradient_and_spring_sizing():
    # K_roll 5015 N m/deg, M_s 1000 kg, h 0.722 m: 1.45 deg/g with the gravity term
    assert roll.roll_gradient_deg_per_g(1000.0, 722.0, 5015.0) == pytest.approx(1.45, abs=0.005)
    # 1.5 Hz on 500 kg: K_w = 44413 N/m; and back
    assert springs.rate_for_frequency(1.5, 500.0) == pytest.approx(44.413, abs=0.001)
    assert springs.natural_frequency_hz(44.413, 500.0) == pytest.approx(1.5, abs=1e-4)


def test_his_gas_state_model2():
    # Model 2: V 0.2 l, precharge 50 bar with the fluid chamber empty, 0.1 l of liquid,
    # k = 1.4: p = (50e5 + 101325) * 2^1.4 = 134.62 bar absolute (by hand)
    p, v_gas = his.gas_state(0.2, 50.0, 0.1, 1.4)
    assert p == pytest.approx(5101325.0 * 2 ** 1.4, rel=1e-12)
    assert p / 1e5 == pytest.approx(134.6, abs=0.05)
    assert v_gas == pytest.approx(1e-4)


def test_his_modes_against_the_chamber_volume_matrix():
    """Second formulation: line volume changes dV = B x for the cylinder strokes
    x = (x_L, x_R), pressures dp = -beta dV, cylinder forces F = -B^T dp: K = beta B^T B;
    its eigenvectors are heave (1, 1) and roll (1, -1)."""
    R, r, beta = 28.0, 7.5, 3e11
    a_p, a_r = math.pi * (R / 1000) ** 2, math.pi * (r / 1000) ** 2
    a_u, a_d = a_p, a_p - a_r
    # line 1: upper chamber left, lower chamber right; line 2 the others
    B = np.array([[-a_u, a_d], [a_d, -a_u]])
    K = beta * B.T @ B
    heave, roll_ = his.mode_stiffness(R, r, beta)
    assert K @ [1, 1] == pytest.approx(heave * np.array([1, 1]), rel=1e-12)
    assert K @ [1, -1] == pytest.approx(roll_ * np.array([1, -1]), rel=1e-12)
    assert roll_ / heave == pytest.approx(((2 * a_p - a_r) / a_r) ** 2, rel=1e-12)


def test_his_decouples_heave_and_roll_seed002():
    """Seed 002 validation 10 (Model 2 on the 126114 N/m spring axle, MR 1.685 wheel to
    spring): the parallel-travel rate close to 41847 N/m and the opposite-travel rate
    well above 4x it, tyres (300 kN/m) in series as in the thesis' wheel-input tests."""
    mr_cyl = 1 / 1.685
    heave, roll_m = his.mode_stiffness(28.0, 7.5, his.line_stiffness(0.2, 50.0, 0.1))
    k_spring = 126114.0 * mr_cyl ** 2
    k_p = springs.series_rate(k_spring + heave * mr_cyl ** 2, 300000.0)
    k_o = springs.series_rate(k_spring + roll_m * mr_cyl ** 2, 300000.0)
    assert k_p == pytest.approx(41847.0, rel=0.10)
    assert k_o >= 4 * k_p


# -- tyres in roll: suspension and tyres in series ----------------------------------------
def _design_roll_gradient(m, ff, h_cg, L, mu, r, rc, k_susp, k_tyre):
    """DESIGN.md's condensed roll gradient by hand (numpy), deg/g: sprung mass and its CG
    height, the roll axis at the sprung CG's station, each axle's K_s, K_t in series by
    their compliances."""
    m_sf, m_sr = m * ff - 2 * mu, m * (1 - ff) - 2 * mu
    m_s = m_sf + m_sr
    h_s = (m * h_cg - 4 * mu * r) / m_s
    a_s = L * m_sr / m_s
    arm = (h_s - (rc[0] + (rc[1] - rc[0]) * a_s / L)) / 1000
    per_rad = 180 / math.pi
    k = sum(1 / (1 / (ks * per_rad) + 1 / (kt * per_rad)) if kt else ks * per_rad
            for ks, kt in zip(k_susp, k_tyre))                              # N m/rad
    mgh = m_s * g * arm
    return np.degrees(mgh / (k - mgh))


def test_tyre_roll_stiffness_and_series_closed_form():
    """The tyres' k_t·t²/2 and the series stiffness against compliances added by hand;
    seed 001's Table 19 axles (273 + 273 N m/deg) on 200 N/mm tyres: about 10 % more roll
    than with rigid tyres (the issue's 10-12 %)."""
    kt = roll.tyre_roll_stiffness(200.0, 1300.0)
    assert kt == pytest.approx(200e3 * 1.3 ** 2 / 2 * math.pi / 180, rel=1e-12)   # 2949.6
    assert roll.series_roll_stiffness(273.0, kt) == pytest.approx(1 / (1 / 273 + 1 / kt),
                                                                  rel=1e-12)
    axles = {a: dict(track_mm=1300.0, unsprung_mass_kg=18.0, roll_stiffness=273.0,
                     rc_height_mm=rc, loaded_radius_mm=343.0, tyre_roll_stiffness=kt)
             for a, rc in (("front", 99.4), ("rear", 25.4))}
    lt = roll.LoadTransfer(700.0, 0.5, 350.0, 2350.0, axles)
    ref = _design_roll_gradient(700.0, 0.5, 350.0, 2350.0, 18.0, 343.0, (99.4, 25.4),
                                (273.0, 273.0), (kt, kt))
    assert lt.roll_deg_per_g == pytest.approx(ref, rel=1e-12)
    rigid = roll.LoadTransfer(700.0, 0.5, 350.0, 2350.0, {
        a: {k: v for k, v in ax.items() if k != "tyre_roll_stiffness"} for a, ax in axles.items()})
    assert rigid.roll_deg_per_g == pytest.approx(_design_roll_gradient(
        700.0, 0.5, 350.0, 2350.0, 18.0, 343.0, (99.4, 25.4), (273.0, 273.0), (None, None)),
        rel=1e-12)
    assert 1.09 < lt.roll_deg_per_g / rigid.roll_deg_per_g < 1.12
    # the elastic part of each axle's transfer goes through its series stiffness
    phi = lt.roll_deg_per_g
    k_a = 1 / (1 / 273 + 1 / kt)
    front = (k_a * phi + g * (lt.m_sf * 99.4 + 36.0 * 343.0) / 1000) / 1.3
    assert lt.transfer_N["front"] == pytest.approx(front, rel=1e-12)


def test_seed002_his_roll_gradient_through_the_tyres():
    """Seed 002's Model 2 HIS on its rear axle (M_s 1000 kg, h 0.722 m, t 1.82 m, springs
    126114 N/m at MR 1.685, tyres 300 kN/m), as a car of two such axles: with rigid tyres
    the gas springs leave 0.16 deg/g (the issue's 0.15), through the tyres 0.99 (the
    issue's about 0.95), the tyres alone 0.83; the thesis measures 1.41-1.45 (its K_roll
    5015 N m/deg) and targets 1.5. By hand: polytropic gas, (2A_p - A_r)², t²/2."""
    a_p, a_r = math.pi * 0.028 ** 2, math.pi * 0.0075 ** 2
    p = (50e5 + 101325) * 2 ** 1.4                          # 0.1 l of liquid in 0.2 l
    k_cyl = 1.4 * p / 1e-4 * (2 * a_p - a_r) ** 2            # N/m at the cylinder
    mr = 1 / 1.685
    k_his = k_cyl * mr ** 2 * 1.82 ** 2 / 2                   # N m/rad at the wheels
    k_springs = 126114 * mr ** 2 * 1.82 ** 2 / 2
    k_tyres = 300000 * 1.82 ** 2 / 2
    mgh = 1000 * g * 0.722
    by_hand = {"rigid": np.degrees(mgh / (k_his + k_springs - mgh)),
               "series": np.degrees(mgh / (1 / (1 / (k_his + k_springs) + 1 / k_tyres) - mgh)),
               "tyres": np.degrees(mgh / (k_tyres - mgh))}
    his_roll = his.his_rates(28.0, 7.5, 0.2, 50.0, 0.1, mr, 1820.0)[1]
    assert his_roll == pytest.approx(math.radians(k_his), rel=1e-12)
    k_s = roll.wheel_pair_roll_stiffness(126.114 * mr ** 2, 1820.0) + his_roll
    out = {}
    for case, kt in (("rigid", None), ("series", roll.tyre_roll_stiffness(300.0, 1820.0))):
        axles = {a: dict(track_mm=1820.0, unsprung_mass_kg=0.0, roll_stiffness=k_s,
                         rc_height_mm=0.0, loaded_radius_mm=350.0, tyre_roll_stiffness=kt)
                 for a in ("front", "rear")}
        out[case] = roll.LoadTransfer(2000.0, 0.5, 722.0, 2800.0, axles).roll_deg_per_g
        assert out[case] == pytest.approx(by_hand[case], rel=1e-12)
    assert out["rigid"] == pytest.approx(0.16, abs=0.01)
    assert out["series"] == pytest.approx(0.99, abs=0.01)
    assert by_hand["tyres"] < out["series"] < 1.41            # below the thesis' measure


# seed 002 Table 6.2, copied from the digest: roll rate deg/s, T_dam N m, c N m/(deg/s)
TABLE_6_2 = [(0.5, 9, 18), (1, 32, 32), (1.5, 59, 39.3), (3, 147, 49), (5, 298, 59.6),
             (7.5, 550, 73.3), (10, 855, 85.5), (12.5, 1230, 98.4), (15, 1650, 110)]


def test_his_roll_damping_against_seed002_table_6_2():
    """The HIS roll damping torque is the table's: every row within 15 % (the worst the
    9 N m at 0.5 deg/s), from 3 deg/s up within 6 %; the digest's own fit 28.8·ω^1.484;
    the log-log slope between the end rows as the table's (not the orifice law's 2);
    Eq. 6.8's coefficient column; odd in the rate."""
    for w, t, c in TABLE_6_2:
        assert his.roll_damping_torque(w) == pytest.approx(t, rel=0.15 if w < 3 else 0.06)
        assert his.roll_damping_coefficient(w) == pytest.approx(c, rel=0.15 if w < 3 else 0.06)
        assert his.roll_damping_torque(w) == pytest.approx(28.8 * w ** 1.484, rel=5e-3)
    slope = math.log(his.roll_damping_torque(15.0) / his.roll_damping_torque(1.0)) / math.log(15)
    assert slope == pytest.approx(math.log(1650 / 32) / math.log(15), abs=0.03)   # 1.456
    assert his.roll_damping_torque(-5.0) == -his.roll_damping_torque(5.0)


# -- load transfer: the moment balance --------------------------------------------------
def test_load_transfer_balances_the_overturning_moment():
    """Sum of (transfer x track) = m g h_cg + m_s g h phi per g (the rolled CG's shift),
    whatever the split; and a stiffer front takes a larger share."""
    axles = {"front": dict(track_mm=1500, unsprung_mass_kg=40, roll_stiffness=900,
                           rc_height_mm=80, loaded_radius_mm=320),
             "rear": dict(track_mm=1480, unsprung_mass_kg=45, roll_stiffness=500,
                          rc_height_mm=120, loaded_radius_mm=330)}
    lt = roll.LoadTransfer(1500.0, 0.58, 550.0, 2700.0, axles)
    total = sum(lt.transfer_N[a] * axles[a]["track_mm"] / 1000 for a in axles)
    phi = math.radians(lt.roll_deg_per_g)
    assert total == pytest.approx(1500 * g * 0.55 + lt.m_s * g * lt.arm_mm / 1000 * phi,
                                  rel=1e-12)
    stiffer = dict(axles, front=dict(axles["front"], roll_stiffness=1500))
    assert roll.LoadTransfer(1500.0, 0.58, 550.0, 2700.0, stiffer).lltd_front > lt.lltd_front


def test_bar_roll_stiffness_by_virtual_work():
    """A bar twisted by IR t phi / lever stores k theta²/2: its roll stiffness is the
    second derivative of that energy in phi, by finite differences."""
    k_bar, lever, ir, t = 3000.0, 250.0, 0.8, 1500.0
    energy = lambda phi: 0.5 * k_bar * (ir * t * phi / lever) ** 2          # noqa: E731
    h = 1e-4
    k_fd = (energy(h) - 2 * energy(0.0) + energy(-h)) / h ** 2              # N m/rad
    assert roll.bar_roll_stiffness(k_bar, lever, ir, t) == pytest.approx(
        k_fd * math.pi / 180, rel=1e-6)
    # a 20 mm solid steel bar, 1 m active: G J / L = 79300 * pi 20^4/32 / 1000 N mm
    assert roll.bar_torsional_rate(20.0, 1000.0) == pytest.approx(
        79300 * math.pi * 20 ** 4 / 32 / 1000 / 1000, rel=1e-12)


# -- the ramp -----------------------------------------------------------------------------
@pytest.fixture(scope="module")
def minicar_ramp():
    axles = {}
    for a, f in (("front", "minicar_front.toml"), ("rear", "minicar_rear.toml")):
        s = CornerSolver(load_hardpoints(ROOT / "hardpoints" / f))
        zs = np.arange(-50.0, 50.5, 1.0)
        table = s.metrics(s.solve(zs))
        axles[a] = (CornerCurves.from_table(table, s.design()["contact_point_x_mm"], 343.0),
                    s.design())
    return axles


def test_ramp_conserves_forces_and_moments(minicar_ramp):
    ax = {a: RampAxle(c, 30.0, 18.0, 100.0 if a == "front" else 0.0)
          for a, (c, _) in minicar_ramp.items()}
    ramp = RollRamp(ax, 700.0, 0.5, 350.0)
    res = ramp.run(np.linspace(0.0, 0.3, 4))
    fz = sum(res.fz_N.values())
    fy = res.fy_N["front"] + res.fy_N["rear"]
    assert fz == pytest.approx(np.full(4, 700 * g), rel=1e-8)
    assert fy == pytest.approx(700 * g * res.ay_g, rel=1e-8, abs=1e-6)
    # the lateral forces split as the static axle loads (yaw equilibrium about the CG)
    assert res.fy_N["front"][1:] / fy[1:] == pytest.approx(0.5, abs=2e-3)
    # the outer (right) wheels carry more; camber to ground of the outer wheel follows roll
    assert np.all(np.diff(res.fz_N["front", "right"]) > 0)
    assert res.roll_gradient_deg_per_g > 0


def test_ramp_matches_the_condensed_formula_where_both_are_exact(minicar_ramp):
    """With no unsprung mass and a near-rigid front bar the body barely rolls, the roll
    centres stay put and the condensed relation holds exactly: the two agree."""
    ax = {a: RampAxle(c, 30.0, 0.0, 1e5 if a == "front" else 0.0)
          for a, (c, _) in minicar_ramp.items()}
    res = RollRamp(ax, 700.0, 0.5, 350.0).run(np.linspace(0.0, 0.2, 3))
    lt = roll.LoadTransfer(700.0, 0.5, 350.0, 2350.0, {
        a: dict(track_mm=2 * d["half_track_mm"], unsprung_mass_kg=0.0, loaded_radius_mm=343,
                roll_stiffness=roll.wheel_pair_roll_stiffness(
                    springs.wheel_rate(30.0, d["spring_mr"], springs.spring_force_N(
                        175.0, d["spring_mr"]), d["spring_mr_gradient_per_mm"]),
                    2 * d["half_track_mm"]) + (1e5 if a == "front" else 0.0),
                rc_height_mm=d["rc_height_mm"]) for a, (_, d) in minicar_ramp.items()})
    assert res.roll_gradient_deg_per_g == pytest.approx(lt.roll_deg_per_g, rel=1e-3)
    assert res.lltd_front == pytest.approx(lt.lltd_front, rel=1e-3)


def _linear_roll(minicar_ramp, unsprung, bar, kt):
    """The two-axle linear roll model by hand, tyres as vertical springs: body roll to the
    ground phi = each axle's suspension roll plus its tyres' roll, the tyres carrying the
    axle's whole transfer moment M_a (elastic E_a + geometric + unsprung G_a), so
    E_a = K_a (phi - G_a/K_ta) and sum E_a = m_s g h (1 + phi): phi = (m_s g h +
    sum K_a G_a/K_ta) / (sum K_a - m_s g h). Returns (phi deg/g, DESIGN.md's condensed
    phi without the G_a/K_ta terms)."""
    per_rad = 180 / math.pi
    axles = {}
    for a, (_, d) in minicar_ramp.items():
        mr, t = d["spring_mr"], 2 * d["half_track_mm"]
        kw = springs.wheel_rate(30.0, mr, springs.spring_force_N(175.0 - unsprung, mr),
                                d["spring_mr_gradient_per_mm"])
        axles[a] = dict(track_mm=t, unsprung_mass_kg=unsprung, loaded_radius_mm=343.0,
                        rc_height_mm=d["rc_height_mm"],
                        roll_stiffness=roll.wheel_pair_roll_stiffness(kw, t)
                        + (bar if a == "front" else 0.0),
                        tyre_roll_stiffness=roll.tyre_roll_stiffness(kt, t))
    lt = roll.LoadTransfer(700.0, 0.5, 350.0, 2350.0, axles)
    ks = {a: ax["roll_stiffness"] * per_rad for a, ax in axles.items()}
    kt_r = {a: kt * 1000 * (ax["track_mm"] / 1000) ** 2 / 2 for a, ax in axles.items()}
    ka = {a: 1 / (1 / ks[a] + 1 / kt_r[a]) for a in axles}
    G = {a: g * ((lt.m_sf if a == "front" else lt.m_sr) * axles[a]["rc_height_mm"]
                 + 2 * unsprung * 343.0) / 1000 for a in axles}
    mgh = lt.m_s * g * lt.arm_mm / 1000
    phi = (mgh + sum(ka[a] * G[a] / kt_r[a] for a in axles)) / (sum(ka.values()) - mgh)
    return math.degrees(phi), lt.roll_deg_per_g


def test_ramp_with_tyres_against_the_linear_two_axle_model(minicar_ramp):
    """Tyres of 200 N/mm as vertical springs at the contact points: with no unsprung mass
    and a near-rigid front bar (small roll, the roll centres stay put) the ramp's body
    roll is the linear model's by hand, tyre roll included; each tyre's load change is
    its rate times its deflection; the forces still balance. DESIGN.md's condensed
    formula, whose tyres roll only under the elastic moment, is below both (the front
    roll centre's geometric transfer deflects the tyres too)."""
    ax = {a: RampAxle(c, 30.0, 0.0, 1e5 if a == "front" else 0.0, 200.0)
          for a, (c, _) in minicar_ramp.items()}
    res = RollRamp(ax, 700.0, 0.5, 350.0).run(np.linspace(0.0, 0.2, 3))
    by_hand, condensed = _linear_roll(minicar_ramp, 0.0, 1e5, 200.0)
    assert res.roll_gradient_deg_per_g == pytest.approx(by_hand, rel=5e-3)
    assert condensed < 0.9 * res.roll_gradient_deg_per_g
    for k in res.fz_N:
        assert res.fz_N[k] - res.fz_N[k][0] == pytest.approx(
            200.0 * (res.tyre_deflection_mm[k] - res.tyre_deflection_mm[k][0]), rel=1e-7,
            abs=1e-6)
    assert sum(res.fz_N.values()) == pytest.approx(np.full(3, 700 * g), rel=1e-8)
    assert res.fy_N["front"] + res.fy_N["rear"] == pytest.approx(700 * g * res.ay_g,
                                                                 rel=1e-8, abs=1e-6)
    # the rigid-tyre ramp on the same car rolls less by the tyres' share
    rigid = RollRamp({a: RampAxle(c, 30.0, 0.0, 1e5 if a == "front" else 0.0)
                      for a, (c, _) in minicar_ramp.items()}, 700.0, 0.5, 350.0)
    assert rigid.run(np.linspace(0.0, 0.2, 3)).roll_gradient_deg_per_g < \
        0.2 * res.roll_gradient_deg_per_g


@pytest.mark.parametrize("unsprung,rel", [(0.0, 3e-3), (18.0, 1e-2)])
def test_ramp_tyre_share_of_roll_on_the_minicar(minicar_ramp, unsprung, rel):
    """Seed 001's springs and bar (30 N/mm, 75 N m/deg; without and with its 18 kg
    wheels): the tyres add the same share of roll in the ramp (tyres against rigid) as in
    the linear model (series against rigid), about 9 %: the issue's 10-12 % too little
    roll with rigid tyres. (The wheels' own overturning couple, which the linear model
    leaves out, moves the share by 0.5 %.)"""
    def ramp_roll(kt):
        ax = {a: RampAxle(c, 30.0, unsprung, 75.0 if a == "front" else 0.0, kt)
              for a, (c, _) in minicar_ramp.items()}
        return RollRamp(ax, 700.0, 0.5, 350.0).run(np.linspace(0.0, 0.2, 3)) \
            .roll_gradient_deg_per_g
    ratio_ramp = ramp_roll(200.0) / ramp_roll(None)
    by_hand, _ = _linear_roll(minicar_ramp, unsprung, 75.0, 200.0)
    _, rigid = _linear_roll(minicar_ramp, unsprung, 75.0, 1e12)
    assert ratio_ramp == pytest.approx(by_hand / rigid, rel=rel)
    assert 1.07 < ratio_ramp < 1.12


# -- exact derivatives of the relations the NLP uses -------------------------------------
def _fd_check(fn, x0, rel=1e-5):
    x = ca.SX.sym("x", len(x0))
    e = fn(*[x[i] for i in range(len(x0))])
    J = np.array(ca.Function("J", [x], [ca.jacobian(e, x)])(x0)).ravel()
    for i in range(len(x0)):
        h = 1e-6 * max(1.0, abs(x0[i]))
        up, dn = list(x0), list(x0)
        up[i] += h
        dn[i] -= h
        fd = (fn(*up) - fn(*dn)) / (2 * h)
        assert J[i] == pytest.approx(fd, rel=rel, abs=1e-9), i


def test_derivatives_against_finite_differences():
    _fd_check(lambda k, mr, m, dmr, kt: springs.natural_frequency_hz(springs.series_rate(
        springs.wheel_rate(k, mr, springs.spring_force_N(m, mr), dmr), kt), m),
        [30.0, 0.55, 150.0, 2e-4, 200.0])

    def lltd(kf, kr, rcf, rcr, m):
        axles = {"front": dict(track_mm=1300, unsprung_mass_kg=18, roll_stiffness=kf,
                               rc_height_mm=rcf, loaded_radius_mm=343),
                 "rear": dict(track_mm=1300, unsprung_mass_kg=18, roll_stiffness=kr,
                              rc_height_mm=rcr, loaded_radius_mm=343)}
        lt = roll.LoadTransfer(m, 0.5, 350.0, 2350.0, axles)
        return lt.lltd_front + lt.roll_deg_per_g
    _fd_check(lltd, [300.0, 250.0, 99.0, 25.0, 700.0])
    _fd_check(lambda rp, rr, v, p, vl: sum(his.his_rates(rp, rr, v, p, vl, 0.6, 1800.0)),
              [28.0, 7.5, 0.2, 50.0, 0.1])
    _fd_check(lambda m, h, kwf, kwr, ad: roll.pitch_gradient_deg_per_g(
        m, h, 2350.0, (kwf, kwr), (200.0, 200.0), (ad, 10.0)), [700.0, 350.0, 13.0, 18.0, 30.0])


# -- the example study ----------------------------------------------------------------------
@pytest.fixture(scope="module")
def rates_run(example_run):
    return example_run(STUDY.name)[:2]


def test_minicar_rates_meets_its_targets_verified(rates_run):
    code, doc = rates_run
    assert code == 0 and doc["status"] == "optimal"
    assert all(t["pass"] for t in doc["targets"]), doc["targets"]
    roll_t = [t for t in doc["targets"] if t["name"].startswith("roll_gradient")]
    assert all(t["verified"] <= 3.0 for t in roll_t)


def test_minicar_rates_optimum_by_closed_form(rates_run):
    """The softest front spring that keeps the laden added deflection at 15 mm (less the
    NLP's default margin, 1e-3 of the unit's 10 mm): the wheel rate is 18.75 kg g /
    14.99 mm; Eq. 10 turns it into the spring rate with the kinematics' motion ratio and
    the laden spring force."""
    _, doc = rates_run
    d = CornerSolver(load_hardpoints(ROOT / "hardpoints" / "minicar_front.toml")).design()
    mr, dmr = d["spring_mr"], d["spring_mr_gradient_per_mm"]
    k_wheel = 18.75 * g / (15.0 - 0.01)
    laden_corner = 700 / 4 - 18.0
    k = (k_wheel - dmr * laden_corner * g / mr) / mr ** 2
    front = next(v for v in doc["variables"] if v["name"] == "axle.front.spring_rate_N_per_mm")
    assert front["optimised"] == pytest.approx(k, rel=1e-6)
    ratio = next(t for t in doc["targets"] if t["name"] == "ride_frequency_ratio@laden")
    assert ratio["predicted"] == pytest.approx(1.151, abs=1e-6)      # 1.15 + the margin
    assert 1.15 <= ratio["verified"] < ratio["predicted"]           # the 2-DOF body modes


def test_minicar_rates_roll_gradient_through_the_tyres(rates_run):
    """The optimum's unladen roll gradient (the NLP's) is DESIGN.md's formula by hand on
    the reported suspension and tyre roll stiffnesses (k_t·t²/2 of 200 N/mm on 1.3 m)
    and roll centres: the tyres in series."""
    _, doc = rates_run
    q = doc["quantities"]
    kt = 200e3 * 1.3 ** 2 / 2 * math.pi / 180
    assert q["front.tyre_roll_stiffness_N_m_per_deg"] == pytest.approx(kt, rel=1e-9)
    assert q["rear.tyre_roll_stiffness_N_m_per_deg"] == pytest.approx(kt, rel=1e-9)
    ref = _design_roll_gradient(625.0, 0.5, 350.0, 2350.0, 18.0, 343.0,
                                (q["front.rc_height_mm"], q["rear.rc_height_mm"]),
                                (q["front.roll_stiffness_N_m_per_deg"],
                                 q["rear.roll_stiffness_N_m_per_deg"]), (kt, kt))
    t = next(t for t in doc["targets"] if t["name"] == "roll_gradient_deg_per_g@unladen")
    assert t["predicted"] == pytest.approx(ref, rel=1e-9)
    assert t["verified"] <= 3.0


BAD = [
    ("mass needed", lambda s: s.replace("unsprung_mass_kg = 18.0\n", "", 1),
     r"front\.added_deflection_mm@laden needs axle\.front\.unsprung_mass_kg"),
    ("rod above piston", lambda s: s + "\n[axle.rear.his]\npiston_radius_mm = 10.0\n"
     "rod_radius_mm = 12.0\naccumulator_volume_l = 0.2\nprecharge_bar = 50.0\n"
     "liquid_volume_l = 0.1\n", r"axle\.rear\.his: rod_radius_mm 12 must be below"),
    ("bar twice", lambda s: s.replace("arb_N_m_per_deg = 75.0", "arb_N_m_per_deg = 75.0\n"
                                      "bar = { lever_mm = 200.0, diameter_mm = 20.0, "
                                      "active_length_mm = 900.0 }"),
     r"axle\.front: give arb_N_m_per_deg or \[bar\], not both"),
    ("margin closes band", lambda s: s.replace("max = 15.0\n", "max = 15.0\nmin = 14.0\n"
                                               "margin = 1.0\n", 1),
     r"targets\[0\]: margin 1 closes the band"),
]


@pytest.mark.parametrize("name,edit,pattern", BAD, ids=[b[0] for b in BAD])
def test_bad_rates_study(capsys, tmp_path, name, edit, pattern):
    text = STUDY.read_text().replace('"../hardpoints/', f'"{ROOT}/hardpoints/')
    study_refused(capsys, tmp_path, edit(text), pattern, "check")


# -- the convex rate layer -------------------------------------------------------------------
def _study(tmp_path, text):
    f = tmp_path / "s.toml"
    f.write_text(text.replace('"../hardpoints/', f'"{ROOT}/hardpoints/'))
    from suspopt.study.loader import load_study
    return load_study(f)


def test_convex_layer_and_ipopt_agree(tmp_path):
    """The same study by cvxpy (Clarabel: the frequency ratio is conic) and by IPOPT."""
    from suspopt.optimise.nlp import solve
    from suspopt.optimise.rates import RateLayer

    problem = _study(tmp_path, STUDY.read_text()).problem()
    convex, ipopt = RateLayer(problem).solve(), solve(problem)
    assert convex.status == ipopt.status == "optimal"
    assert "Clarabel" in convex.message
    for v in problem.variables:
        assert convex.values[v.path] == pytest.approx(ipopt.values[v.path], rel=1e-6), v.path
    assert convex.objective == pytest.approx(ipopt.objective, rel=1e-7)


def test_convex_layer_qp_by_osqp_agrees_with_ipopt(tmp_path):
    """Without the ratio and roll-gradient targets the layer is a QP (OSQP); an LLTD band
    joins in, its axle stiffnesses (suspension and tyres in series) linearised and the QP
    repeated to the fixed point: IPOPT's optimum of the exact constraint."""
    from suspopt.optimise.nlp import solve
    from suspopt.optimise.rates import RateLayer

    text = re.sub(r'\[\[targets\]\]\nquantity = "(ride_frequency_ratio|roll_gradient_deg_per_g)'
                  r'@\w+"\n(min|max) = [\d.]+\n(margin = [\d.]+\n)?', "", STUDY.read_text())
    assert "ride_frequency_ratio" not in text and '"roll_gradient' not in text
    text += '\n[[targets]]\nquantity = "lltd_front@laden"\nmin = 0.60\nmax = 0.62\n'
    problem = _study(tmp_path, text).problem()
    convex, ipopt = RateLayer(problem).solve(), solve(problem)
    assert "OSQP" in convex.message
    for v in problem.variables:
        assert convex.values[v.path] == pytest.approx(ipopt.values[v.path], rel=1e-5,
                                                      abs=1e-5), v.path
    assert 0.60 - 1e-6 <= ipopt.predicted["lltd_front@laden"] <= 0.62 + 1e-6


def test_mixed_study_is_warm_started_and_lands_on_the_same_optimum(tmp_path):
    """A hardpoint moves too: IPOPT from the rate layer's springs and bar, and from the
    baselines, find the same design; the warm start meets the rate targets at the
    baseline geometry."""
    from suspopt.optimise.nlp import solve
    from suspopt.optimise.rates import warm_start

    text = STUDY.read_text() + (
        '\n[[variables]]\npath = "axle.front.hardpoints.uca_front.z"\nrange = [-15.0, 15.0]\n'
        '[[variables]]\npath = "axle.front.hardpoints.uca_rear.z"\nrange = [-15.0, 15.0]\n'
        '[[targets]]\nquantity = "front.camber_gain_deg_per_mm"\nequal = -0.055\n'
        'tolerance = 0.002\n')
    problem = _study(tmp_path, text).problem()
    start = warm_start(problem)
    assert set(start) == {v.path for v in problem.variables if "hardpoints" not in v.path}
    warm, cold = solve(problem, start=start), solve(problem)
    assert warm.status == cold.status == "optimal"
    for v in problem.variables:
        assert warm.values[v.path] == pytest.approx(cold.values[v.path], rel=1e-5,
                                                    abs=1e-5), v.path


def test_convex_method_refuses_a_hardpoint_study(capsys, tmp_path):
    text = (ROOT / "studies" / "minicar_front_kinematics.toml").read_text().replace(
        '"../hardpoints/', f'"{ROOT}/hardpoints/').replace("[solver]\n",
                                                          '[solver]\nmethod = "convex"\n')
    f = tmp_path / "s.toml"
    f.write_text(text)
    code = main(["run", str(f), "--out", str(tmp_path / "out"), "--quiet"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1, err
    assert re.search(r"solver\.method: not a convex rate problem: axle\.front\.hardpoints\.",
                     err[0]), err[0]
    assert not (tmp_path / "out").exists()


def test_ramp_refuses_a_coupled_axle(tmp_path):
    """A twist beam couples its corners; the ramp, which solves each corner on its own,
    says so instead of verifying with the wrong kinematics."""
    from suspopt.study.runner import evaluate

    text = STUDY.read_text().replace("minicar_rear.toml", "generic_twist_beam_rear.toml")
    text = text.replace('description = "', 'mode = "analyse"\ndescription = "', 1)
    result = evaluate(_study(tmp_path, text))
    t = result.targets["roll_gradient_deg_per_g@laden"]
    assert t.verified is None and not t.passed
    assert "couples them" in t.message


# -- ride comfort in a study ----------------------------------------------------------------
def test_comfort_spectral_and_time_domain_agree_on_the_study(tmp_path):
    """The NLP's spectral RMS values and the verification's random-road run (a minute
    of seed 001's class-D road at 90 km/h) agree within the run's sampling spread; the
    empirical inertias are seed 001's Table 24 values (Eq. 24-25, 700 kg laden)."""
    from suspopt.optimise.numeric import numeric_context
    from suspopt.optimise.quantities import resolve
    from suspopt.optimise.quantity_sets import comfort

    problem = _study(tmp_path, STUDY.read_text()).problem()
    ctx = numeric_context(problem)
    p = comfort.vehicle_of(ctx, "laden")
    assert p.roll_inertia_kg_m2 == pytest.approx(180.0, rel=0.01)          # Table 24
    assert p.pitch_inertia_kg_m2 == pytest.approx(0.1425 * 700 * 2.35 * 3.2, rel=1e-12)
    for name in ("ride.weighted_rms_m_s2@laden", "front.suspension_travel_rms_mm@laden",
                 "rear.tyre_load_rms_N@laden"):
        ref = resolve(name, ("front", "rear"), problem.states)
        assert float(ref.verify(ctx)) == pytest.approx(float(ref.evaluate(ctx)), rel=0.05)


def test_comfort_optimal_damping_is_a_minimum(tmp_path):
    """Dampers for the least weighted RMS at the driver: IPOPT's optimum (quasi-Newton:
    the spectral Hessian is costly) is not improved by moving the free damper either way,
    and the time-domain verification confirms the value."""
    from suspopt.optimise.numeric import numeric_context
    from suspopt.study.runner import evaluate

    text = STUDY.read_text()
    text = text[:text.index("[[variables]]")] + (
        '[[variables]]\npath = "axle.front.damping_N_s_per_m"\nlower = 300.0\nupper = 4000.0\n'
        '[[variables]]\npath = "axle.rear.damping_N_s_per_m"\nlower = 300.0\nupper = 4000.0\n'
        '[[targets]]\nquantity = "ride.weighted_rms_m_s2@laden"\nminimise = 1.0\n')
    study = _study(tmp_path, text)
    result = evaluate(study)
    assert result.ok, {k: (t.predicted, t.verified, t.message) for k, t in result.targets.items()}
    problem, values = result.problem, result.nlp.values
    hps = {a: am.hardpoints for a, am in problem.axles.items()}
    t = problem.targets[0]

    def rms(**moves):
        return float(t.ref.evaluate(numeric_context(problem, {**values, **moves}, hps)))
    best = rms()
    for path in ("axle.front.damping_N_s_per_m", "axle.rear.damping_N_s_per_m"):
        c = values[path]
        if 300.0 + 1 < c < 4000.0 - 1:
            assert rms(**{path: c * 1.03}) >= best and rms(**{path: c / 1.03}) >= best


def test_the_study_vehicle_from_python(tmp_path):
    """`Study.vehicle(state)`: seed 001 Table 17's laden corner (157 kg sprung, 18 kg
    unsprung, 200 N/mm tyres), Table 24's roll inertia, the kinematics' track and RC."""
    v = _study(tmp_path, STUDY.read_text()).vehicle("laden")
    assert v.sprung_corner_mass_kg("front") == pytest.approx(157.0)
    assert v.front.unsprung_mass_kg == 18.0 and v.rear.tyre_rate_N_per_m == 200e3
    assert v.roll_inertia_kg_m2 == pytest.approx(180.0, rel=0.01)
    assert v.front.track_m == pytest.approx(1.3, abs=1e-9)
    assert v.front.rc_height_m == pytest.approx(0.09935, abs=5e-5)
    assert v.front.bar_N_m_per_rad == pytest.approx(75.0 * 180 / math.pi, rel=1e-15)


# -- seed 001's spring relations, terms left out --------------------------------------
@pytest.mark.parametrize("kw", [{}, {"spring_force_N": 2000.0},
                                {"mr_gradient_per_mm": 1e-3}])
def test_seed001_eq10_terms_left_out(kw):
    """Seed 001 Eq. 10, k_w = (k_s + k_bush)·MR² + F·dMR/dz: what is not given is zero
    (no bushing; the preload term needs both the force and the gradient), so 30 N/mm at
    MR 0.6 is 10.8 N/mm at the wheel and back."""
    assert springs.wheel_rate(30.0, 0.6, **kw) == pytest.approx(30.0 * 0.36)
    assert springs.spring_rate_for_wheel_rate(10.8, 0.6, **kw) == pytest.approx(30.0)
    # and with every term (Table 18 rear: 22.79 N/mm, the digest's recomputation)
    assert springs.spring_rate_for_wheel_rate(18.57, 0.639, 2122.0, 6.5e-4, 19.31) == \
        pytest.approx((18.57 - 6.5e-4 * 2122.0) / 0.639 ** 2 - 19.31)


def test_ride_rate_inverse_and_damping_ratio():
    """Seed 001 Table 18: the wheel rate 18.57 N/mm in series with a 200 N/mm tyre is the
    ride rate 16.99, and back; a damping ratio c/(2·sqrt(k·m)) by hand (Table 21's
    820 N s/m on 13.46 N/mm and 157 kg: 0.282)."""
    assert springs.wheel_rate_for_ride_rate(springs.series_rate(18.57, 200.0), 200.0) == \
        pytest.approx(18.57)
    assert springs.wheel_rate_for_ride_rate(16.99, 200.0) == pytest.approx(
        16.99 * 200.0 / (200.0 - 16.99))
    assert springs.damping_ratio(820.0, 13.46, 157.0) == pytest.approx(
        820.0 / (2 * (13460.0 * 157.0) ** 0.5))
    assert springs.damping_ratio(820.0, 13.46, 157.0) == pytest.approx(0.2820, abs=1e-4)
