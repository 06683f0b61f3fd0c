"""Side-view and axle-level metrics against closed forms and a 2D reference solver."""

import math

import numpy as np
import pytest
from scipy.optimize import fsolve

from geometries import planar_sla, side_view_planar
from suspopt.kinematics.axle import Axle
from suspopt.kinematics.solver import CornerSolver

IC_X, IC_Z = -2000.0, 300.0        # side-view instant centre of side_view_planar (front)
L, H = 2600.0, 520.0


@pytest.mark.parametrize("brakes", ["outboard", "inboard"])
def test_front_side_view_closed_form(brakes):
    d = CornerSolver(side_view_planar("front", brakes)).design()
    cp, wc = np.array([0.0, 0.0]), np.array([0.0, 300.0])          # (x, z)
    assert d["svic_height_mm"] == pytest.approx(IC_Z, abs=1e-8)
    assert d["svsa_mm"] == pytest.approx(math.hypot(IC_X - cp[0], IC_Z - cp[1]), rel=1e-12)
    # anti-% = share * L/h * tan(theta), theta the slope of the line point -> IC
    tan_cp = (IC_Z - cp[1]) / (cp[0] - IC_X)
    tan_wc = (IC_Z - wc[1]) / (wc[0] - IC_X)                       # IC at WC height: 0
    brake_slope = tan_cp if brakes == "outboard" else tan_wc
    assert d["anti_dive_pct"] == pytest.approx(100 * 0.7 * L / H * brake_slope, abs=1e-9)
    assert d["anti_lift_pct"] == pytest.approx(100 * 0.4 * L / H * tan_wc, abs=1e-9)
    assert math.isnan(d["anti_squat_pct"])
    assert abs(d["camber_gain_deg_per_mm"]) < 1e-12           # the motion is planar in xz
    assert math.isinf(d["fvsa_mm"])


def test_rear_side_view_closed_form():
    d = CornerSolver(side_view_planar("rear")).design()
    tan_cp = IC_Z / 2000.0                                      # IC 2000 mm ahead, 300 up
    assert d["anti_lift_pct"] == pytest.approx(100 * 0.3 * L / H * tan_cp, abs=1e-9)
    assert d["anti_squat_pct"] == pytest.approx(0.0, abs=1e-9)  # IC at wheel-centre height
    assert math.isnan(d["anti_dive_pct"])
    # raise the IC above the wheel centre: anti-squat = rear drive share * L/h * tan
    hp = side_view_planar("rear")
    up = {k: hp[k] + np.array([0, 0, 0]) for k in hp.points}
    # move the upper arm pivots so the IC is at (2000, 500): line from (0, 450)
    for k in ("uca_front", "uca_rear"):
        up[k] = np.array([300.0, hp[k][1], 450 + 50 * 300 / 2000])
    for k in ("lca_front", "lca_rear", "tierod_inner"):
        up[k] = np.array([400.0, hp[k][1], 150 + 350 * 400 / 2000])
    d2 = CornerSolver(hp.replace(up)).design()
    assert d2["svic_height_mm"] == pytest.approx(500.0, abs=1e-8)
    assert d2["anti_squat_pct"] == pytest.approx(100 * 0.6 * L / H * (200 / 2000), abs=1e-9)


def _fourbar_side(hp, travel):
    """Front view of one planar SLA corner, solved with fsolve on arm angles: returns
    the contact point and the instant centre (y, z) in the body frame."""
    P = {k: v[1:] for k, v in hp.points.items()}
    A, C, B0, D0 = P["lca_front"], P["uca_front"], P["lca_outer"], P["uca_outer"]
    La, Lc, Lbd = (np.linalg.norm(B0 - A), np.linalg.norm(D0 - C), np.linalg.norm(B0 - D0))
    wc0, cp0 = P["wheel_center"], P["wheel_center"] - [0, hp.wheel.loaded_radius_mm]

    def body(th):
        B = A + La * np.array([np.cos(th[0]), np.sin(th[0])])
        D = C + Lc * np.array([np.cos(th[1]), np.sin(th[1])])
        e0, e = (D0 - B0) / Lbd, (D - B) / np.linalg.norm(D - B)
        rot = np.array([[e[0] * e0[0] + e[1] * e0[1], -(e0[0] * e[1] - e0[1] * e[0])],
                        [e0[0] * e[1] - e0[1] * e[0], e[0] * e0[0] + e[1] * e0[1]]])
        return B, D, lambda X: B + rot @ (X - B0)

    def eqs(th):
        B, D, T = body(th)
        return [np.linalg.norm(B - D) - Lbd, T(wc0)[1] - wc0[1] - travel]

    th0 = [math.atan2(*(B0 - A)[::-1]), math.atan2(*(D0 - C)[::-1])]
    th = fsolve(eqs, th0, xtol=1e-12)
    assert np.abs(eqs(th)).max() < 1e-9
    B, D, T = body(th)
    # instant centre: intersection of lines A-B and C-D
    M = np.array([B - A, C - D]).T
    s = np.linalg.solve(M, C - A)
    return T(cp0), A + s[0] * (B - A)


@pytest.mark.parametrize("phi_deg", [-3.0, 1.5, 4.0])
def test_axle_roll_centre_in_roll_against_2d_fourbars(phi_deg):
    hp = planar_sla()
    df = Axle(hp).sweep(0.0, 0.0, phi_deg).table
    phi = math.radians(phi_deg)
    half = 770.0
    # left corner droops by half*tan(phi) for + roll; the right one (its mirror) bumps
    cpl, icl = _fourbar_side(hp, -half * math.tan(phi))
    cpr, icr = _fourbar_side(hp, +half * math.tan(phi))
    cpr, icr = cpr * [-1, 1], icr * [-1, 1]
    c, s_ = math.cos(phi), math.sin(phi)
    R = np.array([[c, -s_], [s_, c]])
    o = np.array([0.0, 0.0])                                  # roll axis: centre plane, ground
    cpl, icl, cpr, icr = (o + R @ (p - o) for p in (cpl, icl, cpr, icr))
    M = np.array([icl - cpl, cpr - icr]).T
    t = np.linalg.solve(M, cpr - cpl)
    rc = cpl + t[0] * (icl - cpl)
    row = df.iloc[0]
    assert row["axle_rc_lateral_mm"] == pytest.approx(rc[0], abs=1e-7)
    assert row["axle_rc_height_mm"] == pytest.approx(rc[1] - 0.5 * (cpl[1] + cpr[1]), abs=1e-7)
    assert row["contact_point_z_mm"] == pytest.approx(cpl[1], abs=1e-8)


# -- Ackermann: both conventions ----------------------------------------------------------
def _minicar_axle():
    from conftest import corner
    from suspopt.kinematics.axle import Axle
    return Axle(corner("minicar_front.toml"))


def test_ackermann_both_conventions_closed_form():
    """Pure Ackermann angles (cot d_o - cot d_i = t/L) give 100 % in both conventions,
    parallel steer 0 %; in between each is its own ratio (numpy by hand)."""
    axle = _minicar_axle()
    t, L = 1300.0, 2350.0                  # the minicar's track (Table 9) and wheelbase
    di = np.radians([5.0, 20.0, 35.0])
    do = np.arctan(1 / (1 / np.tan(di) + t / L))
    pure = axle.ackermann_all(np.degrees(di), -np.degrees(do))
    assert pure[0] == pytest.approx(100.0, abs=1e-9)
    assert pure[1] == pytest.approx(100.0, abs=1e-9)
    par = axle.ackermann_all(np.array([10.0, 30.0]), np.array([-10.0, -30.0]))
    assert par[0] == pytest.approx(0.0, abs=1e-12) and par[1] == pytest.approx(0.0, abs=1e-12)
    # a half-way toe-out: the two conventions differ
    di, do = math.radians(30.0), math.radians(26.0)
    outer_ideal = math.atan(1 / (1 / math.tan(di) + t / L))
    inner_ideal = math.atan(1 / (1 / math.tan(do) - t / L))
    pct_o, pct_i, circle = (v[0] for v in axle.ackermann_all(np.array([30.0]),
                                                             np.array([-26.0])))
    assert pct_o == pytest.approx(100 * (di - do) / (di - outer_ideal), rel=1e-12)
    assert pct_i == pytest.approx(100 * (di - do) / (inner_ideal - do), rel=1e-12)
    assert pct_i < pct_o
    assert circle == pytest.approx(2 * 2.350 / math.sin(do), rel=1e-12)


def test_ackermann_seed001_table16():
    """Seed 001 Table 16: Ackermann 90 % at the 48 mm steering-box travel (Table 11).
    That is the ideal-inner convention (90.1 %); `ackermann_pct`, the ideal outer angle
    for the actual inner one, gives 93.5 % on the same angles."""
    df = _minicar_axle().sweep(0.0, np.array([-48.0, 48.0])).table
    for _, row in df.iterrows():
        assert row["ackermann_ideal_inner_pct"] == pytest.approx(90.0, abs=0.5)
        assert row["ackermann_pct"] == pytest.approx(93.5, abs=0.1)
        assert row["ackermann_ideal_outer_pct"] == row["ackermann_pct"]
    # by hand from the sweep's own two road-wheel angles at -48 mm (left wheel inner)
    rw = _minicar_axle().sweep(0.0, np.array([-48.0, 48.0])).table["road_wheel_angle_deg"]
    di, do = math.radians(abs(rw[0])), math.radians(abs(rw[1]))   # mirror: right = -left(+48)
    inner_ideal = math.atan(1 / (1 / math.tan(do) - 1300 / 2350))
    assert df["ackermann_ideal_inner_pct"][0] == pytest.approx(
        100 * (di - do) / (inner_ideal - do), rel=1e-4)
