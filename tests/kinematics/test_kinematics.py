"""Kinematic solver and metrics against independent references."""

import math

import numpy as np
import pytest

from conftest import HP, corner, knuckle_np
from geometries import parallel_equal_arms, planar_macpherson, planar_sla
from references import closure_errors
from suspopt.errors import InputError, KinematicsError
from suspopt.geometry import load_hardpoints
from suspopt.kinematics.axle import Axle
from suspopt.kinematics.solver import CornerSolver

FILES = ["minicar_front.toml", "sedan_macpherson_front.toml",
         "generic_double_wishbone_front.toml", "generic_macpherson_front.toml"]


def solver(name):
    return CornerSolver(corner(name))


# -- conservation: every link keeps its length, the strut axis keeps the top mount ---------

@pytest.mark.parametrize("name", FILES)
def test_links_and_strut_axis_held_at_every_position(name):
    s = solver(name)
    travel = np.linspace(-60, 60, 25)
    rack = np.array([-30.0, 0.0, 30.0])
    for roll in (0.0, 2.5):
        T, R = np.meshgrid(travel, rack)
        sol = s.solve(T.ravel(), R.ravel(), roll)
        worst = max(closure_errors(s.hp, sol.q[:, k], sol.rack_mm[k]).max()
                    for k in range(sol.q.shape[1]))
        assert worst < 1e-9
        # and the wheel centre really moved by the body-relative travel asked for
        wc = np.array([knuckle_np(s.hp, sol.q[:, k], s.hp["wheel_center"])[2]
                       for k in range(sol.q.shape[1])])
        np.testing.assert_allclose(wc - s.hp["wheel_center"][2], sol.wheel_travel_mm, atol=1e-9)


def test_roll_moves_the_corners_by_half_track_tan_phi():
    s = solver("minicar_front.toml")
    sol = s.solve(0.0, 0.0, np.array([-2.0, 1.0, 3.0]))
    np.testing.assert_allclose(sol.wheel_travel_mm, -650.0 * np.tan(np.radians([-2, 1, 3])),
                               rtol=1e-12)


# -- mirror symmetry ---------------------------------------------------------------------

@pytest.mark.parametrize("name", ["minicar_front.toml", "sedan_macpherson_front.toml"])
def test_right_corner_is_the_mirror_of_the_left(name):
    left = solver(name)
    right = CornerSolver(left.hp.mirrored())
    travel, rack = np.linspace(-50, 50, 11), np.array([-20.0, 0.0, 20.0])
    dl = Axle(left).sweep(travel, rack, 0.0).table
    dr = Axle(right).sweep(travel, -rack, 0.0).table
    # odd under mirroring: rack, yaw angle, and the roll derivative (+roll on the right
    # corner is -roll on the left one)
    odd = ("rack_mm", "road_wheel_angle_deg", "roll_camber_coeff", "contact_point_y_mm",
           "axle_rc_lateral_mm")
    for col in dl.columns:
        if col in odd:
            np.testing.assert_allclose(dr[col], -dl[col], rtol=1e-9, atol=1e-9, err_msg=col)
        else:
            np.testing.assert_allclose(dr[col], dl[col], rtol=1e-9, atol=1e-9, err_msg=col)


# -- analytic geometries -------------------------------------------------------------------

def test_parallel_equal_arms_closed_form():
    s = CornerSolver(parallel_equal_arms())
    z = np.linspace(-60, 60, 13)
    df = Axle(s).sweep(z).table
    np.testing.assert_allclose(df["camber_deg"], 0.0, atol=1e-9)
    np.testing.assert_allclose(df["toe_deg"], 0.0, atol=1e-9)
    # parallelogram: track follows the 400 mm arm's circle
    np.testing.assert_allclose(df["track_change_mm"], 2 * 400 * (np.sqrt(1 - (z / 400) ** 2) - 1),
                               atol=1e-9)
    d = s.design()
    assert abs(d["rc_height_mm"]) < 1e-9 and abs(d["rc_height_geometric_mm"]) < 1e-9
    assert math.isinf(d["fvsa_mm"]) and math.isnan(d["fvic_height_mm"])
    assert abs(d["camber_gain_deg_per_mm"]) < 1e-12


def _line_intersection(p1, p2, p3, p4):
    a = np.array([p2 - p1, p3 - p4]).T
    t = np.linalg.solve(a, p3 - p1)
    return p1 + t[0] * (p2 - p1)


def test_planar_sla_instant_centre_closed_form():
    hp = planar_sla()
    d = CornerSolver(hp).design()
    yz = lambda n: hp[n][1:]  # noqa: E731
    ic = _line_intersection(yz("lca_front"), yz("lca_outer"), yz("uca_front"), yz("uca_outer"))
    cp = np.array([770.0, 0.0])
    rc = cp[1] + (ic[1] - cp[1]) * (0 - cp[0]) / (ic[0] - cp[0])
    assert d["rc_height_mm"] == pytest.approx(rc, abs=1e-9)
    assert d["rc_height_geometric_mm"] == pytest.approx(rc, abs=1e-9)
    assert d["fvic_height_mm"] == pytest.approx(ic[1], abs=1e-9)
    assert d["fvsa_mm"] == pytest.approx(np.linalg.norm(ic - cp), rel=1e-12)
    # the knuckle turns about the IC: d(camber)/dz = -1 / (y_wc - y_ic) rad/mm,
    # d(half track)/dz = (z_ic - z_cp) / (y_wc - y_ic)
    assert d["camber_gain_deg_per_mm"] == pytest.approx(-np.degrees(1 / (770 - ic[0])), rel=1e-10)
    h = 1e-3
    df = Axle(hp).sweep(np.array([-h, h])).table
    dtrack = (df["half_track_mm"][1] - df["half_track_mm"][0]) / (2 * h)
    assert dtrack == pytest.approx((ic[1] - cp[1]) / (770 - ic[0]), rel=1e-6)


def test_planar_macpherson_instant_centre_closed_form():
    hp = planar_macpherson()
    d = CornerSolver(hp).design()
    yz = lambda n: hp[n][1:]  # noqa: E731
    axis = yz("strut_top") - yz("strut_lower")
    normal_point = yz("strut_top") + np.array([axis[1], -axis[0]])   # perpendicular line
    ic = _line_intersection(yz("lca_front"), yz("lca_outer"), yz("strut_top"), normal_point)
    cp = np.array([770.0, 0.0])
    rc = cp[1] + (ic[1] - cp[1]) * (0 - cp[0]) / (ic[0] - cp[0])
    assert d["rc_height_mm"] == pytest.approx(rc, abs=1e-9)
    assert d["rc_height_geometric_mm"] == pytest.approx(rc, abs=1e-9)
    assert d["fvsa_mm"] == pytest.approx(np.linalg.norm(ic - cp), rel=1e-12)
    assert d["camber_gain_deg_per_mm"] == pytest.approx(-np.degrees(1 / (770 - ic[0])), rel=1e-10)


# -- exact derivatives against central finite differences ----------------------------------

@pytest.mark.parametrize("name", FILES)
@pytest.mark.parametrize("z0", [-35.0, 0.0, 40.0])
def test_exact_derivatives_match_central_differences(name, z0):
    s = solver(name)
    h = 1e-3
    df = Axle(s).sweep(np.array([z0 - h, z0, z0 + h])).table
    fd = lambda col: (df[col][2] - df[col][0]) / (2 * h)  # noqa: E731
    mid = df.iloc[1]
    assert mid["camber_gain_deg_per_mm"] == pytest.approx(fd("camber_deg"), rel=1e-6, abs=1e-9)
    assert mid["bump_steer_deg_per_mm"] == pytest.approx(fd("toe_deg"), rel=1e-6, abs=1e-9)
    assert mid["spring_mr"] == pytest.approx(-fd("spring_length_mm"), rel=1e-7)
    assert mid["damper_mr"] == pytest.approx(-fd("damper_length_mm"), rel=1e-7)
    assert mid["spring_mr_gradient_per_mm"] == pytest.approx(fd("spring_mr"), rel=1e-4, abs=1e-9)
    # kinematic roll centre: velocity of the knuckle point at the contact point, by
    # finite differences of that point carried by re-solved poses
    sol = s.solve(np.array([z0 - h, z0, z0 + h]))
    row = mid
    cp_now = _contact_point(s.hp, sol.q[:, 1])
    q0inv = sol.q[:, 1]
    body = _to_knuckle_frame(s.hp, q0inv, cp_now)
    v = (knuckle_np(s.hp, sol.q[:, 2], body) - knuckle_np(s.hp, sol.q[:, 0], body)) / (2 * h)
    assert row["rc_height_mm"] == pytest.approx(cp_now[1] * v[1] / v[2], rel=1e-6)


def _contact_point(hp, q):
    wc = knuckle_np(hp, q, hp["wheel_center"])
    a = knuckle_np(hp, q, hp["spindle"]) - wc
    a /= np.linalg.norm(a)
    down = -(np.array([0, 0, 1.0]) - a[2] * a)
    return wc + hp.wheel.loaded_radius_mm * down / np.linalg.norm(down)


def _to_knuckle_frame(hp, q, X):
    from conftest import cayley_np
    c = hp["wheel_center"]
    return c + cayley_np(q[3:]).T @ (X - c - q[:3])


def test_roll_camber_and_steer_gain_match_central_differences():
    s = solver("minicar_front.toml")
    h = 1e-4
    df = Axle(s).sweep(0.0, 0.0, np.array([1.5 - h, 1.5, 1.5 + h])).table
    assert df["roll_camber_coeff"][1] == pytest.approx(
        (df["camber_deg"][2] - df["camber_deg"][0]) / (2 * h), rel=1e-6)
    h = 1e-3
    df = Axle(s).sweep(10.0, np.array([20 - h, 20, 20 + h])).table
    assert df["steer_gain_deg_per_mm"][1] == pytest.approx(
        (df["road_wheel_angle_deg"][2] - df["road_wheel_angle_deg"][0]) / (2 * h), rel=1e-6)


# -- seed 001 front (thesis Table 9 / Table 11 / Table 18 / text) ---------------------------

def test_seed001_front_design_position(minicar):
    d = CornerSolver(minicar).design()
    assert d["kpi_deg"] == pytest.approx(12.97, abs=0.05)
    assert abs(d["camber_deg"]) < 1e-9 and abs(d["toe_deg"]) < 1e-9
    assert d["spring_mr"] == pytest.approx(0.540, abs=0.005)
    assert d["spring_mr_gradient_per_mm"] == pytest.approx(1.3e-4, abs=0.3e-4)
    # caster: the points give atan(15.6 / 261.6) = 3.41 deg; the thesis prints 3.79 deg
    assert d["caster_deg"] == pytest.approx(math.degrees(math.atan2(15.6, 261.6)), abs=1e-9)
    assert abs(d["caster_deg"] - 3.79) > 0.3
    # 3.79 deg is reached only about 22 mm into bump, beyond the laden static deflection
    z = np.arange(0.0, 40.0, 0.5)
    at = np.interp(3.79, Axle(minicar).sweep(z).table["caster_deg"], z)
    assert 20.0 < at < 24.0
    # closed form of the static steering axis (5L -> 5U) on the ground plane z = -384.51
    lo, up = np.array([-2957.1, 603.4, -172.9]), np.array([-2972.7, 543.2, 88.7])
    g = lo + (up - lo) * (-384.51 - lo[2]) / (up[2] - lo[2])
    assert d["scrub_radius_mm"] == pytest.approx(650.0 - g[1], abs=1e-9)
    assert d["mechanical_trail_mm"] == pytest.approx(g[0] - (-2980.0), abs=1e-9)


def test_seed001_front_over_the_stroke(minicar):
    df = Axle(minicar).sweep(np.arange(-50, 60.01, 2.5)).table
    # "toe always positive and below 1 deg": the points dip to -0.0023 deg between 0 and
    # +8 mm of bump (bump steer -0.0012 deg/mm at design), invisible on the thesis' plots
    assert (df["toe_deg"] > -0.01).all() and (df["toe_deg"] < 1.0).all()
    assert df["toe_deg"].min() > -0.003 and df["toe_deg"].iloc[[0, -1]].min() > 0.3
    assert 15.0 < df["track_change_mm"].abs().max() < 25.0         # "20 mm"
    assert (df["scrub_radius_mm"] < 0).all()
    trail = df.set_index("travel_mm")["mechanical_trail_mm"]
    assert trail[60.0] - trail[0.0] == pytest.approx(5, abs=1.5)   # "5 mm each way"
    assert trail[0.0] - trail[-50.0] == pytest.approx(5, abs=1.5)
    mr = df.set_index("travel_mm")["spring_mr"]
    assert (mr[60.0] - mr[-50.0]) / 110 == pytest.approx(1.3e-4, abs=0.3e-4)


def test_seed001_steering(minicar):
    # case 10: C-factor 53 mm/rev, steering wheel +-320 deg
    rack = 320 / 360 * 53
    df = Axle(minicar).sweep(0.0, np.array([-rack, rack])).table
    assert df["turning_circle_m"].min() == pytest.approx(11.0, abs=0.5)
    assert df["ackermann_pct"].min() == pytest.approx(90.0, abs=5.0)
    # rack to the right (-y) turns the wheels left: the left wheel is then inner
    inner, outer = df.iloc[0], df.iloc[1]
    assert inner["road_wheel_angle_deg"] > 0 > outer["road_wheel_angle_deg"]
    assert inner["camber_deg"] > 0 > outer["camber_deg"]
    assert (df["mechanical_trail_mm"] > 0).all()


def test_seed001_outer_wheel_camber_in_roll(minicar):
    # "a camber of 1.5 deg of the external wheel is obtained at a 2 deg roll" (body
    # relative): roll -2 deg puts the left corner outside, in bump by 650 tan(2 deg)
    df = Axle(minicar).sweep(0.0, 0.0, -2.0).table
    body_camber = df["camber_deg"][0] + (-2.0)            # ground -> body frame
    assert df["wheel_travel_mm"][0] == pytest.approx(650 * math.tan(math.radians(2)), rel=1e-12)
    assert abs(body_camber) == pytest.approx(1.5, abs=0.2)
    # the same body travel in heave gives the same body camber (to 1e-5 deg: with toe,
    # rolling the spin axis about x does not subtract exactly phi from its inclination)
    heave = Axle(minicar).sweep(df["wheel_travel_mm"].to_numpy()).table
    assert body_camber == pytest.approx(heave["camber_deg"][0], abs=1e-5)


def test_ackermann_closed_form():
    s = solver("minicar_front.toml")
    pct, circle = Axle(s).ackermann(np.array([30.0]), np.array([-24.0]))
    di, do = math.radians(30), math.radians(24)
    do_ideal = math.atan(1 / (1 / math.tan(di) + 1300 / 2350))
    assert pct[0] == pytest.approx(100 * (di - do) / (di - do_ideal), rel=1e-12)
    assert circle[0] == pytest.approx(2 * 2.350 / math.sin(do), rel=1e-12)


# -- seed 003 MacPherson -------------------------------------------------------------------

def test_seed003_steering_axis(sedan):
    d = CornerSolver(sedan).design()
    axis = np.array([317.5 - 240, -580 + 700, 755 - 175])       # Adams frame, lca_outer->top
    assert d["caster_deg"] == pytest.approx(math.degrees(math.atan2(axis[0], axis[2])), abs=1e-9)
    assert d["kpi_deg"] == pytest.approx(math.degrees(math.atan2(axis[1], axis[2])), abs=1e-9)
    assert d["caster_deg"] == pytest.approx(7.611, abs=0.01)
    assert d["kpi_deg"] == pytest.approx(11.689, abs=0.01)
    assert d["camber_deg"] == pytest.approx(-0.4554, abs=1e-6)
    assert d["toe_deg"] == pytest.approx(-0.1646, abs=1e-6)
    assert d["damper_length_mm"] == pytest.approx(465.76, abs=0.01)
    assert d["spring_length_mm"] == pytest.approx(290.70, abs=0.01)


def test_wheel_rate_with_preload_closed_form():
    hp = load_hardpoints(HP / "generic_double_wishbone_front.toml")
    d = CornerSolver(hp).design()
    k, free = hp.spring.rate_N_per_mm, hp.spring.free_length_mm
    F = k * (free - d["spring_length_mm"])
    expected = k * d["spring_mr"] ** 2 + F * d["spring_mr_gradient_per_mm"]
    assert d["wheel_rate_N_per_mm"] == pytest.approx(expected, rel=1e-12)


def test_anti_dive_is_the_side_view_slope(minicar):
    # virtual work: anti-dive = f_front * L/h * dx/dz of the contact point (knuckle-fixed)
    s = CornerSolver(minicar)
    h = 1e-3
    sol = s.solve(np.array([-h, h]))
    cp0 = _contact_point(minicar, np.zeros(6))
    dx = (knuckle_np(minicar, sol.q[:, 1], cp0) - knuckle_np(minicar, sol.q[:, 0], cp0)) / (2 * h)
    expected = 100 * 0.65 * 2350 / 350 * dx[0] / dx[2]
    assert s.design()["anti_dive_pct"] == pytest.approx(expected, rel=1e-6)


# -- continuation, branches and reach ---------------------------------------------------------

def test_sweep_order_does_not_change_the_answer():
    s = solver("generic_macpherson_front.toml")
    a = s.solve(np.array([-60.0, 35.0, 60.0]))
    b = s.solve(np.array([60.0]))
    np.testing.assert_allclose(a.q[:, 2], b.q[:, 0], atol=1e-10)


def test_large_steps_fall_back_to_careful_continuation():
    s = solver("minicar_front.toml")
    coarse = s.solve(np.array([-90.0, 120.0]))
    fine = s.solve(np.linspace(-90, 120, 211))
    np.testing.assert_allclose(coarse.q[:, 0], fine.q[:, 0], atol=1e-9)
    np.testing.assert_allclose(coarse.q[:, 1], fine.q[:, -1], atol=1e-9)


def test_unreachable_travel_is_located():
    s = solver("minicar_front.toml")
    with pytest.raises(KinematicsError) as info:
        s.solve(np.array([0.0, 500.0]))
    msg = str(info.value)
    assert "+500.00 mm, out of reach" in msg
    reach = float(msg.split("reaches ")[1].split(" mm")[0])
    # the limit it names is really reachable, and a bit beyond is not
    s.solve(np.array([reach]))
    with pytest.raises(KinematicsError):
        s.solve(np.array([reach + 0.5]))


def test_non_finite_inputs_are_refused():
    s = solver("minicar_front.toml")
    with pytest.raises(InputError, match="travel_mm: values must be finite"):
        s.solve(np.array([0.0, np.nan]))


def test_other_assembly_branch_is_detected_and_refused(minicar):
    """The tie rod closes at a second knuckle rotation about the kingpin axis; that
    pose satisfies every constraint but is another assembly: it must be refused."""
    from scipy.optimize import brentq

    s = CornerSolver(minicar)
    P = minicar.points
    lo, uo, c = P["lca_outer"], P["uca_outer"], P["wheel_center"]
    u = (uo - lo) / np.linalg.norm(uo - lo)
    L = np.linalg.norm(P["tierod_outer"] - P["tierod_inner"])

    def rot(theta):
        K = np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
        return np.eye(3) + np.sin(theta) * K + (1 - np.cos(theta)) * K @ K

    def gap(theta):
        to = lo + rot(theta) @ (P["tierod_outer"] - lo)
        return np.linalg.norm(to - P["tierod_inner"]) - L

    thetas = np.linspace(0.05, 2 * np.pi - 0.05, 400)
    k = np.nonzero(np.diff(np.sign([gap(t) for t in thetas])))[0][0]
    theta2 = brentq(gap, thetas[k], thetas[k + 1], xtol=1e-14)
    R = rot(theta2)
    g = np.tan(theta2 / 2) * u                   # Cayley parameters of that rotation
    t = (lo - c) - R @ (lo - c)
    q_alt = np.concatenate([t, g])
    z_alt = t[2]                                 # the turn about the inclined axis lifts the wheel
    res = np.array(s.model.residual(q_alt, z_alt, 0.0, s.p)[0]).ravel()
    assert np.abs(res).max() < 1e-8              # a genuine solution ...
    signs = np.sign(np.array(s.model.branch(q_alt, 0.0, s.p)).ravel())
    assert signs[2] != s.branch0[2]              # ... on the other tie-rod branch
    # a Newton step that starts next to it converges there, and is refused
    _, ok, resid = s._newton(q_alt + 1e-6, z_alt, 0.0, z_alt, 0.0)
    assert resid < 1e-9 and not ok
    # while the sweep from the design position stays on the design branch
    df = Axle(s).sweep(np.array([z_alt])).table
    assert abs(df["toe_deg"][0]) < 1.0 and abs(np.degrees(theta2)) > 20


@pytest.mark.parametrize("body", ["lca", "uca", "knuckle"])
def test_spring_and_damper_carriers_match_central_differences(minicar, body):
    """Spring on any carrier and a separate damper: MR is -dL/dz, and the carried points
    keep their distances to the carrier's own joints (rigid body)."""
    P = minicar.points
    if body == "knuckle":
        low = P["wheel_center"] + np.array([0.0, -60.0, 80.0])
    else:
        inner = 0.5 * (P[f"{body}_front"] + P[f"{body}_rear"])
        low = 0.35 * inner + 0.65 * P[f"{body}_outer"]
    pts = {"spring_lower": low, "spring_upper": low + np.array([5.0, 60.0, 250.0]),
           "damper_lower": low + np.array([20.0, 0.0, 0.0]),
           "damper_upper": low + np.array([20.0, 80.0, 240.0])}
    hp = minicar.replace(pts, suspension=minicar.suspension.model_copy(
        update={"spring_lower_body": body}))
    s = CornerSolver(hp)
    h = 1e-3
    z = np.array([30 - h, 30, 30 + h])
    df = Axle(s).sweep(z).table
    for what in ("spring", "damper"):
        fd = (df[f"{what}_length_mm"][2] - df[f"{what}_length_mm"][0]) / (2 * h)
        assert df[f"{what}_mr"][1] == pytest.approx(-fd, rel=1e-7)
    assert df["spring_mr"][1] != pytest.approx(df["damper_mr"][1], rel=1e-3)
    # rigid carrier: the lower spring seat keeps its distances to the carrier's joints
    sol = s.solve(z)
    for k in range(3):
        pos = s.points(sol.q[:, k])
        if body == "knuckle":
            refs = {"wheel_center": pos["wheel_center"], "lca_outer": pos["lca_outer"]}
        else:
            refs = {f"{body}_front": P[f"{body}_front"], f"{body}_rear": P[f"{body}_rear"],
                    f"{body}_outer": pos[f"{body}_outer"]}
        for name, ref in refs.items():
            assert np.linalg.norm(pos["spring_lower"] - ref) == pytest.approx(
                np.linalg.norm(low - P[name]), abs=1e-9)


def test_compiled_code_agrees_with_the_casadi_virtual_machine(sedan):
    from suspopt.kinematics.compiled import compiled
    s = CornerSolver(sedan)
    native = compiled(s.model.metrics)
    rng = np.random.default_rng(1)
    q = rng.normal(scale=[5, 5, 20, 0.02, 0.02, 0.02])
    args = (q, 12.0, 8.0, 0.03, s.p)
    np.testing.assert_allclose(np.array(native(*args)), np.array(s.model.metrics(*args)),
                               rtol=1e-12, atol=1e-12)


def test_tierod_arm_angle_closed_form(minicar):
    P = minicar.points
    lo, uo, to, ti = P["lca_outer"], P["uca_outer"], P["tierod_outer"], P["tierod_inner"]
    u = (uo - lo) / np.linalg.norm(uo - lo)
    arm = to - (lo + u * np.dot(to - lo, u))
    rod = ti - to
    expected = math.degrees(math.acos(arm @ rod / np.linalg.norm(arm) / np.linalg.norm(rod)))
    s = CornerSolver(minicar)
    assert s.design()["tierod_arm_angle_deg"] == pytest.approx(expected, abs=1e-9)
    # seed 001 design rule: between 20 and 160 deg over the steering range
    df = Axle(s).sweep(0.0, np.linspace(-47.1, 47.1, 9)).table
    assert df["tierod_arm_angle_deg"].between(20, 160).all()


class _Degenerate:
    """A model whose closure Jacobian is singular (or nearly) everywhere: a linkage at
    a dead point. The careful path must refuse to step, never accept a pose."""

    def __init__(self, model, scale):
        self._m, self.scale = model, scale

    def __getattr__(self, name):
        return getattr(self._m, name)

    def residual(self, q, z, r, p):
        res, J = (np.array(a) for a in self._m.residual(q, z, r, p))
        J[:, 5] = J[:, 4] * (1 + self.scale)      # two columns (nearly) the same
        return res, J


@pytest.mark.parametrize("scale", [0.0, 1e-14])
def test_newton_refuses_a_singular_or_ill_conditioned_step(minicar, scale):
    s = CornerSolver(minicar)
    s.model = _Degenerate(s.model, scale)
    q, ok, res = s._newton(np.zeros(6), 0.0, 0.0, 5.0, 0.0)
    assert ok is False
