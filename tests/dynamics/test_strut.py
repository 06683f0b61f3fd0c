"""MacPherson strut force balance, spring-axis design and the side-load quantities.

References: equilibrium of every force recomputed in numpy from the solved points; an
independent numpy formulation of the balance (8 unknowns: the ball-joint force whole,
with the arm's moment condition as an equation); virtual work on a numpy re-solve of
the mechanism (rigid-body kinematics written here, not the model's); three-force
concurrency of a planar strut; the seed 003 planar statics (digest section 2.2) for
the trend with the spring inclination; closed forms for the rod and the seats; finite
differences of re-solved designs for the exact derivatives."""

import math

import casadi as ca
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from conftest import HP
from geometries import planar_macpherson
from references import points_np, reference_balance
from suspopt.dynamics.corner_loads import G, corner_forces
from suspopt.dynamics.spring_axis import (inclined_spring_seats, spring_axis_angles,
                                          spring_clearance)
from suspopt.dynamics.strut import (corner_positions, guide_piston_spacing, rod_friction,
                                    rod_reactions, strut_balance)
from suspopt.dynamics.strut_loads import inclination_sweep, side_load_table, strut_function
from suspopt.geometry import load_hardpoints
from suspopt.kinematics import CornerSolver

VECTORS = ("ball_joint", "tierod", "spring", "rod_top", "top_mount", "lca_front_pivot",
           "lca_rear_pivot")


def _balance(model):
    q, p = ca.SX.sym("q", 6), ca.SX.sym("p", len(model.layout))
    Fc, Fw = ca.SX.sym("Fc", 3), ca.SX.sym("Fw", 3)
    b = strut_balance(corner_positions(model, q, p), Fc, Fw, model.side_sign)
    return ca.Function("b", [q, p, Fc, Fw], [b[k] for k in VECTORS] +
                       [b["spring_compression_N"]])


def _solved(hp, z):
    s = CornerSolver(hp)
    q = s.solve(np.array([z], float)).q[:, 0]
    return s, q


LOADS = [(np.array([0.0, 0.0, 4500.0]), np.zeros(3)),                 # static
         (np.array([-3600.0, 0.0, 6400.0]), np.array([190.0, 0.0, -490.0])),  # braking
         (np.array([0.0, 1500.0, 2200.0]), np.array([0.0, -340.0, -490.0]))]  # cornering


@pytest.mark.parametrize("name", ["sedan_macpherson_front", "generic_macpherson_front"])
@pytest.mark.parametrize("z", [-50.0, 0.0, 45.0])
def test_balance_closes_and_matches_an_independent_formulation(name, z):
    hp = load_hardpoints(HP / f"{name}.toml")
    s, q = _solved(hp, z)
    P = points_np(hp, s, q)
    f = _balance(s.model)
    for Fc, Fw in LOADS:
        out = [np.array(v).ravel() for v in f(q, s.p, Fc, Fw)]
        r = dict(zip(VECTORS + ("spring_compression_N",), out))
        FB, FT, FS, FD = r["ball_joint"], r["tierod"], r["spring"], r["rod_top"]
        forces = [(Fc, P["contact_point"]), (Fw, P["wheel_center"]), (FB, P["lca_outer"]),
                  (FT, P["tierod_outer"]), (FS, P["spring_lower"]), (FD, P["strut_top"])]
        scale = np.linalg.norm(Fc)
        sumF = sum(F for F, _ in forces)
        sumM = sum(np.cross(at, F) for F, at in forces)
        assert np.linalg.norm(sumF) < 1e-9 * scale
        assert np.linalg.norm(sumM) < 1e-9 * scale * 1000.0
        u = P["strut_top"] - P["strut_lower"]
        assert abs(FD @ u) < 1e-9 * scale * np.linalg.norm(u)       # no rod axial force
        # the arm: massless, in equilibrium under -F_B and its pivot reactions
        Rf, Rr = r["lca_front_pivot"], r["lca_rear_pivot"]
        assert np.linalg.norm(Rf + Rr - FB) < 1e-9 * scale
        M_arm = np.cross(P["lca_front"], Rf) + np.cross(P["lca_rear"], Rr) \
            - np.cross(P["lca_outer"], FB)
        assert np.linalg.norm(M_arm) < 1e-9 * scale * 1000.0
        assert np.linalg.norm(r["top_mount"] - FD - FS) < 1e-9 * scale
        ref = reference_balance(P, Fc, Fw, hp.side_sign)
        for k in ("ball_joint", "tierod", "spring", "rod_top"):
            assert np.allclose(r[k], ref[k], atol=1e-8 * scale, rtol=0), k


# -- virtual work on an independent re-solve of the mechanism ---------------------------

def _displaced(P, Ti, D_new, dz, moving):
    """Knuckle points after a rigid displacement (rotation vector w, translation t about
    the wheel centre) that keeps the arm, the tie rod and the strut axis through the top
    mount at ``D_new``, with the wheel centre raised by dz: numpy Newton with a
    finite-difference Jacobian (nothing of the suspopt model)."""
    c = P["wheel_center"]
    u0 = (P["strut_top"] - P["strut_lower"]) / np.linalg.norm(P["strut_top"] - P["strut_lower"])
    n1 = np.cross(u0, [1.0, 0, 0])
    n1 /= np.linalg.norm(n1)
    n2 = np.cross(u0, n1)
    L = {k: np.linalg.norm(P["lca_outer"] - P[k]) for k in ("lca_front", "lca_rear")}
    Lt = np.linalg.norm(P["tierod_outer"] - Ti)

    def move(x, X):
        return c + x[3:] + Rotation.from_rotvec(x[:3]).as_matrix() @ (X - c)

    def res(x):
        R = Rotation.from_rotvec(x[:3]).as_matrix()
        B, To, Lo = (move(x, P[k]) for k in ("lca_outer", "tierod_outer", "strut_lower"))
        d = D_new - Lo
        return np.array([np.linalg.norm(B - P["lca_front"]) - L["lca_front"],
                         np.linalg.norm(B - P["lca_rear"]) - L["lca_rear"],
                         np.linalg.norm(To - Ti) - Lt, d @ (R @ n1), d @ (R @ n2),
                         x[5] - dz])

    x = np.zeros(6)
    for _ in range(50):
        r = res(x)
        if np.max(np.abs(r)) < 1e-12:
            break
        J = np.column_stack([(res(x + h) - res(x - h)) / 2e-7 for h in 1e-7 * np.eye(6)])
        x = x - np.linalg.solve(J, r)
    assert np.max(np.abs(res(x))) < 1e-11
    return {k: move(x, P[k]) for k in moving}


@pytest.mark.parametrize("name", ["sedan_macpherson_front", "generic_macpherson_front"])
def test_spring_and_top_mount_forces_by_virtual_work(name):
    """Spring force from a virtual wheel travel, the top-mount force from virtual
    displacements of the top mount (the spring's upper seat moves with it where it sits
    on the pivot, as on the sedan; elsewhere it stays on the body and the top mount
    carries the rod alone): F_ext . dr + f_S dL_s + F_T . dD = 0."""
    hp = load_hardpoints(HP / f"{name}.toml")
    s, q = _solved(hp, 20.0)
    P = points_np(hp, s, q)
    Fc, Fw = LOADS[1]
    r = dict(zip(VECTORS + ("spring_compression_N",),
                 (np.array(v).ravel() for v in _balance(s.model)(q, s.p, Fc, Fw))))
    seat_on_top = np.allclose(hp["spring_upper"], hp["strut_top"])
    eps = 1e-3
    moving = ("contact_point", "wheel_center", "spring_lower")

    def work(D_shift, dz):
        out = []
        for sgn in (1.0, -1.0):
            X = _displaced(P, P["tierod_inner"], P["strut_top"] + sgn * D_shift, sgn * dz,
                           moving)
            up = P["spring_upper"] + (sgn * D_shift if seat_on_top else 0.0)
            out.append((X, np.linalg.norm(X["spring_lower"] - up)))
        (Xp, Lp), (Xm, Lm) = out
        ext = Fc @ (Xp["contact_point"] - Xm["contact_point"]) + \
            Fw @ (Xp["wheel_center"] - Xm["wheel_center"])
        return ext, Lp - Lm

    ext, dL = work(np.zeros(3), eps)
    f_S = -ext / dL
    assert f_S == pytest.approx(r["spring_compression_N"], rel=1e-6)
    F_T = np.array([-(sum(work(eps * e, 0.0) * np.array([1.0, f_S]))) / (2 * eps)
                    for e in np.eye(3)])
    expected = r["top_mount"] if seat_on_top else r["rod_top"]
    assert np.allclose(F_T, expected, atol=1e-5 * np.linalg.norm(Fc)), (F_T, expected)


# -- three-force concurrency -------------------------------------------------------------

def test_spring_line_through_the_load_and_arm_lines_intersection_cancels_the_side_load():
    """Planar strut, vertical wheel load only: the arm pulls along its front-view line,
    the tie rod (a copy of the arm behind it) carries nothing, so wheel load, arm and
    spring are three forces that balance only if they meet in one point: a spring line
    through the intersection of the wheel-load line and the arm line leaves the rod no
    side load; any other leaves one."""
    hp = planar_macpherson()
    cp_y, lo_in, lo_out = 770.0, (380.0, 160.0), (730.0, 140.0)   # camber 0: CP below WC
    z_I = lo_in[1] + (cp_y - lo_in[0]) * (lo_out[1] - lo_in[1]) / (lo_out[0] - lo_in[0])
    up = hp["spring_upper"]
    t = (up[2] - 560.0) / (up[2] - z_I)
    seat = np.array([0.0, up[1] + t * (cp_y - up[1]), 560.0])
    W = np.array([0.0, 0.0, 4000.0])
    for lower, expect_zero in ((seat, True), (seat + [0, 10.0, 0], False),
                               (hp["spring_lower"], False)):
        h = hp.replace({"spring_lower": lower})
        s = CornerSolver(h)
        r = dict(zip(VECTORS + ("spring_compression_N",),
                     (np.array(v).ravel() for v in _balance(s.model)(np.zeros(6), s.p, W,
                                                                      np.zeros(3)))))
        side = np.linalg.norm(r["rod_top"])
        if expect_zero:
            assert side < 1e-9 * 4000.0
            assert np.linalg.norm(r["tierod"]) < 1e-9 * 4000.0
        else:
            assert side > 10.0


# -- seed 003: the trend with the spring inclination --------------------------------------

def test_seed003_side_load_falls_as_the_spring_leans_inward(sedan):
    """Table 1 geometry at design, static front corner load 4.5 kN, spring turned about
    the top mount from -20 to +20 deg in 1 deg steps (seed 003's sweep). The planar
    statics of the digest (section 2.2) give a coaxial side load of about 0.30 W, which
    an inclination of about 16-17 deg cancels; the thesis reports about 800 N less with
    the spring leaning inward. The side load's lateral part must fall strictly with the
    inclination, its magnitude until the cancelling angle."""
    W = 4500.0
    hp = sedan.replace(vehicle=sedan.vehicle.model_copy(update={"cg_height_mm": 550.0}))
    df = inclination_sweep(hp, {"static": dict(ax_g=0.0, ay_g=0.0, vertical_factor=1.0)},
                           dict(mass_kg=2 * W / (G * 0.5), front_fraction=0.5,
                                unsprung_mass_kg=0.0),
                           clearance=dict(spring_inner_diameter_mm=150.0,
                                          damper_body_diameter_mm=50.0,
                                          guide_below_top_mm=120.0))
    assert list(df.inclination_deg) == list(range(-20, 21))
    lateral, side = df.side_load_lateral_N.to_numpy(), df.side_load_N.to_numpy()
    assert np.all(np.diff(lateral) < 0)
    assert 0.25 * W < lateral[20] < 0.40 * W                # coaxial: ~0.3 W
    null = np.interp(0.0, -lateral, np.arange(-20, 21))     # where the lateral part is 0
    assert 14.0 < null < 19.0
    k = int(math.floor(null)) + 20
    assert np.all(np.diff(side[:k + 1]) < 0)                # falls up to the null
    drop = side[20] - side[40]                               # 0 deg -> +20 deg
    assert 400.0 < drop < 1500.0                             # several hundred N
    # the coil clears the damper only while 290.7 sin(beta) <= 50 mm (about 9.9 deg)
    ok = df.inclination_deg[df.clearance_mm >= 0]
    limit = math.degrees(math.asin(50.0 / np.linalg.norm(sedan["spring_lower"]
                                                         - sedan["spring_upper"])))
    assert ok.min() == -math.floor(limit) and ok.max() == math.floor(limit)


# -- the spring seats and the rod ----------------------------------------------------------

def test_spring_seats_from_inclination_and_offset(sedan):
    P = sedan.points
    top, low = ca.DM(P["strut_top"]), ca.DM(P["strut_lower"])
    up, lo = inclined_spring_seats(top, low, 1.0, 12.0, -7.5, 280.0)
    up, lo = np.array(up).ravel(), np.array(lo).ravel()
    u = (P["strut_top"] - P["strut_lower"]) / np.linalg.norm(P["strut_top"] - P["strut_lower"])
    assert np.linalg.norm(lo - up) == pytest.approx(280.0, abs=1e-9)
    cosb = (up - lo) @ u / 280.0
    assert math.degrees(math.acos(cosb)) == pytest.approx(12.0, abs=1e-9)
    assert lo[1] - up[1] > 0.99 * 280 * math.sin(math.radians(12))   # seat outboard (+y)
    assert np.linalg.norm(up - P["strut_top"]) == pytest.approx(7.5, abs=1e-9)
    assert up[1] < P["strut_top"][1]                      # -7.5 mm: inboard (left corner)
    b, e, lean = (float(v) for v in spring_axis_angles(top, low, ca.DM(up), ca.DM(lo), 1.0))
    assert (b, e, lean) == pytest.approx((12.0, -7.5, 0.0), abs=1e-9)
    # the mirror (right) corner: same numbers, mirrored
    flip = np.array([1.0, -1.0, 1.0])
    upr, lor = inclined_spring_seats(ca.DM(P["strut_top"] * flip), ca.DM(P["strut_lower"] * flip),
                                     -1.0, 12.0, -7.5, 280.0)
    assert np.allclose(np.array(lor).ravel(), lo * flip, atol=1e-9)
    # Table 1 as printed: the spring axis is 1.386 deg off the strut (digest, table 3.4)
    b, e, lean = (float(v) for v in spring_axis_angles(top, low, ca.DM(P["spring_upper"]),
                                                      ca.DM(P["spring_lower"]), 1.0))
    theta = math.degrees(math.atan(math.hypot(math.tan(math.radians(b)),
                                              math.tan(math.radians(lean)))))
    assert theta == pytest.approx(1.386, abs=0.005)


def test_clearance_closed_form(sedan):
    """Upper seat on the strut axis: the lower seat sits L sin(beta) off it, the guide
    level (l1 down the strut) about l1 tan(beta); the room is (d_in - d_body) / 2."""
    P = sedan.points
    top, low = ca.DM(P["strut_top"]), ca.DM(P["strut_lower"])
    for beta in (-15.0, 5.0, 18.0):
        up, lo = inclined_spring_seats(top, low, 1.0, beta, 0.0, 290.0)
        at_seat, at_guide = (float(v) for v in spring_clearance(top, low, up, lo, 1.0,
                                                               150.0, 50.0, 120.0))
        b = math.radians(abs(beta))
        assert at_seat == pytest.approx(50.0 - 290.0 * math.sin(b), abs=1e-9)
        assert at_guide == pytest.approx(50.0 - 120.0 * math.tan(b), abs=1e-9)
    # an offset outboard of a lower seat swung outboard adds to it
    up, lo = inclined_spring_seats(top, low, 1.0, 5.0, 10.0, 290.0)
    at_seat, _ = (float(v) for v in spring_clearance(top, low, up, lo, 1.0, 150.0, 50.0, 120.0))
    assert at_seat == pytest.approx(50.0 - 10.0 - 290.0 * math.sin(math.radians(5.0)), abs=1e-9)


def test_rod_reactions_balance_the_rod_and_follow_the_stroke():
    F = np.array([300.0, -120.0, 0.0])
    l1, l2 = 140.0, 110.0
    R_A, R_B = (np.asarray(v) for v in rod_reactions(F, l1, l2))
    assert np.allclose(F + R_A + R_B, 0.0, atol=1e-12)                 # forces
    assert np.allclose(R_A * l1 + R_B * (l1 + l2), 0.0, atol=1e-9)    # moments about D
    mu = 0.08
    assert float(rod_friction(np.linalg.norm(F), l1, l2, mu)) == pytest.approx(
        mu * (np.linalg.norm(R_A) + np.linalg.norm(R_B)), rel=1e-12)
    # 30 mm of compression: the guide (on the tube) 30 mm nearer the top mount, the
    # piston (on the rod) 30 mm farther below the guide
    l1c, l2c = (float(v) for v in guide_piston_spacing(420.0, 450.0, l1, l2))
    assert (l1c, l2c) == pytest.approx((110.0, 140.0))


def test_corner_loads_sum_to_the_vehicle():
    """Both front and both rear corners together: vertical loads sum to n M g, side
    forces to M g ay, braking forces to M g ax; moments about the CG balance."""
    M, ff, h, L, t, m_u = 1500.0, 0.58, 520.0, 2650.0, 1540.0, 40.0
    ax, ay, n = -0.6, 0.4, 1.2
    tot = np.zeros(3)
    pitch = roll = 0.0
    a, b = L * (1 - ff), L * ff
    for front, x in ((True, a), (False, -b)):
        for side in (1.0, -1.0):
            F_cp, F_wc, Fz = (np.array(v).ravel() for v in corner_forces(
                ax, ay, 1.0, M, ff, h, L, t, 0.7, 1.0, 0.0, side, front))
            pitch += x * Fz + h * F_cp[0] + h * F_wc[0]      # about the CG, n = 1
            roll += side * 0.5 * t * Fz + h * F_cp[1]
            F_cp, F_wc, Fz = (np.array(v).ravel() for v in corner_forces(
                ax, ay, n, M, ff, h, L, t, 0.7, 1.0, m_u, side, front))
            tot += F_cp + F_wc + np.array([m_u * G * ax, m_u * G * ay, n * m_u * G])
    assert np.allclose(tot, [M * G * ax, M * G * ay, n * M * G], rtol=1e-12)
    # moments about the CG (tyre forces at the ground, h below it): the steady load
    # transfer is what pitch and roll balance demand
    assert pitch == pytest.approx(0.0, abs=1e-6)
    assert roll == pytest.approx(0.0, abs=1e-6)


# -- derivatives ----------------------------------------------------------------------------

def test_side_load_derivative_matches_finite_differences_of_resolved_designs(sedan):
    """d(side load)/d(hardpoint) at 25 mm of bump, braking: the exact derivative with the
    pose's response by the implicit function theorem, against central differences of
    designs re-solved by the continuation solver."""
    s = CornerSolver(sedan)
    m = s.model
    f = strut_function(m, ("side_load_N",))
    q, z, p = ca.SX.sym("q", 6), ca.SX.sym("z"), ca.SX.sym("p", len(m.layout))
    a = np.array([-0.7, 0.2, 1.0, 1849.22, 0.55, 49.5])
    y = f(q, z, p, a)
    res = m.closure(q, z, 0.0, p)
    total = ca.jacobian(y, p) - ca.jacobian(y, q) @ ca.solve(ca.jacobian(res, q),
                                                            ca.jacobian(res, p))
    z0 = 25.0
    hp = sedan.replace(vehicle=sedan.vehicle.model_copy(update={"cg_height_mm": 550.0}))
    s = CornerSolver(hp)
    q0 = s.solve(np.array([z0])).q[:, 0]
    D = np.array(ca.Function("d", [q, z, p], [total])(q0, z0, s.p)).ravel()
    names = m.layout.names
    for point, axis in (("strut_top", "y"), ("lca_outer", "z"), ("spring_lower", "y"),
                        ("tierod_outer", "x"), ("wheel_center", "y")):
        h = 1e-3
        vals = []
        for sgn in (1.0, -1.0):
            X = hp.points[point].copy()
            X["xyz".index(axis)] += sgn * h
            hs = hp.replace({point: X})
            ss = CornerSolver(hs)
            qq = ss.solve(np.array([z0])).q[:, 0]
            vals.append(float(f(qq, z0, ss.p, a)))
        fd = (vals[0] - vals[1]) / (2 * h)
        exact = D[names.index(f"{point}.{axis}")]
        assert exact == pytest.approx(fd, rel=1e-5, abs=1e-6), (point, axis)


def test_side_load_table_rows_are_the_balance_at_each_case(sedan):
    """The mapped table over (case, travel) against the numpy reference solved point by
    point on the solver's poses."""
    hp = sedan.replace(vehicle=sedan.vehicle.model_copy(update={"cg_height_mm": 550.0}))
    cases = {"static": dict(ax_g=0.0, ay_g=0.0, vertical_factor=1.0),
             "brake_turn": dict(ax_g=-0.5, ay_g=-0.5, vertical_factor=1.0)}
    veh = dict(mass_kg=1849.22, front_fraction=0.55, unsprung_mass_kg=49.5)
    z = np.array([-40.0, 0.0, 35.0])
    df = side_load_table(hp, cases, veh, z)
    s = CornerSolver(hp)
    sol = s.solve(z)
    half_track = abs(points_np(hp, s, np.zeros(6))["contact_point"][1])
    for (name, c) in cases.items():
        for k, zk in enumerate(z):
            P = points_np(hp, s, sol.q[:, k])
            Fc, Fw, Fz = (np.array(v).ravel() for v in corner_forces(
                c["ax_g"], c["ay_g"], 1.0, 1849.22, 0.55, 550.0, 2720.43, 2 * half_track,
                hp.vehicle.brake_front_fraction, 1.0, 49.5, 1.0, True))
            ref = reference_balance(P, Fc, Fw, 1.0)
            row = df[(df.case == name) & (df.travel_mm == zk)].iloc[0]
            assert row.side_load_N == pytest.approx(np.linalg.norm(ref["rod_top"]), abs=0.11)
            assert row.spring_force_N == pytest.approx(ref["spring_compression_N"], rel=1e-9)
            assert row.balance_residual_N < 1e-8


def test_rod_friction_over_travel_and_beyond_the_stroke(sedan):
    """Friction mu F (2 l1 + l2) / l2 with l1, l2 following the damper length of the
    kinematic sweep; undefined (NaN) once the piston would pass the guide."""
    hp = sedan.replace(vehicle=sedan.vehicle.model_copy(update={"cg_height_mm": 550.0}))
    z = np.array([-80.0, -40.0, 0.0, 40.0])
    rod = dict(guide_below_top_mm=50.0, guide_spacing_mm=60.0, friction_coefficient=0.1)
    df = side_load_table(hp, {"static": dict(ax_g=0.0, ay_g=0.0, vertical_factor=1.0)},
                         dict(mass_kg=1849.22, front_fraction=0.55, unsprung_mass_kg=49.5),
                         z, rod=rod)
    s = CornerSolver(hp)
    Ld = s.metrics(s.solve(z))["damper_length_mm"].to_numpy()
    c = Ld[2] - Ld                                          # compression from design
    l1, l2 = 50.0 - c, 60.0 + c
    F = df.side_load_N.to_numpy()
    ok = (l1 > 0) & (l2 > 0)
    assert list(ok) == [False, True, True, True]
    assert np.isnan(df.friction_N[0]) and np.isnan(df.guide_reaction_N[0])
    np.testing.assert_allclose(df.friction_N[ok], 0.1 * F[ok] * (2 * l1[ok] + l2[ok]) / l2[ok],
                               rtol=1e-9)
    np.testing.assert_allclose(df.piston_reaction_N[ok], F[ok] * l1[ok] / l2[ok], rtol=1e-9)


def test_the_right_corner_is_the_mirror_image(sedan):
    """The right corner (mirrored points) in the mirrored load case (ay -> -ay): the same
    side load, spring force and outboard lateral component; the longitudinal component
    along u x e1 changes sign with the mirrored frame."""
    hp = sedan.replace(vehicle=sedan.vehicle.model_copy(update={"cg_height_mm": 550.0}))
    veh = dict(mass_kg=1849.22, front_fraction=0.55, unsprung_mass_kg=49.5)
    z = np.array([-30.0, 0.0, 30.0])
    left = side_load_table(hp, {"c": dict(ax_g=-0.4, ay_g=0.5, vertical_factor=1.0)}, veh, z)
    right = side_load_table(hp.mirrored(), {"c": dict(ax_g=-0.4, ay_g=-0.5,
                                                      vertical_factor=1.0)}, veh, z)
    for col in ("side_load_N", "spring_force_N", "side_load_lateral_N", "tierod_force_N",
                "tyre_load_N", "top_mount_x_N", "top_mount_z_N"):
        np.testing.assert_allclose(right[col], left[col], rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(right.side_load_longitudinal_N, -left.side_load_longitudinal_N,
                               rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(right.top_mount_y_N, -left.top_mount_y_N, rtol=1e-9, atol=1e-9)
