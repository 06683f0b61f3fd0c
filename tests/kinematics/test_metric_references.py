"""Every corner metric against an independent reference, off the design position.

The solver gives knuckle poses; everything else here is recomputed in numpy from the
DESIGN.md definitions: the moved points from the pose (numpy Cayley rotation), arm-carried
points by a rigid fit of the arm's three joints (Kabsch), the ground frame of body roll,
and derivative metrics by central differences of re-solved positions. Nothing calls
suspopt's metric code except to be checked.
"""

import math

import casadi as ca
import numpy as np
import pytest

from conftest import HP, cayley_np, knuckle_np
from geometries import planar_macpherson, planar_sla, side_view_planar
from references import closure_errors
from suspopt.geometry import load_hardpoints
from suspopt.kinematics.metrics import METRICS
from suspopt.kinematics.continuation import TOL_MM
from suspopt.kinematics.solver import CornerSolver

EZ = np.array([0.0, 0.0, 1.0])
FILES = ["minicar_front.toml", "sedan_macpherson_front.toml",
         "generic_double_wishbone_front.toml", "generic_macpherson_front.toml"]
# (travel mm, rack mm, roll deg): bump, rebound, steered both ways, rolled, combined
STATIONS = [(-40.0, 0.0, 0.0), (35.0, 0.0, 0.0), (0.0, 25.0, 0.0), (20.0, -30.0, 0.0),
            (0.0, 0.0, 2.5), (15.0, 10.0, -3.0)]
H_Z, H_R = 1e-3, 1e-3          # central-difference steps (mm of travel, mm of rack)


def unit(v):
    return v / np.linalg.norm(v)


def kabsch(A, B):
    """Rotation R and translation t with B = R A + t (3-point rigid fit, rows are points)."""
    ca_, cb = A.mean(axis=0), B.mean(axis=0)
    U, _, Vt = np.linalg.svd((A - ca_).T @ (B - cb))
    D = np.diag([1.0, 1.0, np.sign(np.linalg.det(Vt.T @ U.T))])
    R = Vt.T @ D @ U.T
    return R, cb - R @ ca_


class Station:
    """One solved station, its points moved and expressed in the ground frame."""

    def __init__(self, hp, q, rack, roll_deg, cp0_z):
        self.hp, self.q, self.rack = hp, q, rack
        P = hp.points
        phi = math.radians(roll_deg)
        c, s = math.cos(phi), math.sin(phi)
        # body roll about the centre-plane axis at design ground height, + left side up
        self.Rphi = np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
        self.o = np.array([0.0, 0.0, cp0_z])
        self.s = hp.side_sign
        self.K = lambda X: knuckle_np(hp, q, X)                             # noqa: E731
        G = self.G
        self.wc = G(self.K(P["wheel_center"]))
        self.a = unit(G(self.K(P["spindle"])) - self.wc)                   # spin axis, inboard
        down = unit(-(EZ - self.a[2] * self.a))
        self.cp = self.wc + hp.wheel.loaded_radius_mm * down
        self.lo = G(self.K(P["lca_outer"]))
        top = self.K(P["uca_outer"]) if hp.type == "double_wishbone" else P["strut_top"]
        self.up = G(top)
        self.u = unit(self.up - self.lo)
        self.inboard = unit(np.array([self.a[0], self.a[1], 0.0]))
        self.forward = self.s * np.cross(EZ, self.inboard)   # wheel heading in the ground

    def G(self, X):
        return self.o + self.Rphi @ (np.asarray(X) - self.o)

    def on_axis(self, z):
        return self.lo + self.u * (z - self.lo[2]) / self.u[2]

    def carried(self, X):
        """Design point X carried by the part the spring's lower seat is on (body frame)."""
        hp, P = self.hp, self.hp.points
        body = hp.suspension.spring_lower_body if hp.type == "double_wishbone" else "knuckle"
        if body == "knuckle":
            return self.K(X)
        f, r, o = (P[f"{body}_{k}"] for k in ("front", "rear", "outer"))
        R, t = kabsch(np.array([f, r, o]), np.array([f, r, self.K(o)]))
        return R @ X + t

    def lengths(self):
        P = self.hp.points
        spring = np.linalg.norm(P["spring_upper"] - self.carried(P["spring_lower"]))
        if self.hp.type == "macpherson":
            damper = np.linalg.norm(P["strut_top"] - self.K(P["strut_lower"]))
        elif "damper_upper" in P:
            damper = np.linalg.norm(P["damper_upper"] - self.carried(P["damper_lower"]))
        else:
            damper = spring
        return spring, damper

    def geometric_rc(self):
        """Roll centre from the link planes pierced at x = x_wc (MacPherson: the
        perpendicular to the strut through the top mount), height above the CP."""
        P, G, x = self.hp.points, self.G, self.wc[0]

        def pierce(a, b, c):          # line n_y y + n_z z = d in the plane x = x_wc
            n = np.cross(b - a, c - a)
            return np.array([n[1], n[2]]), n @ a - n[0] * x

        rows = [pierce(G(P["lca_front"]), G(P["lca_rear"]), self.lo)]
        if self.hp.type == "double_wishbone":
            rows.append(pierce(G(P["uca_front"]), G(P["uca_rear"]), self.up))
        else:
            d = self.Rphi @ (P["strut_top"] - self.K(P["strut_lower"]))   # strut axis
            top = self.up
            rows.append((d[1:], d[1:] @ top[1:]))        # perpendicular to it through the top
        N = np.array([r[0] for r in rows])
        cy, cz = self.cp[1], self.cp[2]
        if abs(np.linalg.det(N)) < 1e-9 * np.linalg.norm(N[0]) * np.linalg.norm(N[1]):
            d = np.array([N[0][1], -N[0][0]])        # parallel lines: IC at infinity along d
            return d[1] / d[0] * (0 - cy)
        ic = np.linalg.solve(N, np.array([r[1] for r in rows]))
        return (ic[1] - cz) * (0 - cy) / (ic[0] - cy)

    def positional(self, half_track0):
        """The metrics that are functions of this one position."""
        P, s = self.hp.points, self.s
        gi = self.on_axis(self.cp[2])
        ak = self.on_axis(self.wc[2])
        to = self.G(self.K(P["tierod_outer"]))
        ti = self.G(P["tierod_inner"] + np.array([0.0, self.rack, 0.0]))
        arm = to - (self.lo + self.u * ((to - self.lo) @ self.u))
        rod = ti - to
        spring, damper = self.lengths()
        f = self.forward
        return {
            "camber_deg": math.degrees(math.asin(self.a[2])),
            "toe_deg": math.degrees(math.atan2(-s * f[1], f[0])),
            "caster_deg": math.degrees(math.atan2(-self.u[0], self.u[2])),
            "kpi_deg": math.degrees(math.atan2(-s * self.u[1], self.u[2])),
            "scrub_radius_mm": (gi - self.cp) @ self.inboard,
            "mechanical_trail_mm": (gi - self.cp) @ f,
            "kingpin_offset_wc_mm": (ak - self.wc) @ self.inboard,
            "contact_point_x_mm": self.cp[0],
            "contact_point_y_mm": self.cp[1],
            "contact_point_z_mm": self.cp[2],
            "half_track_mm": s * self.cp[1],
            "track_change_mm": 2 * (s * self.cp[1] - half_track0),
            "wheelbase_change_mm": self.wc[0] - P["wheel_center"][0],
            "rc_height_geometric_mm": self.geometric_rc(),
            "spring_length_mm": spring,
            "damper_length_mm": damper,
            "road_wheel_angle_deg": math.degrees(math.atan2(f[1], f[0])),
            "tierod_arm_angle_deg": math.degrees(math.acos(unit(arm) @ unit(rod))),
        }


def stations(s, travel, rack, roll):
    """Solve and wrap stations (arrays broadcast), with the design ground height."""
    sol = s.solve(travel, rack, roll)
    cp0_z = s.design()["contact_point_z_mm"]
    return sol, [Station(s.hp, sol.q[:, k], sol.rack_mm[k], sol.roll_deg[k], cp0_z)
                 for k in range(sol.q.shape[1])]


def derivative_references(s, t, r, f):
    """Derivative metrics at (t, r, f) by central differences of re-solved positions."""
    hp = s.hp
    _, (zm, z0, zp) = stations(s, np.array([t - H_Z, t, t + H_Z]), r, f)
    _, (rm, _, rp) = stations(s, t, np.array([r - H_R, r, r + H_R]), f)
    d = {}
    # velocity (per mm of bump) of the knuckle point at the contact point, ground frame
    body_cp = hp["wheel_center"] + cayley_np(z0.q[3:]).T @ (
        z0.o + z0.Rphi.T @ (z0.cp - z0.o) - hp["wheel_center"] - z0.q[:3])
    v = (zp.G(zp.K(body_cp)) - zm.G(zm.K(body_cp))) / (2 * H_Z)
    v_wc = (zp.wc - zm.wc) / (2 * H_Z)
    W = (z0.Rphi @ (cayley_np(zp.q[3:]) - cayley_np(zm.q[3:])) / (2 * H_Z)
         @ cayley_np(z0.q[3:]).T @ z0.Rphi.T)
    omega = np.array([W[2, 1], W[0, 2], W[1, 0]])
    d["rc_height_mm"] = z0.cp[1] * v[1] / v[2]
    # a knuckle that does not turn in a view has its instant centre at infinity there
    # (NaN height, infinite swing arm); differences of exact rotations leave ~1e-13
    fv, sv = abs(omega[0]) > 1e-9, abs(omega[1]) > 1e-9
    d["fvic_height_mm"] = v[1] / omega[0] if fv else math.nan
    d["fvsa_mm"] = math.hypot(v[1], v[2]) / abs(omega[0]) if fv else math.inf
    d["svic_height_mm"] = -v[0] / omega[1] if sv else math.nan
    d["svsa_mm"] = math.hypot(v[0], v[2]) / abs(omega[1]) if sv else math.inf
    veh = hp.vehicle
    lh = (veh.wheelbase_mm or math.nan) / (veh.cg_height_mm or math.nan)
    brake = v_wc if veh.brakes == "inboard" else v
    fb, fd = veh.brake_front_fraction, veh.drive_front_fraction
    if hp.suspension.axle == "front":
        d["anti_dive_pct"] = 100 * fb * lh * brake[0] / brake[2]
        d["anti_lift_pct"] = 100 * fd * lh * v_wc[0] / v_wc[2]
        d["anti_squat_pct"] = math.nan
    else:
        d["anti_dive_pct"] = math.nan
        d["anti_lift_pct"] = -100 * (1 - fb) * lh * brake[0] / brake[2]
        d["anti_squat_pct"] = -100 * (1 - fd) * lh * v_wc[0] / v_wc[2]
    (Lm, Dm), (L0, _), (Lp, Dp) = zm.lengths(), z0.lengths(), zp.lengths()
    d["spring_mr"] = -(Lp - Lm) / (2 * H_Z)
    d["damper_mr"] = -(Dp - Dm) / (2 * H_Z)
    d["spring_mr_gradient_per_mm"] = -(Lp - 2 * L0 + Lm) / H_Z ** 2
    k, free = hp.spring.rate_N_per_mm, hp.spring.free_length_mm
    d["wheel_rate_N_per_mm"] = math.nan if k is None else (
        k * d["spring_mr"] ** 2 + (0 if free is None else
                                   k * (free - L0) * d["spring_mr_gradient_per_mm"]))
    pm, pp = zm.positional(0.0), zp.positional(0.0)
    d["camber_gain_deg_per_mm"] = (pp["camber_deg"] - pm["camber_deg"]) / (2 * H_Z)
    d["bump_steer_deg_per_mm"] = (pp["toe_deg"] - pm["toe_deg"]) / (2 * H_Z)
    qm, qp = rm.positional(0.0), rp.positional(0.0)
    gain = (qp["road_wheel_angle_deg"] - qm["road_wheel_angle_deg"]) / (2 * H_R)
    d["steer_gain_deg_per_mm"] = gain
    c = veh.c_factor_mm_per_rev
    d["steering_ratio"] = math.nan if c is None else (360.0 / c) / abs(gain)
    return d


def roll_camber_reference(s, t, r, f, h=1e-4):
    _, (a, _, b) = stations(s, t, r, np.array([f - h, f, f + h]))
    return (b.positional(0.0)["camber_deg"] - a.positional(0.0)["camber_deg"]) / (2 * h)


# tolerances: positions are exact to round-off; first differences to O(h^2), second
# differences (MR gradient, preload wheel rate) to what cancellation leaves
ABS = {"spring_mr_gradient_per_mm": 2e-6, "wheel_rate_N_per_mm": 2e-3,
       "fvsa_mm": None, "svsa_mm": None}
DERIVED = ("rc_height_mm", "fvic_height_mm", "fvsa_mm", "svic_height_mm", "svsa_mm",
           "anti_dive_pct", "anti_lift_pct", "anti_squat_pct", "spring_mr", "damper_mr",
           "spring_mr_gradient_per_mm", "wheel_rate_N_per_mm", "camber_gain_deg_per_mm",
           "bump_steer_deg_per_mm", "steer_gain_deg_per_mm", "steering_ratio")


def test_the_references_cover_every_metric():
    hp = load_hardpoints(HP / FILES[0])
    covered = set(Station(hp, np.zeros(6), 0.0, 0.0, 0.0).positional(0.0)) | set(DERIVED) \
        | {"roll_camber_coeff"}
    assert covered == set(METRICS)


@pytest.mark.parametrize("name", FILES)
def test_positional_metrics_off_design(name):
    s = CornerSolver(load_hardpoints(HP / name))
    t, r, f = (np.array(c) for c in zip(*STATIONS))
    sol, sts = stations(s, t, r, f)
    table = s.metrics(sol)
    half_track0 = s.design()["half_track_mm"]
    for k, st in enumerate(sts):
        for metric, ref in st.positional(half_track0).items():
            assert table[metric][k] == pytest.approx(ref, abs=1e-9), (metric, STATIONS[k])


@pytest.mark.parametrize("name", FILES)
@pytest.mark.parametrize("station", STATIONS, ids=lambda st: "t%+g r%+g roll%+g" % st)
def test_derivative_metrics_off_design(name, station):
    s = CornerSolver(load_hardpoints(HP / name))
    row = s.metrics(s.solve(*station)).iloc[0]
    for metric, ref in derivative_references(s, *station).items():
        if not math.isfinite(ref):
            assert row[metric] == ref or (math.isnan(ref) and math.isnan(row[metric])), metric
            continue
        tol = ABS.get(metric, 1e-6)
        if tol is None:                           # swing arms: metres long, relative
            assert row[metric] == pytest.approx(ref, rel=1e-5), (metric, station)
        else:
            assert row[metric] == pytest.approx(ref, rel=1e-6, abs=tol), (metric, station)
    assert row["roll_camber_coeff"] == pytest.approx(roll_camber_reference(s, *station),
                                                     rel=1e-6, abs=1e-8)


@pytest.mark.parametrize("make", [lambda: side_view_planar("rear"),
                                  lambda: side_view_planar("front", "inboard"), planar_sla,
                                  planar_macpherson], ids=["rear", "inboard", "sla", "strut"])
def test_derivative_metrics_of_analytic_linkages_off_design(make):
    # the rear axle (anti-squat, anti-lift in braking) and inboard brakes (WC basis)
    s = CornerSolver(make())
    # no rack travel: steering turns a planar linkage ~1e-11 rad/mm out of its plane,
    # which puts its instant centres at 1e7 mm instead of infinity
    for station in ((-30.0, 0.0, 0.0), (25.0, 0.0, 1.5)):
        row = s.metrics(s.solve(*station)).iloc[0]
        for metric, ref in derivative_references(s, *station).items():
            if not math.isfinite(ref):
                assert row[metric] == ref or (math.isnan(ref) and math.isnan(row[metric])), \
                    (metric, station)
                continue
            assert row[metric] == pytest.approx(ref, rel=1e-5, abs=ABS.get(metric) or 1e-6), \
                (metric, station)


def test_steering_ratio_is_the_c_factor_over_the_road_wheel_slope(minicar):
    # minicar C-factor 53 mm/rev: ratio = (360/53 deg of hand wheel per mm) / (deg per mm)
    s = CornerSolver(minicar)
    racks = np.linspace(-40, 40, 9)
    sol, sts = stations(s, 0.0, racks, 0.0)
    yaw = np.array([st.positional(0.0)["road_wheel_angle_deg"] for st in sts])
    table = s.metrics(sol)
    h = 1e-3
    for k, rv in enumerate(racks):
        _, (a, b) = stations(s, 0.0, np.array([rv - h, rv + h]), 0.0)
        slope = (b.positional(0.0)["road_wheel_angle_deg"]
                 - a.positional(0.0)["road_wheel_angle_deg"]) / (2 * h)
        assert table["steering_ratio"][k] == pytest.approx(360 / 53 / abs(slope), rel=1e-6)
    # rack to the left turns a left front wheel (steering arm ahead of the axle) right
    assert np.all(np.diff(yaw) < 0)
    # overall ratio over the rack stroke, a number a chassis engineer would quote
    mean = (360 / 53) * (racks[-1] - racks[0]) / abs(yaw[-1] - yaw[0])
    assert 10 < mean < 25


def test_wheelbase_change_against_a_side_view_four_bar():
    """side_view_planar moves in the side-view plane only: solve its four-bar (arm
    angles, scipy) for the wheel-centre height. Pitching the knuckle leaves the spin
    axis lateral, so the contact point stays straight below the wheel centre (it is not
    a knuckle-fixed point)."""
    from scipy.optimize import fsolve

    hp = side_view_planar("front")
    P = {k: v[[0, 2]] for k, v in hp.points.items()}           # side view (x, z)
    A, C, B0, D0 = P["lca_front"], P["uca_front"], P["lca_outer"], P["uca_outer"]
    La, Lc, Lk = (np.linalg.norm(B0 - A), np.linalg.norm(D0 - C), np.linalg.norm(D0 - B0))

    def knuckle(th):
        B = A + La * np.array([math.cos(th[0]), math.sin(th[0])])
        D = C + Lc * np.array([math.cos(th[1]), math.sin(th[1])])
        turn = math.atan2(*(D - B)[::-1]) - math.atan2(*(D0 - B0)[::-1])
        c, s = math.cos(turn), math.sin(turn)
        return B, D, lambda X: B + np.array([[c, -s], [s, c]]) @ (X - B0)

    th0 = [math.atan2(*(B0 - A)[::-1]), math.atan2(*(D0 - C)[::-1])]
    z = np.array([-60.0, -25.0, 30.0, 70.0])
    table = CornerSolver(hp).metrics(CornerSolver(hp).solve(z))
    for k, dz in enumerate(z):
        def eqs(th):
            B, D, T = knuckle(th)
            return [np.linalg.norm(D - B) - Lk, T(P["wheel_center"])[1] - 300.0 - dz]
        th = fsolve(eqs, th0, xtol=1e-13)
        T = knuckle(th)[2]
        wc = T(P["wheel_center"])
        cp = wc - np.array([0.0, 300.0])
        assert table["wheelbase_change_mm"][k] == pytest.approx(wc[0], abs=1e-8)
        assert table["contact_point_x_mm"][k] == pytest.approx(cp[0], abs=1e-8)
        assert table["contact_point_z_mm"][k] == pytest.approx(cp[1], abs=1e-8)
        assert table["caster_deg"][k] == pytest.approx(
            math.degrees(math.atan2(-(T(D0) - T(B0))[0], (T(D0) - T(B0))[1])), abs=1e-8)


def test_planar_sla_roll_centre_off_design_closed_form():
    # planar linkage: the instant centre is where the two arm lines meet, at any travel;
    # both roll-centre constructions go through it
    hp = planar_sla()
    s = CornerSolver(hp)
    z = np.array([-50.0, -20.0, 25.0, 60.0])
    sol = s.solve(z)
    table = s.metrics(sol)
    P = hp.points
    for k in range(len(z)):
        lo = knuckle_np(hp, sol.q[:, k], P["lca_outer"])[1:]
        uo = knuckle_np(hp, sol.q[:, k], P["uca_outer"])[1:]
        A, C = P["lca_front"][1:], P["uca_front"][1:]
        M = np.array([lo - A, C - uo]).T
        ic = A + np.linalg.solve(M, C - A)[0] * (lo - A)
        cp = np.array([table["contact_point_y_mm"][k], table["contact_point_z_mm"][k]])
        rc = (ic[1] - cp[1]) * (0 - cp[0]) / (ic[0] - cp[0])
        assert table["rc_height_mm"][k] == pytest.approx(rc, abs=1e-8)
        assert table["rc_height_geometric_mm"][k] == pytest.approx(rc, abs=1e-8)
        assert table["fvic_height_mm"][k] == pytest.approx(ic[1] - cp[1], abs=1e-7)
        assert table["fvsa_mm"][k] == pytest.approx(np.linalg.norm(ic - cp), rel=1e-10)
        # the knuckle turns about the IC: camber gain is -1/(y_wc - y_ic) rad per mm
        wc = knuckle_np(hp, sol.q[:, k], P["wheel_center"])[1:]
        assert table["camber_gain_deg_per_mm"][k] == pytest.approx(
            -math.degrees(1 / (wc[0] - ic[0])), rel=1e-9)


def test_planar_macpherson_geometric_roll_centre_off_design():
    # the strut slides through the top mount: the IC is where the lower-arm line meets
    # the perpendicular to the (moved) strut axis through the top mount
    hp = planar_macpherson()
    s = CornerSolver(hp)
    z = np.array([-45.0, 40.0])
    sol = s.solve(z)
    table = s.metrics(sol)
    P = hp.points
    for k in range(len(z)):
        K = lambda X: knuckle_np(hp, sol.q[:, k], X)[1:]  # noqa: E731
        lo, A, top = K(P["lca_outer"]), P["lca_front"][1:], P["strut_top"][1:]
        axis = top - K(P["strut_lower"])
        normal = np.array([axis[1], -axis[0]])
        ic = A + np.linalg.solve(np.array([lo - A, -normal]).T, top - A)[0] * (lo - A)
        cp = np.array([table["contact_point_y_mm"][k], table["contact_point_z_mm"][k]])
        rc = (ic[1] - cp[1]) * (0 - cp[0]) / (ic[0] - cp[0])
        assert table["rc_height_geometric_mm"][k] == pytest.approx(rc, abs=1e-8)
        assert table["rc_height_mm"][k] == pytest.approx(rc, abs=1e-8)


# -- the fast path's branch check, on its own ------------------------------------------------

def _other_tierod_branch(hp):
    """A pose on the other tie-rod assembly branch (the knuckle turned about the kingpin
    until the tie rod closes again) and the wheel travel it has."""
    from scipy.optimize import brentq

    P = hp.points
    lo, uo, c = P["lca_outer"], P["uca_outer"], P["wheel_center"]
    u = unit(uo - lo)
    L = np.linalg.norm(P["tierod_outer"] - P["tierod_inner"])
    Kx = np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
    rot = lambda th: np.eye(3) + np.sin(th) * Kx + (1 - np.cos(th)) * Kx @ Kx  # noqa: E731
    gap = lambda th: np.linalg.norm(lo + rot(th) @ (P["tierod_outer"] - lo)  # noqa: E731
                                    - P["tierod_inner"]) - L
    th = np.linspace(0.05, 2 * np.pi - 0.05, 400)
    k = np.nonzero(np.diff(np.sign([gap(x) for x in th])))[0][0]
    theta = brentq(gap, th[k], th[k + 1], xtol=1e-14)
    R = rot(theta)
    t = (lo - c) - R @ (lo - c)
    return np.concatenate([t, np.tan(theta / 2) * u]), t[2]


def test_fast_path_rejects_a_path_on_another_branch(minicar):
    s = CornerSolver(minicar)
    q_alt, z_alt = _other_tierod_branch(minicar)
    U = np.vstack([z_alt + np.array([0.5, 1.0, 1.5]), np.zeros(3)])
    # the fast path from there converges (tiny residual) but on the other branch: refused
    acc = s.model.batched.accumulator(3)
    _, Y = acc(np.concatenate([q_alt, [z_alt, 0.0]]), U, ca.repmat(ca.DM(s.p), 1, 3))
    Y = np.array(Y)
    assert Y[6].max() < TOL_MM                          # a genuine closure ...
    assert np.any(np.sign(Y[7:]) != s.branch0[:, None])  # ... of another assembly
    assert s._fast_path(q_alt, z_alt, 0.0, U) == (None, None)
    # and the careful continuation from there cannot stay on the design branch either
    from suspopt.errors import KinematicsError
    with pytest.raises(KinematicsError, match="dead point|cannot close"):
        s._careful_path(q_alt, z_alt, 0.0, U, "travel")
    # the same stations from the design branch are accepted as they are
    Q, res = s._fast_path(np.zeros(6), 0.0, 0.0, np.vstack([[5.0, 10.0, 15.0], np.zeros(3)]))
    assert Q is not None and res < TOL_MM


def test_fast_path_rejects_an_unconverged_step_and_continuation_recovers(minicar):
    s = CornerSolver(minicar)
    far = np.array([[110.0], [0.0]])        # one 110 mm step: two Newton steps are not enough
    assert s._fast_path(np.zeros(6), 0.0, 0.0, far) == (None, None)
    Q, res = s._careful_path(np.zeros(6), 0.0, 0.0, far, "travel")
    assert res < TOL_MM
    wc = knuckle_np(minicar, Q[:, 0], minicar["wheel_center"])
    assert wc[2] - minicar["wheel_center"][2] == pytest.approx(110.0, abs=1e-9)
    fine = s.solve(np.linspace(0, 110, 45)).q[:, -1]
    np.testing.assert_allclose(Q[:, 0], fine, atol=1e-9)


def test_reported_residual_is_the_worst_closure_error(minicar):
    # coarse stations force the careful continuation; the residual it reports is what
    # the closure equations (here recomputed in numpy) really leave
    from suspopt.kinematics.axle import Axle

    z = np.array([-90.0, 120.0])
    res = Axle(minicar).sweep(z, np.array([-35.0, 35.0]))
    assert 0.0 <= res.max_residual_mm <= TOL_MM
    sol = CornerSolver(minicar).solve(z, 35.0)
    worst = max(closure_errors(minicar, sol.q[:, k], 35.0).max() for k in range(2))
    assert worst <= TOL_MM * 1.01 and sol.max_residual_mm <= TOL_MM


def test_travel_only_sweep_reports_its_residual(minicar):
    from suspopt.kinematics.axle import Axle
    res = Axle(minicar).sweep(np.array([-90.0, 0.0, 120.0]))
    assert 0.0 <= res.max_residual_mm <= TOL_MM


def test_integer_travel_with_a_fractional_rack(minicar):
    # integer stations must not truncate the rack travel they are solved at
    s = CornerSolver(minicar)
    a, b = s.solve(np.array([0, 10, 20]), 2.5), s.solve(np.array([0.0, 10.0, 20.0]), 2.5)
    np.testing.assert_array_equal(a.q, b.q)
    assert np.all(a.rack_mm == 2.5)


@pytest.mark.parametrize("args,key", [((0.0, np.nan), "rack_mm"), ((0.0, 0.0, np.inf), "roll_deg"),
                                      ((np.nan,), "travel_mm"), ((0.0, 0.0, 45.0), "roll_deg"),
                                      ((0.0, 0.0, -45.0), "roll_deg")])
def test_solver_refuses_non_finite_and_extreme_inputs(minicar, args, key):
    from suspopt.errors import InputError
    with pytest.raises(InputError) as info:
        CornerSolver(minicar).solve(*args)
    assert info.value.key == key


def test_design_on_a_dead_point_is_refused(capsys, tmp_path):
    # lower ball joint straight below the lower arm's pivot axis: the arm is vertical,
    # at its dead point, so the design position fixes no assembly branch
    from suspopt.cli.main import main
    from suspopt.errors import InputError
    from suspopt.geometry import save_hardpoints
    from geometries import parallel_equal_arms

    hp = parallel_equal_arms()
    bad = hp.replace({"lca_front": np.array([200.0, 700.0, 300.0]),
                      "lca_rear": np.array([-200.0, 700.0, 300.0])})
    with pytest.raises(InputError) as info:
        CornerSolver(bad)
    assert info.value.key == "hardpoints"
    f = tmp_path / "dead.toml"
    save_hardpoints(bad, f)
    before = f.read_bytes()
    assert main(["kinematics", str(f), "--quiet", "--csv", str(tmp_path / "o.csv")]) == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert line == (f"suspopt: error: {f}: hardpoints: the design position sits on a dead "
                    "point (a link is tangent to its circle)")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["dead.toml"] and f.read_bytes() == before
