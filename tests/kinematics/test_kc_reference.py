"""The independent K&C-rig reference (kc_reference.py) checked against itself only by
*different* routes: the force-balance equilibrium (scipy root + central difference)
against the screw-theory closed form of a one-bushing corner, Maxwell-Betti reciprocity
and Clapeyron's energy theorem of the linear compliance, the rigid limit, the mirror, and
the sign conventions built from tilted wheels. The lead compares suspopt's compliance
model against this module (issue 20, item 7)."""

import math

import numpy as np
import pytest

from conftest import HP
from kc_reference import (INNER, LINKS, QUANTITIES, camber_toe_deg, contact_point,
                          mirror, one_spring_compliance, read_bushings, read_corner,
                          rig_compliance, rig_equilibrium, spin_axis)
from suspopt.geometry.io import hardpoints_toml, load_hardpoints

FILES = ("generic_multilink_rear.toml", "sedan_multilink_rear.toml")
K_R, K_A = 2000.0, 500.0


def corner(name):
    """(points, loaded radius, side_sign) read by suspopt's loader."""
    hp = load_hardpoints(HP / name)
    return ({k: np.array(v) for k, v in hp.points.items()}, hp.wheel.loaded_radius_mm,
            hp.side_sign)


def all_bushed(axis):
    return {joint: (K_R, K_A, axis) for joint in INNER}


def rel(a, b):
    return abs(a - b) / max(abs(a), abs(b))


@pytest.mark.parametrize("name", FILES)
def test_own_reader_matches_suspopt_loader_in_both_frames(name, tmp_path):
    hp = load_hardpoints(HP / name)
    adams = tmp_path / "adams.toml"
    adams.write_text(hardpoints_toml(hp, frame="adams"))
    assert 'frame = "adams"' in adams.read_text()
    for path in (HP / name, adams):
        points, r, side = read_corner(path)
        assert r == hp.wheel.loaded_radius_mm and side == hp.side_sign == 1.0
        for k, v in hp.points.items():
            np.testing.assert_allclose(points[k], v, atol=1e-9)


def test_bushing_tables_read_in_the_files_frame(tmp_path):
    path = tmp_path / "bushed.toml"
    text = (HP / FILES[0]).read_text().replace('frame = "iso8855"', 'frame = "adams"')
    path.write_text(text + "\n[bushings.tierod_inner]\nradial_N_per_mm = 2000.0\n"
                    "axial_N_per_mm = 500.0\naxis = [1.0, 2.0, 3.0]\n"
                    "[bushings.lower_front_inner]\nradial_N_per_mm = 3000.0\n"
                    "axial_N_per_mm = 900.0\nconical_N_m_per_deg = 0.0\n")
    b = read_bushings(path)
    assert set(b) == {"tierod_inner", "lower_front_inner"}
    assert b["tierod_inner"][:2] == (2000.0, 500.0) and b["lower_front_inner"][2] is None
    np.testing.assert_array_equal(b["tierod_inner"][2], [-1.0, -2.0, 3.0])
    path.write_text(text + "\n[bushings.tierod_inner]\nradial_N_per_mm = 2000.0\n"
                    "axial_N_per_mm = 500.0\nconical_N_m_per_deg = 1.0\n")
    with pytest.raises(ValueError, match="conical"):
        read_bushings(path)


@pytest.mark.parametrize("side", (1.0, -1.0))
def test_camber_toe_signs_from_tilted_wheels(side):
    """A wheel built with its top leaning outboard by g and its front turned toward the
    centre by t (DESIGN.md's definitions) reads camber +g and toe +t."""
    g, t = math.radians(2.0), math.radians(0.5)
    out = np.array([0.0, side, 0.0])                   # outboard
    up = np.array([0.0, 0.0, 1.0])
    heading = np.array([math.cos(t), -side * math.sin(t), 0.0])     # front toward centre
    top = math.cos(g) * up + math.sin(g) * out          # wheel-plane "up", leaning out
    top -= (top @ heading) * heading
    top /= np.linalg.norm(top)
    a = np.cross(heading, top) * side                   # spin axis, inboard
    assert a @ out < 0 and abs(a @ heading) < 1e-15 and abs(np.linalg.norm(a) - 1) < 1e-12
    camber, toe = camber_toe_deg(a, side)
    assert camber == pytest.approx(2.0, abs=1e-3) and toe == pytest.approx(0.5, abs=1e-3)
    # the contact point is below the wheel centre, leaning inboard with a top-out wheel
    cp = contact_point(np.zeros(3), a, 300.0)
    assert cp[2] == pytest.approx(-300.0 * math.cos(g), rel=1e-4) and cp @ out < 0


@pytest.mark.parametrize("name", FILES)
def test_zero_load_is_the_design_pose(name):
    points, r, side = corner(name)
    eq = rig_equilibrium(points, r, side, all_bushed(None))
    assert eq["residual"] < 1e-9
    np.testing.assert_allclose(eq["wc"], points["wheel_center"], atol=1e-9)
    np.testing.assert_allclose(eq["rotvec"], 0.0, atol=1e-12)
    assert all(abs(f) < 1e-9 for f in eq["link_forces"].values()) and abs(eq["R"]) < 1e-9
    # the files' stated static alignment (their header comments): -1.0 deg, 0.2 deg toe-in
    assert eq["camber_deg"] == pytest.approx(-1.0, abs=1e-3)
    assert eq["toe_deg"] == pytest.approx(0.2, abs=1e-3)


@pytest.mark.parametrize("name", FILES)
def test_stiff_bushings_give_no_compliance(name):
    """At 1e13 N/mm every quantity is below 1e-9 (at 1e12 the braking compliance is a true
    3.4e-9 mm/kN); scaling every rate by 1e9 scales the linear compliance by 1e-9, which
    the stiff corner's central difference follows to 1e-12 absolute (the rigid limit is
    approached as 1/k, not stopped at a solver floor)."""
    points, r, side = corner(name)
    c = rig_compliance(points, r, side, {j: (1e13, 1e13, None) for j in INNER})
    assert c["residual"] < 1e-8
    assert max(abs(c[q]) for q in QUANTITIES) < 1e-9
    soft = rig_compliance(points, r, side, all_bushed(None), load=100.0)
    stiff = rig_compliance(points, r, side, {j: (K_R * 1e9, K_A * 1e9, None) for j in INNER})
    for q in QUANTITIES:
        assert stiff[q] == pytest.approx(soft[q] * 1e-9, abs=1e-12), q
    assert max(abs(soft[q]) for q in QUANTITIES) > 1.0       # mm/kN, deg/kN·m: soft


@pytest.mark.parametrize("name", FILES)
@pytest.mark.parametrize("joint", list(INNER))
def test_one_bushing_equilibrium_equals_screw_closed_form(name, joint):
    """Root-solved force balance + central difference (at +-100 N, where the cubic
    truncation is ~2e-5 of the aligning quantities, ~1e-3 at +-1 kN·m) vs the one-freedom
    twist of the four rigid links and the CP line."""
    points, r, side = corner(name)
    bushing = (K_R, K_A, None)
    c = rig_compliance(points, r, side, {joint: bushing}, load=100.0)
    ref = one_spring_compliance(points, r, side, joint, bushing)
    assert c["residual"] < 1e-8
    for q in QUANTITIES:
        assert c[q] == pytest.approx(ref[q], rel=1e-4), q
    assert abs(ref["lateral_toe_deg_per_kN"]) > 1e-4     # a real, non-vanishing case


def test_bushing_rate_along_a_link_is_the_series_one():
    """With the bushing axis at 45 deg to the toe link the rate along the link is
    1/(u^T K^-1 u) = 800 N/mm, not u^T K u = 1250 N/mm: the equilibrium follows the
    former (the perpendicular part of the bushing's deflection only turns the link)."""
    points, r, side = corner(FILES[0])
    u = points["tierod_outer"] - points["tierod_inner"]
    u /= np.linalg.norm(u)
    n = np.cross(u, [0.0, 0.0, 1.0])
    axis = (u + n / np.linalg.norm(n)) / math.sqrt(2.0)
    ref = one_spring_compliance(points, r, side, "tierod_inner", (K_R, K_A, axis))
    assert ref["k_u"] == pytest.approx(1.0 / (0.5 / K_R + 0.5 / K_A), rel=1e-12)
    # +-30 N: the softer rate along the link makes +-100 N's cubic truncation 1.4e-4
    c = rig_compliance(points, r, side, {"tierod_inner": (K_R, K_A, axis)}, load=30.0)
    for q in QUANTITIES:
        assert c[q] == pytest.approx(ref[q], rel=1e-4), q
    naive = ref["lateral_toe_deg_per_kN"] * ref["k_u"] / (0.5 * K_R + 0.5 * K_A)
    assert rel(c["lateral_toe_deg_per_kN"], naive) > 0.3


def _response(points, r, side, bushings, loads):
    """Displacements conjugate to the generalized loads (CP x, y; WC x, y, z; rotation
    about z) of one equilibrium."""
    eq = rig_equilibrium(points, r, side, bushings, **loads)
    return np.concatenate([eq["cp"][:2], eq["wc"], eq["rotvec"][2:]]), eq


def _load(k, value):
    """The k-th generalized load (CP Fx, Fy; WC Fx, Fy, Fz; Mz) of size value."""
    cp, wc, mz = np.zeros(3), np.zeros(3), 0.0
    if k < 2:
        cp[k] = value
    elif k < 5:
        wc[k - 2] = value
    else:
        mz = value * 100.0           # N·mm: 100 mm lever so the columns are comparable
    return dict(force_cp=cp, force_wc=wc, moment_z=mz)


@pytest.mark.parametrize("name,axis", [(FILES[0], None), (FILES[1], "link")])
def test_maxwell_betti_reciprocity_and_clapeyron(name, axis):
    """The compliance matrix of the loaded points (CP in x and y, the wheel centre in x,
    y, z, the rotation about z; each column a central difference of two equilibria) is
    symmetric and positive definite, and the load's work equals twice the bushings'
    energy (the CP reaction does no work: the CP height is held)."""
    points, r, side = corner(name)
    bushings = all_bushed(axis)
    F = 100.0
    C = np.empty((6, 6))
    for k in range(6):
        plus, _ = _response(points, r, side, bushings, _load(k, F))
        minus, _ = _response(points, r, side, bushings, _load(k, -F))
        C[:, k] = (plus - minus) / (2 * F)
    C[5, :] *= 100.0                 # rotation -> mm at the 100 mm lever of the moment
    assert np.max(np.abs(C - C.T)) < 1e-4 * np.max(np.abs(C))
    assert np.all(np.linalg.eigvalsh(0.5 * (C + C.T)) > 0)
    # lateral and braking couplings at the CP: both well away from zero here
    assert abs(C[0, 1]) > 1e-2 * np.max(np.abs(C))
    # Clapeyron: F.(displacement) = sum g^T K^-1 g at a small load
    loads = _load(1, -side * F)
    moved, eq = _response(points, r, side, bushings, loads)
    zero, _ = _response(points, r, side, bushings, {})
    work = loads["force_cp"][:2] @ (moved - zero)[:2]
    f = np.array([eq["link_forces"][n] for n in LINKS])
    d = eq["bushing_displacements"]
    energy2 = 0.0
    for k, (inner, outer) in enumerate(LINKS.values()):
        span = eq["wc"] + _rot(eq["rotvec"]) @ (points[outer] - points["wheel_center"]) \
            - (points[inner] + d[inner])
        energy2 += f[k] * (span / np.linalg.norm(span)) @ d[inner]
    assert work == pytest.approx(energy2, rel=1e-3)


def _rot(rv):
    th = np.linalg.norm(rv)
    if th == 0:
        return np.eye(3)
    k = rv / th
    S = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(th) * S + (1 - math.cos(th)) * S @ S


@pytest.mark.parametrize("name", FILES)
@pytest.mark.parametrize("axis", (None, "link"))
def test_right_corner_mirror_gives_the_left_quantities_and_signs(name, axis):
    points, r, side = corner(name)
    left = rig_compliance(points, r, side, all_bushed(axis))
    right = rig_compliance(mirror(points), r, -side, all_bushed(axis))
    assert left["residual"] < 1e-8 and right["residual"] < 1e-8
    for q in QUANTITIES:
        assert right[q] == pytest.approx(left[q], rel=1e-7, abs=1e-12), q
    # a force toward the centre moves the wheel centre toward the centre, a rearward
    # one rearward
    assert left["lateral_compliance_mm_per_kN"] > 0.0
    assert left["braking_compliance_mm_per_kN"] > 0.0
    # the CP (the loaded point) moves with the load: the compliance matrix' diagonal
    for corner_points, s in ((points, side), (mirror(points), -side)):
        zero = rig_equilibrium(corner_points, r, s, all_bushed(axis))["cp"]
        lat = rig_equilibrium(corner_points, r, s, all_bushed(axis),
                              force_cp=(0.0, -s * 1000.0, 0.0))["cp"]
        assert -s * (lat - zero)[1] > 0.0


def test_translated_corner_has_the_same_compliance():
    """The sedan rear is the generic five-link moved by (-2980.45, 0, +20) mm: with the
    generic's loaded radius the rig sees the same corner, so every quantity is the same
    (no hidden dependence on the origin, e.g. of the moment balance)."""
    (gen, r, side), (sed, _, _) = corner(FILES[0]), corner(FILES[1])
    np.testing.assert_allclose(sed["wheel_center"] - gen["wheel_center"],
                               [-2980.45, 0.0, 20.0], atol=1e-9)
    a = rig_compliance(gen, r, side, all_bushed(None))
    b = rig_compliance(sed, r, side, all_bushed(None))
    for q in QUANTITIES:
        assert b[q] == pytest.approx(a[q], rel=1e-7), q


def test_design_spin_axis_and_contact_point_of_the_generic_file():
    """The contact point sits on the ground (z = 0 in the generic file) at the loaded
    radius below the wheel centre."""
    points, r, side = corner(FILES[0])
    cp = contact_point(points["wheel_center"], spin_axis(points), r)
    assert np.linalg.norm(cp - points["wheel_center"]) == pytest.approx(r, rel=1e-12)
    assert cp[2] == pytest.approx(0.0, abs=0.1)
