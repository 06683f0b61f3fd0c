"""The strut verification model (each body's equilibrium, numpy least squares) against
closed forms of a planar strut, and against the condensed CasADi balance on seed 003's
sedan strut over load cases, both turn directions and travel; missing strut inputs
refused by name (never NaN loads)."""

import numpy as np
import pytest

from conftest import corner
from suspopt.dynamics.spring_axis import inclined_spring_seats, spring_clearance
from suspopt.dynamics.strut_bodies import RANK, body_loads, solve_bodies
from suspopt.dynamics.strut_loads import (both_directions, inclination_sweep,
                                          side_load_table)
from suspopt.errors import InputError
from suspopt.kinematics import CornerSolver

# a planar front view (x = 0 plane, y outboard, z up): horizontal lower arm, its pivot
# axis along x; a tie rod parallel to it 150 mm behind
B, D, SL = np.array([0.0, 700.0, 175.0]), np.array([0.0, 580.0, 755.0]), \
    np.array([0.0, 600.0, 290.0])
U = (D - SL) / np.linalg.norm(D - SL)
PLANAR = {"lca_front": np.array([200.0, 400.0, 175.0]),
          "lca_rear": np.array([-200.0, 400.0, 175.0]), "lca_outer": B, "tierod_outer": np.array([-150.0, 690.0, 300.0]),
          "tierod_inner": np.array([-150.0, 400.0, 300.0]), "strut_top": D, "strut_lower": SL,
          "spring_upper": D, "spring_lower": D - 290.0 * U,            # coaxial
          "wheel_center": np.array([0.0, 776.0, 340.0]),
          "contact_point": np.array([0.0, 776.0, 0.0])}
L1, L2 = 150.0, 120.0
GUIDE, PISTON = D - L1 * U, D - (L1 + L2) * U


@pytest.mark.parametrize("Fy", [0.0, 1500.0, -1500.0])
def test_planar_strut_by_hand(Fy):
    """Knuckle and strut as one body in the front view: the horizontal arm takes a
    lateral force only, so F_Dz = -W, and moments about the ball joint give
    F_Dy = (W (y_P - y_D) - Fy (z_P - z_B)) / (z_D - z_B) (seed 003 digest 2.2, with a
    cornering force). A coaxial spring takes the axial part of (F_Dy, F_Dz); the rod the
    normal part, and as a beam on guide and piston R_A = F (l1 + l2) / l2,
    R_B = F l1 / l2. The tie rod, parallel to the arm and off the load plane, carries
    nothing."""
    W = 4500.0
    P = PLANAR
    r = solve_bodies(P, np.array([0.0, Fy, W]), np.zeros(3), GUIDE, PISTON)
    assert r["rank"] == RANK and r["residual_N"] < 1e-9 * W
    yP, zP = P["contact_point"][1:]
    FDy = (W * (yP - D[1]) - Fy * (zP - B[2])) / (D[2] - B[2])
    FD = np.array([0.0, FDy, -W])
    side = FD - (FD @ U) * U
    assert r["side_load_N"] == pytest.approx(np.linalg.norm(side), rel=1e-10)
    assert np.allclose(r["top_mount"], side, atol=1e-8 * W)
    assert r["spring_compression_N"] == pytest.approx(-(FD @ U), rel=1e-10)
    F = np.linalg.norm(side)
    assert np.linalg.norm(r["guide"]) == pytest.approx(F * (L1 + L2) / L2, rel=1e-9)
    assert np.linalg.norm(r["piston"]) == pytest.approx(F * L1 / L2, rel=1e-9)
    assert np.allclose(r["guide"] + r["piston"] + r["top_mount"], 0.0, atol=1e-8 * W)
    assert np.allclose(r["tierod_outer"], 0.0, atol=1e-8 * W)
    # the arm (a two-force member along y) balances the knuckle laterally:
    # F_B = tyre force + top-mount force; the pivots share it equally
    assert np.allclose(r["ball_joint"], [0.0, Fy + FDy, 0.0], atol=1e-8 * W)
    assert np.allclose(r["lca_front_pivot"], r["lca_rear_pivot"], atol=1e-8 * W)


def test_a_spring_through_the_concurrency_point_leaves_no_side_load():
    """Three forces on the planar strut (tyre, arm, spring): with the spring's line
    through the point where the tyre load's line meets the arm's line, the rod carries
    nothing (by hand: the arm line z = 175 and the vertical through the contact point
    meet at (776, 175); the spring from the top mount toward it)."""
    W = 4500.0
    c = np.array([0.0, 776.0, 175.0])
    s = (c - D) / np.linalg.norm(c - D)
    pts = dict(PLANAR, spring_lower=D + 290.0 * s)
    r = solve_bodies(pts, np.array([0.0, 0.0, W]), np.zeros(3), GUIDE, PISTON)
    assert r["side_load_N"] < 1e-9 * W
    assert r["spring_compression_N"] == pytest.approx(W / -s[2], rel=1e-10)


CASES = {"static": {}, "braking": {"ax_g": -0.8}, "cornering": {"ay_g": 0.7},
         "brake_in_turn": {"ax_g": -0.5, "ay_g": 0.5}, "bump": {"vertical_factor": 2.0},
         "accelerating": {"ax_g": 0.4}}
VEHICLE = dict(mass_kg=1849.22, front_fraction=0.55, unsprung_mass_kg=49.5)
ROD = dict(guide_below_top_mm=150.0, guide_spacing_mm=120.0, friction_coefficient=0.1)


@pytest.fixture(scope="module")
def sedan():
    hp = corner("sedan_macpherson_front.toml")
    return hp.replace(vehicle=hp.vehicle.model_copy(update={"cg_height_mm": 550.0}))


def test_bodies_agree_with_the_condensed_balance_on_the_seed003_strut(sedan):
    """Two formulations, one answer: over every load case, both turn directions and
    -50..+45 mm of travel the separate bodies give the condensed model's side load (to
    its smoothing, eps^2 / 2F), spring, tie-rod and ball-joint forces and the rod's
    guide and piston reactions."""
    cases = both_directions(CASES)
    z = np.linspace(-50.0, 45.0, 11)
    df = side_load_table(sedan, cases, VEHICLE, z, rod=ROD)
    s = CornerSolver(sedan)
    b = body_loads(s, s.solve(z).q, [dict(c, **VEHICLE) for c in cases.values()], ROD)
    assert np.nanmax(b["residual_N"]) < 1e-8
    for k in ("side_load_N", "side_load_lateral_N", "spring_force_N", "tierod_force_N",
              "ball_joint_force_N", "guide_reaction_N", "piston_reaction_N", "friction_N"):
        ref = df[k].to_numpy().reshape(len(cases), z.size)
        assert np.allclose(b[k], ref, rtol=1e-7, atol=1e-3), k
    # the outer wheel of a turn is the loaded one
    i, o = list(cases).index("cornering.inner"), list(cases).index("cornering.outer")
    fz = df["tyre_load_N"].to_numpy().reshape(len(cases), z.size)
    assert np.all(fz[o] > fz[i])


def test_both_directions_names_inner_and_outer():
    left = both_directions({"c": {"ay_g": -0.5}, "s": {}}, 1)
    assert left == {"c.inner": {"ax_g": 0.0, "ay_g": 0.5, "vertical_factor": 1.0},
                    "c.outer": {"ax_g": 0.0, "ay_g": -0.5, "vertical_factor": 1.0},
                    "s": {"ax_g": 0.0, "ay_g": 0.0, "vertical_factor": 1.0}}
    right = both_directions({"c": {"ay_g": 0.5}}, -1)
    assert right["c.inner"]["ay_g"] == -0.5 and right["c.outer"]["ay_g"] == 0.5


# -- item 9: a missing input is an error naming it -----------------------------------------

def test_missing_cg_height_is_an_error_naming_it():
    hp = corner("sedan_macpherson_front.toml")          # no CG height
    with pytest.raises(InputError, match=r"sedan_macpherson_front\.toml: "
                                         r"vehicle\.cg_height_mm: missing"):
        side_load_table(hp, {"static": {}}, VEHICLE, [0.0])
    with pytest.raises(InputError, match=r"vehicle\.cg_height_mm: missing"):
        inclination_sweep(hp, {"static": {}}, VEHICLE, [0.0])
    with pytest.raises(InputError, match=r"vehicle\.cg_height_mm"):
        body_loads(CornerSolver(hp), np.zeros((6, 1)), [dict(VEHICLE, ax_g=0.0, ay_g=0.0,
                                                            vertical_factor=1.0)])


@pytest.mark.parametrize("edit,pattern", [
    (lambda c, v, r: v.pop("front_fraction"), r"^vehicle\.front_fraction: missing"),
    (lambda c, v, r: v.update(mass_kg=float("nan")), r"^vehicle\.mass_kg: nan is not a finite"),
    (lambda c, v, r: c["static"].update(ax_g=None), r"^cases\.static\.ax_g: missing"),
    (lambda c, v, r: c["static"].update(ay=0.3), r"^cases\.static: unknown entry 'ay'"),
    (lambda c, v, r: r.pop("guide_spacing_mm"), r"^rod\.guide_spacing_mm: missing"),
])
def test_missing_strut_inputs_are_named(sedan, edit, pattern):
    cases, veh, rod = {"static": {}}, dict(VEHICLE), dict(ROD)
    edit(cases, veh, rod)
    with pytest.raises(InputError, match=pattern):
        side_load_table(sedan, cases, veh, [0.0], rod=rod)


def test_spring_axis_functions_refuse_missing_numbers(sedan):
    P = sedan.points
    with pytest.raises(InputError, match=r"^offset_mm: not a finite number"):
        inclined_spring_seats(P["strut_top"], P["strut_lower"], 1, 10.0, float("nan"), 290.0)
    with pytest.raises(InputError, match=r"^guide_below_top_mm: missing"):
        spring_clearance(P["strut_top"], P["strut_lower"], P["spring_upper"],
                         P["spring_lower"], 1, 150.0, 50.0, None)


def test_lateral_transfer_is_split_by_the_static_weight_share():
    """DESIGN.md: each axle takes its static weight share of the lateral load transfer
    M g ay h / t (by hand: front 0.58, rear 0.42 of it), and the mirrored turn swaps the
    corners (left in a left turn = right in a right turn)."""
    from suspopt.dynamics.corner_loads import G, corner_forces

    M, ff, h, L, t, ay = 1500.0, 0.58, 520.0, 2650.0, 1540.0, 0.6

    def fz(front, side, a):
        return float(np.array(corner_forces(0.0, a, 1.0, M, ff, h, L, t, 0.7, 1.0, 0.0,
                                            side, front)[2]))
    total = M * G * ay * h / t
    for front, share in ((True, ff), (False, 1 - ff)):
        # a left turn (ay > 0) loads the right (outer) corner
        assert fz(front, -1, ay) - fz(front, 1, ay) == pytest.approx(2 * share * total,
                                                                     rel=1e-12)
        assert fz(front, 1, ay) == pytest.approx(fz(front, -1, -ay), rel=1e-12)
