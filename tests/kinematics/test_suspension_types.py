"""The suspension-type registry and the types beyond double wishbone and MacPherson,
against independent references: closed-form rotations (Rodrigues, written here in
numpy), a double wishbone for a five-link placed as one, link-length conservation."""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from conftest import HP, knuckle_np
from conftest import corner as shipped_corner
from references import camber_toe, rodrigues_np
from suspopt.geometry import HardpointSet, SuspensionInfo, VehicleInfo, WheelInfo, load_hardpoints
from suspopt.geometry.layouts import FIVE_LINKS, LAYOUTS
from suspopt.kinematics.axle import Axle
from suspopt.kinematics.metrics import METRICS
from suspopt.kinematics.solver import CornerSolver
from suspopt.kinematics.types import TYPES

NEW_FILES = {"five_link": "generic_multilink_rear.toml",
             "semi_trailing_arm": "generic_semi_trailing_rear.toml",
             "twist_beam": "generic_twist_beam_rear.toml"}


def roll_x(phi):
    c, s = math.cos(phi), math.sin(phi)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def corner(kind, points, radius=300.0, **meta):
    return HardpointSet(SuspensionInfo(name=kind, type=kind, axle="rear", **meta),
                        WheelInfo(loaded_radius_mm=radius),
                        {k: np.array(v, float) for k, v in points.items()},
                        vehicle=VehicleInfo(wheelbase_mm=2600.0, cg_height_mm=520.0))


def trailing_arm(inner=(400, 300, 300), outer=(400, 600, 300), kind="trailing_arm",
                 spindle=(0, 650, 300)):
    return corner(kind, {"arm_pivot_inner": inner, "arm_pivot_outer": outer,
                         "wheel_center": (0, 750, 300), "spindle": spindle,
                         "spring_upper": (-50, 560, 600), "spring_lower": (-50, 560, 250)})


def twist_beam(spindle=(0, 645, 300)):
    return corner("twist_beam", {
        "arm_pivot": (480, 600, 330), "beam_outer": (180, 590, 300),
        "twist_center": (180, 0, 290), "wheel_center": (0, 745, 300), "spindle": spindle,
        "spring_upper": (-70, 570, 520), "spring_lower": (-70, 570, 250)})


# -- the registry ------------------------------------------------------------------------
def test_geometry_layouts_and_kinematics_types_name_the_same_types():
    assert list(TYPES) == list(LAYOUTS)
    for name, t in TYPES.items():
        assert t.layout is LAYOUTS[name] and t.name == name
        assert len(t.branch_names) >= 1


@pytest.mark.parametrize("kind", list(NEW_FILES))
def test_shipped_new_type_files_solve_and_explain_every_nan(kind):
    hp = shipped_corner(NEW_FILES[kind])
    assert hp.type == kind
    res = Axle(hp).sweep(np.linspace(-60, 60, 13), 0.0, np.array([-3.0, 0.0, 3.0]))
    assert res.max_residual_mm < 1e-9
    nonfinite = {k for k, v in res.design.items() if not math.isfinite(v)}
    assert set(res.undefined) == nonfinite
    steering_nan = {"caster_deg", "kpi_deg", "scrub_radius_mm", "steer_gain_deg_per_mm"}
    if kind != "five_link":
        assert steering_nan <= nonfinite
        assert "not steered" in res.undefined["caster_deg"]
    for name in ("camber_gain_deg_per_mm", "rc_height_mm", "spring_mr", "roll_camber_coeff",
                 "svsa_mm", "anti_lift_pct", "wheel_rate_N_per_mm"):
        assert math.isfinite(res.design[name]), name


# -- link lengths ------------------------------------------------------------------------
def _held(hp, q, pairs):
    """Worst length change (mm) of body-point/knuckle-point pairs over poses q."""
    worst = 0.0
    for body, knuckle in pairs:
        L0 = np.linalg.norm(hp[body] - hp[knuckle])
        for j in range(q.shape[1]):
            worst = max(worst, abs(np.linalg.norm(hp[body] - knuckle_np(hp, q[:, j], hp[knuckle]))
                                   - L0))
    return worst


@pytest.mark.parametrize("path", sorted(HP.glob("*.toml")), ids=lambda p: p.name)
def test_link_lengths_held_to_1e_9_mm_for_every_type(path):
    hp = load_hardpoints(path)
    s = CornerSolver(hp)
    travel, roll = np.linspace(-50, 50, 11), np.array([-2.0, 0.0, 2.0])
    T, F = (a.ravel() for a in np.meshgrid(travel, roll))
    q = s.solve(T, 0.0, F).q
    P = hp.points
    if hp.type == "five_link":
        pairs = list(FIVE_LINKS.values())
    elif hp.type in ("trailing_arm", "semi_trailing_arm"):
        pairs = [(a, b) for a in ("arm_pivot_inner", "arm_pivot_outer")
                 for b in ("wheel_center", "spindle", "spring_lower")]
        # and the pivot axis stays put: both bushings are fixed points of the arm
        for j in range(q.shape[1]):
            for b in ("arm_pivot_inner", "arm_pivot_outer"):
                assert np.abs(knuckle_np(hp, q[:, j], P[b]) - P[b]).max() < 1e-9
    elif hp.type == "twist_beam":
        pairs = [("arm_pivot", b) for b in ("wheel_center", "spindle", "beam_outer")]
    else:
        lower = [("lca_front", "lca_outer"), ("lca_rear", "lca_outer")]
        pairs = lower + ([("uca_front", "uca_outer"), ("uca_rear", "uca_outer")]
                         if hp.type == "double_wishbone" else [])
    if "tierod_inner" in P and hp.type != "five_link":
        pairs.append(("tierod_inner", "tierod_outer"))
    assert _held(hp, q, pairs) < 1e-9


@pytest.mark.parametrize("hp", [trailing_arm(), trailing_arm((330, 260, 290), (410, 507, 270),
                                                             "semi_trailing_arm"), twist_beam()],
                         ids=["trailing_arm", "semi_trailing_arm", "twist_beam"])
def test_arm_lengths_held_in_bump_and_roll(hp):
    s = CornerSolver(hp)
    T, F = (a.ravel() for a in np.meshgrid(np.linspace(-80, 80, 9), [-4.0, 0.0, 4.0]))
    q = s.solve(T, 0.0, F).q
    pivots = ("arm_pivot",) if hp.type == "twist_beam" else ("arm_pivot_inner", "arm_pivot_outer")
    pairs = [(a, b) for a in pivots for b in ("wheel_center", "spindle", "spring_lower")]
    assert _held(hp, q, pairs) < 1e-9


# -- trailing arm ------------------------------------------------------------------------
def test_transverse_trailing_arm_keeps_camber_and_toe_and_follows_body_roll():
    hp = trailing_arm()
    s = CornerSolver(hp)
    df = Axle(s).sweep(np.linspace(-80, 80, 17)).table
    assert np.abs(df["camber_deg"]).max() < 1e-9          # no camber change in bump
    assert np.abs(df["toe_deg"]).max() < 1e-9             # nor toe
    assert abs(s.design()["camber_gain_deg_per_mm"]) < 1e-12
    assert abs(s.design()["bump_steer_deg_per_mm"]) < 1e-12
    # camber to the ground equals the body roll (seed 003): the left wheel leans with
    # the body, top inboard as the left side rises
    roll = np.linspace(-6, 6, 13)
    df = Axle(s).sweep(0.0, 0.0, roll).table
    np.testing.assert_allclose(df["camber_deg"], -roll, atol=1e-9)
    assert s.design()["roll_camber_coeff"] == pytest.approx(-1.0, abs=1e-12)
    right = Axle(hp.mirrored()).sweep(0.0, 0.0, roll).table
    np.testing.assert_allclose(right["camber_deg"], roll, atol=1e-9)
    # the roll centre of a trailing arm is on the ground, by both constructions
    assert abs(s.design()["rc_height_mm"]) < 1e-9
    assert abs(s.design()["rc_height_geometric_mm"]) < 1e-9


def _about_axis(hp, a, b, z):
    """Closed form: the wheel turned about the axis a-b until its centre rose z mm."""
    P = hp.points
    axis = P[b] - P[a]

    def rise(th):
        wc = P[a] + rodrigues_np(axis, th) @ (P["wheel_center"] - P[a])
        return wc[2] - P["wheel_center"][2]

    th = brentq(lambda t: rise(t) - z, -0.8, 0.8, xtol=1e-15)
    return th, rodrigues_np(axis, th)


@pytest.mark.parametrize("hp", [load_hardpoints(HP / "generic_semi_trailing_rear.toml"),
                                trailing_arm((330, 260, 290), (410, 507, 270), "semi_trailing_arm",
                                             spindle=(-0.5, 650, 297.0))],
                         ids=["shipped", "steep"])
def test_semi_trailing_arm_camber_and_toe_against_rotation_about_its_axis(hp):
    s = CornerSolver(hp)
    travel = np.linspace(-80, 80, 17)
    df = Axle(s).sweep(travel).table
    a0 = hp["spindle"] - hp["wheel_center"]
    a0 = a0 / np.linalg.norm(a0)
    for z, cam, toe in zip(travel, df["camber_deg"], df["toe_deg"]):
        _, R = _about_axis(hp, "arm_pivot_inner", "arm_pivot_outer", z)
        c_ref, t_ref = camber_toe(R @ a0)
        assert cam == pytest.approx(c_ref, abs=1e-9)
        assert toe == pytest.approx(t_ref, abs=1e-9)
    # the exact derivatives against central differences of the closed form
    h = 1e-3
    (_, Rp), (_, Rm) = (_about_axis(hp, "arm_pivot_inner", "arm_pivot_outer", d) for d in (h, -h))
    gain = (camber_toe(Rp @ a0)[0] - camber_toe(Rm @ a0)[0]) / (2 * h)
    steer = (camber_toe(Rp @ a0)[1] - camber_toe(Rm @ a0)[1]) / (2 * h)
    assert s.design()["camber_gain_deg_per_mm"] == pytest.approx(gain, abs=1e-8)
    assert s.design()["bump_steer_deg_per_mm"] == pytest.approx(steer, abs=1e-8)
    assert s.design()["camber_gain_deg_per_mm"] < -0.01          # camber gain in bump


# -- a five-link placed as a double wishbone ---------------------------------------------
def test_five_link_placed_as_a_double_wishbone_reproduces_its_curves():
    dw = load_hardpoints(HP / "generic_double_wishbone_front.toml")
    dw = dw.replace(suspension=dw.suspension.model_copy(update={"spring_lower_body": "knuckle"}))
    P = dw.points
    pts = {k: P[k] for k in ("tierod_inner", "tierod_outer", "wheel_center", "spindle",
                             "spring_upper", "spring_lower")}
    for level, arm in (("lower", "lca"), ("upper", "uca")):
        for end in ("front", "rear"):
            pts[f"{level}_{end}_inner"] = P[f"{arm}_{end}"]
            pts[f"{level}_{end}_outer"] = P[f"{arm}_outer"]
    ml = HardpointSet(dw.suspension.model_copy(update={"type": "five_link"}), dw.wheel, pts,
                      spring=dw.spring, vehicle=dw.vehicle)
    sweep = dict(travel_mm=np.linspace(-60, 60, 7), rack_mm=np.array([-20.0, 0.0, 20.0]),
                 roll_deg=np.array([-2.0, 0.0, 2.0]))
    a, b = Axle(dw).sweep(**sweep).table, Axle(ml).sweep(**sweep).table
    compared = 0
    for col in a.columns:
        x, y = a[col].to_numpy(), b[col].to_numpy()
        assert np.array_equal(np.isfinite(x), np.isfinite(y)), col
        f = np.isfinite(x)
        np.testing.assert_allclose(y[f], x[f], rtol=1e-9, atol=1e-9, err_msg=col)
        compared += f.any()
    assert compared >= len(METRICS) - 3         # all but anti-squat, ratio, ...


# -- twist beam --------------------------------------------------------------------------
def test_twist_beam_symmetric_travel_keeps_camber_and_toe():
    hp = twist_beam()
    s = CornerSolver(hp)
    df = Axle(s).sweep(np.linspace(-80, 80, 17)).table
    assert np.abs(df["camber_deg"]).max() < 1e-9
    assert np.abs(df["toe_deg"]).max() < 1e-9
    # the arm turns about the bushing line: the wheel centre stays on its circle in the
    # side-view plane, at constant y
    q = s.solve(np.linspace(-80, 80, 17)).q
    B, c = hp["arm_pivot"], hp["wheel_center"]
    for j in range(q.shape[1]):
        wc = knuckle_np(hp, q[:, j], c)
        assert wc[1] == pytest.approx(c[1], abs=1e-9)
        assert np.linalg.norm(wc - B) == pytest.approx(np.linalg.norm(c - B), abs=1e-9)


def _twist_rotation(hp, theta, side=1.0):
    """Rigid-beam closed form: this arm turned by theta about its line from the bushing
    to the twist axis on the centre plane."""
    B, tc = hp["arm_pivot"], hp["twist_center"]
    T0 = np.array([tc[0], 0.0, tc[2]])
    R = rodrigues_np(T0 - B, theta)
    rise = (B + R @ (hp["wheel_center"] - B))[2] - hp["wheel_center"][2]
    return R, rise


@pytest.mark.parametrize("theta_deg", [-6.0, -3.0, -1.0, 1.0, 3.0, 6.0])
def test_twist_beam_opposite_rotation_camber_against_the_rigid_beam_closed_form(theta_deg):
    hp = twist_beam(spindle=(-0.3, 645, 298.0))      # static camber and toe as well
    s = CornerSolver(hp)
    th = math.radians(theta_deg)
    R1, z1 = _twist_rotation(hp, th)                 # this arm up ...
    _, z2 = _twist_rotation(hp, -th)                 # ... the other (mirror) turned back
    # the body attitude that asks exactly these two wheel travels
    d0 = s.design()
    h0 = d0["half_track_mm"]
    heave, rt = 0.5 * (z1 + z2), 0.5 * (z1 - z2)
    phi = math.atan(-rt / h0)
    df = Axle(s).sweep(heave, 0.0, math.degrees(phi)).table
    a0 = hp["spindle"] - hp["wheel_center"]
    a0 = a0 / np.linalg.norm(a0)
    cam, toe = camber_toe(roll_x(phi) @ (R1 @ a0))   # to the ground: the body rolled
    assert df["wheel_travel_mm"].iloc[0] == pytest.approx(z1, abs=1e-9)
    assert df["camber_deg"].iloc[0] == pytest.approx(cam, abs=1e-9)
    assert df["toe_deg"].iloc[0] == pytest.approx(toe, abs=1e-9)


def test_twist_beam_roll_camber_and_roll_centre_from_the_twist_lines():
    hp = twist_beam()
    s = CornerSolver(hp)
    d = s.design()
    a0 = np.array([0.0, -1.0, 0.0])
    # d(camber to ground)/d(roll) = -1 (the body) + (d camber/d theta)/(dz/d theta) dz/dphi
    h = 1e-5
    (Rp, zp), (Rm, zm) = _twist_rotation(hp, h), _twist_rotation(hp, -h)
    dcam_dz = (camber_toe(Rp @ a0)[0] - camber_toe(Rm @ a0)[0]) / (zp - zm)
    expected = -1.0 + dcam_dz * (-d["half_track_mm"]) * math.pi / 180
    assert d["roll_camber_coeff"] == pytest.approx(expected, abs=1e-7)
    assert -1.0 < d["roll_camber_coeff"] < -0.1        # most but not all camber recovered
    # kinematic roll centre (both corners' roll-motion contact-point velocities) against
    # the line from the contact point through the twist line's front-view pole
    B, tc = hp["arm_pivot"], hp["twist_center"]
    T0 = np.array([tc[0], 0.0, tc[2]])
    cp = np.array([d["contact_point_x_mm"], d["contact_point_y_mm"], d["contact_point_z_mm"]])
    x_w = hp["wheel_center"][0]
    pole = B + (T0 - B) * (x_w - B[0]) / (T0[0] - B[0])
    # roll centre on y = 0 along the line from the CP through the pole... the kinematic
    # one is perpendicular to the CP's velocity about the twist line: independent reference
    k = (T0 - B) / np.linalg.norm(T0 - B)
    v = np.cross(k, cp - B)                          # CP velocity turning about the line
    rc_kin = cp[2] + cp[1] * v[1] / v[2] - cp[2]     # force line meets y = 0
    assert d["rc_height_mm"] == pytest.approx(rc_kin, abs=1e-6)
    rc_geo = (pole[2] - cp[2]) * (0 - cp[1]) / (pole[1] - cp[1])
    assert d["rc_height_geometric_mm"] == pytest.approx(rc_geo, abs=1e-6)
    # and the axle's roll centre from both corners' force lines is the same, on y = 0
    t = Axle(hp).sweep(0.0).table
    assert t["axle_rc_height_mm"].iloc[0] == pytest.approx(rc_kin, abs=1e-6)
    assert abs(t["axle_rc_lateral_mm"].iloc[0]) < 1e-6


def test_twist_beam_real_roll_is_the_twist_to_second_order():
    # equal and opposite wheel travels ask a little symmetric turn as well (the two
    # arms' travels are not odd in the twist angle): the camber stays within 0.01 deg
    # of the pure-twist closed form over +-4 deg of roll
    hp = twist_beam()
    s = CornerSolver(hp)
    h0 = s.design()["half_track_mm"]
    a0 = np.array([0.0, -1.0, 0.0])
    for phi_deg in (-4.0, -2.0, 2.0, 4.0):
        phi = math.radians(phi_deg)
        z = -h0 * math.tan(phi)
        th = brentq(lambda t: _twist_rotation(hp, t)[1] - z, -0.5, 0.5, xtol=1e-15)
        cam = camber_toe(roll_x(phi) @ _twist_rotation(hp, th)[0] @ a0)[0]
        got = Axle(s).sweep(0.0, 0.0, phi_deg).table["camber_deg"].iloc[0]
        assert got == pytest.approx(cam, abs=0.01)


def test_twist_beam_corners_solved_apart_agree_on_the_beam():
    # each corner's closure carries the other arm as its mirror image with the twist
    # reversed; solving the other corner on its own must find exactly that arm
    hp = twist_beam(spindle=(-0.3, 645, 298.0))
    s = CornerSolver(hp)
    T, F = (a.ravel() for a in np.meshgrid([-30.0, 0.0, 30.0], [-3.0, 3.0]))
    this, other = s.solve(T, 0.0, F).q, s.solve(T, 0.0, F, opposite=True).q
    B, tc = hp["arm_pivot"], hp["twist_center"]
    e_s, e_a = np.array([0.0, 1.0, 0.0]), np.array([tc[0], 0.0, tc[2]]) - B
    e_a /= np.linalg.norm(e_a)
    basis = np.column_stack([e_s, e_a])
    for j in range(this.shape[1]):
        beta, *_ = np.linalg.lstsq(basis, this[3:, j], rcond=None)
        np.testing.assert_allclose(basis @ beta, this[3:, j], atol=1e-12)   # in the span
        np.testing.assert_allclose(other[3:, j], basis @ (beta * [1.0, -1.0]), atol=1e-10)


def test_semi_trailing_roll_centre_two_constructions_agree():
    # about a fixed axis, the contact point's velocity is perpendicular to the line from
    # it to where the axis pierces its front-view plane: the kinematic (velocity) and
    # geometric (pole) roll centres coincide when the CP is below the wheel centre
    hp = trailing_arm((330, 260, 290), (410, 507, 270), "semi_trailing_arm")
    df = Axle(hp).sweep(np.linspace(-60, 60, 7)).table
    assert df["rc_height_mm"].iloc[3] == pytest.approx(df["rc_height_geometric_mm"].iloc[3],
                                                       abs=1e-9)
    assert 50 < df["rc_height_mm"].iloc[3] < 300
    # a closed form at the design position: the line from the CP through the pole
    P = hp.points
    a, b = P["arm_pivot_inner"], P["arm_pivot_outer"]
    pole = a + (b - a) * (0.0 - a[0]) / (b[0] - a[0])
    cp = np.array([0.0, 750.0, 0.0])
    assert df["rc_height_mm"].iloc[3] == pytest.approx(pole[2] * cp[1] / (cp[1] - pole[1]),
                                                       abs=1e-9)


def test_five_link_spring_seat_on_a_link_moves_with_the_link():
    # a seat on the link's own line stays there, at its distance from the body end
    hp = load_hardpoints(HP / "generic_multilink_rear.toml")
    a, b = hp["lower_rear_inner"], hp["lower_rear_outer"]
    seat = a + 0.6 * (b - a)
    hp = hp.replace({"spring_lower": seat})
    assert hp.spring_carrier == "lower_rear"
    s = CornerSolver(hp)
    travel = np.linspace(-60, 60, 13)
    sol = s.solve(travel)
    df = s.metrics(sol)
    for j in range(len(travel)):
        b_now = knuckle_np(hp, sol.q[:, j], b)
        seat_now = a + 0.6 * np.linalg.norm(b - a) * (b_now - a) / np.linalg.norm(b_now - a)
        assert df["spring_length_mm"].iloc[j] == pytest.approx(
            np.linalg.norm(hp["spring_upper"] - seat_now), abs=1e-9)
    # the motion ratio is the exact derivative of that length
    fd = -(df["spring_length_mm"].iloc[7] - df["spring_length_mm"].iloc[5]) / 20.0
    assert df["spring_mr"].iloc[6] == pytest.approx(fd, abs=2e-4)


# -- a new type is one local addition: a layout, a type class, its registry line ----------
def test_a_throw_away_type_added_in_one_place_solves_to_its_closed_form(monkeypatch):
    """A sliding pillar (Morgan): the knuckle slides without turning along a body-fixed
    pillar leaning inboard by alpha in front view. Its layout and kinematics are written
    here and registered with one line each; the corner then loads, solves and sweeps,
    and matches the closed forms: camber and toe constant (the knuckle does not turn),
    track change -2 z tan(alpha) (the wheel slides inboard as it rises), and the spring
    along the pillar compresses by z / cos(alpha): motion ratio 1 / cos(alpha)."""
    import casadi as ca

    from suspopt.geometry.layouts import PointLayout
    from suspopt.kinematics.primitives import perpendicular_pair, unit
    from suspopt.kinematics.types import SuspensionType

    pillar = ("pillar_bottom", "pillar_top")
    layout = PointLayout(
        "sliding_pillar", pillar + ("wheel_center", "spindle", "spring_upper", "spring_lower"),
        (), knuckle=("spindle", "spring_lower"), body=pillar,
        distinct=(pillar, ("wheel_center", "spindle"), ("spring_upper", "spring_lower")),
        carriers=("knuckle",), above=(("pillar_top", "pillar_bottom", "a pillar"),))

    class SlidingPillar(SuspensionType):
        branch_names = ("pillar",)
        steered = False
        has_steering_axis = False

        def closure(self, C):
            e = unit(C.P["pillar_top"] - C.P["pillar_bottom"])
            e1, e2 = perpendicular_pair(e)
            return [ca.dot(C.t, e1), ca.dot(C.t, e2)] + [1000.0 * C.g[i] for i in range(3)]

        def branch_indicators(self, C):
            e = unit(C.P["pillar_top"] - C.P["pillar_bottom"])
            return [ca.dot(C.R @ e, e)]

    SlidingPillar.layout = layout
    monkeypatch.setitem(LAYOUTS, layout.name, layout)
    monkeypatch.setitem(TYPES, layout.name, SlidingPillar())

    alpha, camber = math.radians(8.0), math.radians(1.5)
    e = np.array([0.0, -math.sin(alpha), math.cos(alpha)])
    bottom = np.array([0.0, 620.0, 150.0])
    hp = corner("sliding_pillar", {
        "pillar_bottom": bottom, "pillar_top": bottom + 300 * e,
        "wheel_center": (0, 700, 300), "spindle": (0, 600, 300 + 100 * math.tan(camber)),
        "spring_lower": bottom + 40 * e, "spring_upper": bottom + 290 * e})
    z = np.linspace(-60.0, 60.0, 7)
    t = Axle(hp).sweep(z).table
    assert t["camber_deg"].to_numpy() == pytest.approx(np.full(7, 1.5), abs=1e-9)
    assert t["toe_deg"].to_numpy() == pytest.approx(np.zeros(7), abs=1e-9)
    assert t["track_change_mm"].to_numpy() == pytest.approx(-2 * z * math.tan(alpha),
                                                            abs=1e-8)
    assert t["spring_mr"].to_numpy() == pytest.approx(np.full(7, 1 / math.cos(alpha)),
                                                      rel=1e-9)
    assert math.isnan(t["kpi_deg"].iloc[0])          # no steering axis: NaN, as declared
