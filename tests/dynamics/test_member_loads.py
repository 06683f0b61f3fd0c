"""Member loads (issue 20, item 4): every number checked against numpy written here --
the knuckle's, the arms' and the whole corner's equilibrium from the table's rows and
the hardpoints, MacPherson against the body-by-body solution, a five-link against its
own 6 x 6 force balance, bushings against K d and, infinitely stiff, against the rigid
corner -- and the study's results.json against an independent strut balance."""

import numpy as np
import pytest

from conftest import ROOT, corner
from references import points_np, reference_balance
from suspopt.dynamics.corner_loads import corner_forces
from suspopt.dynamics.member_loads import COLUMNS, member_loads
from suspopt.dynamics.strut_bodies import solve_bodies
from suspopt.geometry import load_hardpoints
from suspopt.geometry.bushings import Bushing
from suspopt.geometry.layouts import FIVE_LINKS
from suspopt.kinematics.solver import CornerSolver

VEHICLE = dict(mass_kg=1500.0, front_fraction=0.55, unsprung_mass_kg=40.0)
CASES = {"static": dict(ax_g=0.0, ay_g=0.0, vertical_factor=1.0),
         "braking": dict(ax_g=-0.8, ay_g=0.0, vertical_factor=1.0),
         "brake_in_turn": dict(ax_g=-0.5, ay_g=0.6, vertical_factor=1.0),
         "bump": dict(ax_g=0.2, ay_g=0.0, vertical_factor=2.0)}
FILES = {"double_wishbone": "generic_double_wishbone_front.toml",
         "macpherson": "generic_macpherson_front.toml",
         "five_link": "generic_multilink_rear.toml",
         "semi_trailing_arm": "generic_semi_trailing_rear.toml",
         "twist_beam": "generic_twist_beam_rear.toml",
         "minicar": "minicar_front.toml"}
#: the knuckle end of each link (the table names a link by its body end)
OUTER = {"tierod_inner": "tierod_outer", **dict(FIVE_LINKS.values())}


def cases(**extra):
    return {n: {**c, **VEHICLE, **extra} for n, c in CASES.items()}


def unit(v):
    return v / np.linalg.norm(v)


def loads_np(hp, s, ax, ay, n, vehicle=VEHICLE):
    """The case's (F_cp, F_wc) and the design points with a numpy contact point."""
    P = points_np(hp, s, np.zeros(6))
    v = hp.vehicle
    Fc, Fw, _ = (np.array(a, float).ravel() for a in corner_forces(
        ax, ay, n, vehicle["mass_kg"], vehicle["front_fraction"], v.cg_height_mm,
        v.wheelbase_mm, 2 * abs(P["contact_point"][1]), v.brake_front_fraction,
        v.drive_front_fraction, vehicle["unsprung_mass_kg"], hp.side_sign,
        s.model.options.axle == "front"))
    return P, Fc, Fw


def applied(rows, case, cs, sign):
    """(ax, ay, n) of a table block: its case as given or mirrored (wheel)."""
    c = cs[case]
    wheel = rows[0]["wheel"]
    if wheel == "-":
        return c["ax_g"], 0.0, c["vertical_factor"]
    inner = sign * c["ay_g"] > 0
    ay = c["ay_g"] if (wheel == "inner") == inner else -c["ay_g"]
    return c["ax_g"], ay, c["vertical_factor"]


def blocks(rows):
    out = {}
    for r in rows:
        out.setdefault((r["case"], r["wheel"]), []).append(r)
    return out


def F(r):
    return np.array([r["Fx"], r["Fy"], r["Fz"]])


def wrench(forces):
    """Sum of (force, point) pairs: (force, moment about the origin in N m)."""
    f = sum(a for a, _ in forces)
    m = sum(np.cross(p, a) for a, p in forces) / 1000.0
    return np.concatenate([f, m])


def solved(name, **replace):
    hp = corner(FILES[name])
    if replace:
        hp = hp.replace(**replace)
    return hp, CornerSolver(hp)


# -- equilibrium from the table alone ----------------------------------------------------
@pytest.mark.parametrize("name", ["double_wishbone", "macpherson", "minicar"])
def test_knuckle_and_arms_balance_from_the_table(name):
    hp, s = solved(name)
    rows = member_loads(s, cases())
    assert list(rows[0]) == list(COLUMNS)
    carrier = s.model.options.spring_lower_body
    for (case, wheel), rs in blocks(rows).items():
        P, Fc, Fw = loads_np(hp, s, *applied(rs, case, cases(), hp.side_sign))
        by = {r["member"]: r for r in rs}
        on_knuckle = [(Fc, P["contact_point"]), (Fw, P["wheel_center"])]
        for r in rs:
            if r["on"] == "knuckle":                              # the ball joints
                on_knuckle.append((F(r), P[r["at"]]))
            elif r["kind"] == "link":                             # a two-force link
                on_knuckle.append((-F(r), P[OUTER[r["at"]]]))
            elif r["member"] == "top mount":
                on_knuckle.append((-F(r), P["strut_top"]))
            elif r["kind"] == "spring" and carrier == "knuckle":
                on_knuckle.append((-F(r), P["spring_lower"]))
        scale = np.abs(Fc).max()
        assert np.abs(wrench(on_knuckle)).max() < 1e-7 * scale, (case, wheel)
        # each arm: the knuckle's reaction at the ball joint, the body's at the pivots
        # (and the spring where it sits on the arm)
        for arm, level in (("lca", "lower"), ("uca", "upper")):
            if f"{level} ball joint" not in by:
                continue
            bj = by[f"{level} ball joint"]
            on_arm = [(-F(bj), P[bj["at"]])]
            on_arm += [(-F(by[f"{level} arm {k} pivot"]), P[f"{arm}_{k}"])
                       for k in ("front", "rear")]
            if carrier == arm:
                on_arm.append((-F(by["spring"]), P["spring_lower"]))
            assert np.abs(wrench(on_arm)).max() < 1e-7 * scale
            # the rigid pivots share the load along their line equally (min norm)
            assert by[f"{level} arm front pivot"]["axial_N"] == pytest.approx(
                by[f"{level} arm rear pivot"]["axial_N"], rel=1e-9, abs=1e-6)


@pytest.mark.parametrize("name", list(FILES))
def test_the_whole_corner_balances_on_the_body_rows(name):
    """The unsprung corner (knuckle, arms, links, rod) as one free body: the tyre loads
    and, negated, every force the table puts on the body (at the body end; the spring's
    at its lower seat), plus a twist beam's crossbeam: sum zero, forces and moments."""
    hp, s = solved(name)
    rows = member_loads(s, cases())
    for (case, wheel), rs in blocks(rows).items():
        P, Fc, Fw = loads_np(hp, s, *applied(rs, case, cases(), hp.side_sign))
        forces = [(Fc, P["contact_point"]), (Fw, P["wheel_center"])]
        extra = np.zeros(6)
        for r in rs:
            if r["kind"] == "spring":
                forces.append((-F(r), P["spring_lower"]))
            elif r["on"] == "body":
                forces.append((-F(r), P[r["at"]]))
                if r["Mx"] is not None:        # a link holding the spring seat: its spin
                    M = np.array([r["Mx"], r["My"], r["Mz"]])
                    extra[3:] -= M
                    axis = unit(P[OUTER[r["at"]]] - P[r["at"]])
                    assert np.linalg.norm(np.cross(M, axis)) < 1e-6 * np.linalg.norm(M)
            elif r["kind"] == "beam":
                forces.append((F(r), P[r["at"]]))
                extra[3:] += [r["Mx"], r["My"], r["Mz"]]
        assert np.abs(wrench(forces) + extra).max() < 1e-7 * np.abs(Fc).max(), (case, wheel)
    members = {r["member"] for r in rows}
    if name == "five_link":
        assert set(FIVE_LINKS) | {"spring"} == members
    if name == "semi_trailing_arm":
        assert members == {"arm inner pivot", "arm outer pivot", "spring"}


# -- MacPherson: the body-by-body solution -----------------------------------------------
def test_macpherson_equals_the_body_by_body_solution():
    hp = corner("sedan_macpherson_front.toml")
    hp = hp.replace(vehicle=hp.vehicle.model_copy(update={"cg_height_mm": 550.0}))
    s = CornerSolver(hp)
    cs = cases()
    rows = member_loads(s, cs)
    assert len(blocks(rows)) == 5                   # brake_in_turn: inner and outer
    for (case, wheel), rs in blocks(rows).items():
        P, Fc, Fw = loads_np(hp, s, *applied(rs, case, cs, hp.side_sign))
        u = unit(P["strut_top"] - P["strut_lower"])
        b = solve_bodies(P, Fc, Fw, P["strut_top"] - 150 * u, P["strut_top"] - 270 * u)
        assert b["rank"] == 22 and b["residual_N"] < 1e-6
        by = {r["member"]: r for r in rs}
        want = {"lower ball joint": -b["ball_joint"],      # theirs: the knuckle's on the arm
                "lower arm front pivot": -b["lca_front_pivot"],   # the body's on the arm
                "lower arm rear pivot": -b["lca_rear_pivot"],
                "tie rod": -b["tierod_inner"], "top mount": -b["top_mount"]}
        scale = max(np.linalg.norm(v) for v in want.values())
        for m, v in want.items():
            assert np.abs(F(by[m]) - v).max() < 1e-6 * scale, (case, wheel, m)
        assert by["spring"]["axial_N"] == pytest.approx(b["spring_compression_N"], rel=1e-6)
        assert by["top mount"]["radial_N"] == pytest.approx(b["side_load_N"], rel=1e-6)


# -- five-link: its own force balance ----------------------------------------------------
def test_five_link_tensions_equal_a_hand_force_balance():
    """Five two-force links (tension along each, at its knuckle end) and the spring (on
    the knuckle, compression along its axis): the knuckle's six equations, 6 x 6."""
    hp, s = solved("five_link")
    hp = hp.replace(suspension=hp.suspension.model_copy(update={"spring_lower_body":
                                                                "knuckle"}))
    s = CornerSolver(hp)
    rows = member_loads(s, cases())
    for (case, wheel), rs in blocks(rows).items():
        P, Fc, Fw = loads_np(hp, s, *applied(rs, case, cases(), hp.side_sign))
        A = np.zeros((6, 6))
        for k, (inner, outer) in enumerate(FIVE_LINKS.values()):
            e = unit(P[inner] - P[outer])                  # tension pulls toward the body
            A[:3, k], A[3:, k] = e, np.cross(P[outer], e) / 1000.0
        e = unit(P["spring_lower"] - P["spring_upper"])    # compression pushes down
        A[:3, 5], A[3:, 5] = e, np.cross(P["spring_lower"], e) / 1000.0
        x = np.linalg.solve(A, -wrench([(Fc, P["contact_point"]), (Fw, P["wheel_center"])]))
        by = {r["member"]: r for r in rs}
        got = [by[m]["axial_N"] for m in FIVE_LINKS] + [by["spring"]["axial_N"]]
        assert np.abs(np.array(got) - x).max() < 1e-6 * np.abs(x).max(), (case, wheel)
        for m, (inner, outer) in FIVE_LINKS.items():   # each link: along itself
            assert np.abs(F(by[m]) - by[m]["axial_N"] * unit(P[outer] - P[inner])).max() \
                < 1e-6 * np.abs(x).max()


# -- bushings ----------------------------------------------------------------------------
def bushed(name, joints, radial, axial, conical=0.0):
    hp = corner(FILES[name])
    # model_construct: 1e9 N/mm is beyond a real bushing's plausible range, on purpose
    # (angular rates only where a part turns on the joint: the arm pivots)
    b = {j: Bushing.model_construct(
        radial_N_per_mm=radial, axial_N_per_mm=axial, torsional_N_m_per_deg=0.0, axis=None,
        conical_N_m_per_deg=conical if j in hp.layout.pivots else 0.0) for j in joints}
    hp = hp.replace(bushings=b)
    return hp, CornerSolver(hp)


BUSHED = {"double_wishbone": ("lca_front", "lca_rear", "uca_front", "uca_rear", "tierod_inner"),
          "macpherson": ("lca_front", "lca_rear", "strut_top", "tierod_inner"),
          "five_link": tuple(i for i, _ in FIVE_LINKS.values()),
          "semi_trailing_arm": ("arm_pivot_inner", "arm_pivot_outer"),
          "twist_beam": ("arm_pivot",)}


@pytest.mark.parametrize("name", list(BUSHED))
def test_bushing_force_is_its_rate_times_its_deflection(name):
    hp, s = bushed(name, BUSHED[name], 3000.0, 800.0, conical=20.0)
    rows = member_loads(s, cases())
    bush = [r for r in rows if r["kind"] == "bushing"]
    assert len(bush) == len(BUSHED[name]) * len(blocks(rows))
    for r in bush:
        assert r["deflection_mm"] > 1e-3                    # it gives
        assert r["axial_N"] == pytest.approx(800.0 * r["deflection_axial_mm"], rel=1e-9,
                                             abs=1e-9)
        assert abs(r["radial_N"]) == pytest.approx(3000.0 * r["deflection_radial_mm"],
                                                   rel=1e-9)
    if name == "five_link":        # a link's bushing carries the link's force (two routes:
        for rs in blocks(rows).values():        # the multiplier and K d)
            by = {r["member"]: r for r in rs}
            for m, (inner, _) in FIVE_LINKS.items():
                b = by[f"{inner} bushing"]
                assert np.abs(F(b) - F(by[m])).max() < 1e-6 * by[m]["F"] + 1e-6


@pytest.mark.parametrize("name", list(BUSHED))
def test_infinitely_stiff_bushings_give_the_rigid_loads(name):
    _, rigid = solved(name)
    _, stiff = bushed(name, BUSHED[name], 1e9, 1e9)
    r0, r1 = member_loads(rigid, cases()), member_loads(stiff, cases())
    stiff_rows = {(r["case"], r["wheel"], r["member"]): r for r in r1}
    scale = max(r["F"] for r in r0)
    for r in r0:
        b = stiff_rows[r["case"], r["wheel"], r["member"]]
        assert np.abs(F(b) - F(r)).max() < 1e-6 * scale, (r["case"], r["member"])
        if r["kind"] == "joint" and name != "five_link" and r["on"] == "body":
            assert b["kind"] == "bushing" and b["deflection_mm"] < 1e-4


# -- the study ---------------------------------------------------------------------------
STUDY = ROOT / "studies" / "sedan_macpherson_sideload.toml"
PARTS = {("static", "-"): (0.0, 0.0, 1.0), ("braking", "-"): (-0.8, 0.0, 1.0),
         ("cornering", "inner"): (0.0, 0.7, 1.0), ("cornering", "outer"): (0.0, -0.7, 1.0),
         ("brake_in_turn", "inner"): (-0.5, 0.5, 1.0),
         ("brake_in_turn", "outer"): (-0.5, -0.5, 1.0), ("bump", "-"): (0.0, 0.0, 2.0)}


def test_the_study_writes_the_table_and_a_strut_balance_confirms_it(example_run):
    code, doc, out = example_run(STUDY.name)
    assert code == 0
    rows = doc["member_loads"]
    assert {(r["case"], r["wheel"]) for r in rows} == set(PARTS)
    assert {r["axle"] for r in rows} == {"front"}
    hp = load_hardpoints(out / doc["hardpoint_files"]["front"])
    hp = hp.replace(vehicle=hp.vehicle.model_copy(update={"cg_height_mm": 550.0}))
    s = CornerSolver(hp)
    P = points_np(hp, s, np.zeros(6))
    for (case, wheel), rs in blocks(rows).items():
        ax, ay, n = PARTS[case, wheel]
        Fc, Fw, _ = (np.array(v).ravel() for v in corner_forces(
            ax, ay, n, 1849.22, 0.55, 550.0, 2720.43, 2 * abs(P["contact_point"][1]), 0.70,
            1.0, 49.5, 1.0, True))
        ref = reference_balance(P, Fc, Fw, 1.0)
        by = {r["member"]: r for r in rs}
        assert np.abs(F(by["top mount"]) + ref["rod_top"]).max() < 1e-6 * np.abs(Fc).max()
        assert np.abs(F(by["lower ball joint"]) - ref["ball_joint"]).max() < 1e-6 * np.abs(
            Fc).max()
        assert by["spring"]["axial_N"] == pytest.approx(ref["spring_compression_N"], rel=1e-6)
        assert by["tie rod"]["axial_N"] * unit(P["tierod_inner"] - P["tierod_outer"]) == \
            pytest.approx(ref["tierod"], rel=1e-6, abs=1e-6)
    # the report's section: the outer wheel of each case
    data = (out / "report_data.json").read_text()
    assert '"member_loads"' in data
    assert "Member loads" in (out / "report.html").read_text()


# -- the spring seat on a bushed part ----------------------------------------------------
@pytest.mark.parametrize("name, part, joints", [
    ("double_wishbone", "lca", ("lca_front", "lca_rear")),
    ("five_link", "lower_rear", ("lower_rear_inner",))])
def test_a_seat_on_a_bushed_part_moves_with_the_part(name, part, joints):
    """The knuckle and the part's bushed body joints translated by the same t: the part
    moves rigidly, so a point it carries moves by t (about the design pivots it would
    turn instead)."""
    import casadi as ca

    from suspopt.kinematics.templates import Corner
    from suspopt.kinematics.types import suspension_type

    hp = corner(FILES[name])
    P = {k: ca.DM(v) for k, v in hp.points.items()}
    t = np.array([3.0, -2.0, 5.0])
    C = Corner(suspension_type(hp.type), P, ca.DM(np.r_[t, 0, 0, 0]), 0.0, hp.side_sign,
               part, 0.0, {j: ca.DM(t) for j in joints})
    X = hp.points["spring_lower"]
    got = np.array(C.carried(P["spring_lower"], part)).ravel()
    assert np.abs(got - (X + t)).max() < 1e-9
