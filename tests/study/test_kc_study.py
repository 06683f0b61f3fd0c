"""Issue 20 in a study: the K&C quantities of a bushed five-link rear, read back from
results.json, against the independent force-balance reference (tests/kinematics/
kc_reference.py): the rig's compliances and the toe and camber of the laden wheel under
a 0.7 g cornering case, whose tyre forces are worked out here by hand."""

from __future__ import annotations

import sys
import textwrap

import pytest

from conftest import ROOT, run_study

sys.path.insert(0, str(ROOT / "tests" / "kinematics"))
import kc_reference as ref  # noqa: E402

G = 9.80665
LINKS = ("upper_front_inner", "upper_rear_inner", "lower_front_inner", "lower_rear_inner",
         "tierod_inner")
M, F, H, L, MU = 1500.0, 0.55, 550.0, 2800.0, 40.0   # kg, front share, mm, mm, kg


@pytest.fixture(scope="module")
def doc(tmp_path_factory):
    folder = tmp_path_factory.mktemp("kc")
    bush = "".join(f"[axle.rear.bushings.{j}]\nradial_N_per_mm = 2000.0\n"
                   f"axial_N_per_mm = 500.0\n" for j in LINKS)
    text = textwrap.dedent(f"""\
        [study]
        name = "kc_rear"
        mode = "analyse"
        [vehicle]
        wheelbase_mm = {L}
        [load_states.laden]
        mass_kg = {M}
        front_fraction = {F}
        cg_height_mm = {H}
        [axle.rear]
        hardpoints = "{ROOT / 'hardpoints' / 'sedan_multilink_rear.toml'}"
        unsprung_mass_kg = {MU}
        [[load_cases]]
        name = "corner"
        ax_g = 0.0
        ay_g = 0.7
        [[targets]]
        quantity = "rear.kc.lateral_toe_deg_per_kN"
        max = 5.0
        [[targets]]
        quantity = "rear.toe_deg.corner"
        max = 5.0
        """) + bush
    code, doc, _ = run_study(folder, text)
    assert code == 0
    return doc


def corner():
    pts, r, s = ref.read_corner(ROOT / "hardpoints" / "sedan_multilink_rear.toml")
    return pts, r, s, {j: (2000.0, 500.0, None) for j in LINKS}


def test_rig_compliances_match_the_reference(doc):
    """Verified (suspopt's nonlinear rig, +-1 kN) against the reference's force balance
    at +-1 kN: the same loads, two formulations, to 1e-5; the moment to 1e-3, since the
    two apply it differently at a finite rotation (suspopt's does work on the yaw angle,
    the reference's is a fixed vector about z): their central differences differ by the
    truncation, 1e-4 at 1 kN m."""
    want = ref.rig_compliance(*corner(), load=1000.0)
    for k in ("lateral_toe_deg_per_kN", "lateral_camber_deg_per_kN", "braking_toe_deg_per_kN",
              "braking_compliance_mm_per_kN", "aligning_toe_deg_per_kN_m"):
        rel = 1e-3 if k.startswith("aligning") else 1e-5
        assert doc["quantities"][f"rear.kc.{k}"] == pytest.approx(want[k], rel=rel), k
        assert doc["predicted_quantities"][f"rear.kc.{k}"] == pytest.approx(want[k],
                                                                           rel=0.01), k


def test_toe_of_the_laden_wheel_under_cornering(doc):
    """The laden (outer) wheel of a 0.7 g turn: for the left corner the turn is to the
    right. By hand: rear axle load M g (1 - f); lateral transfer (1 - f) M g ay h / t onto
    the outer wheel; cornering force ay Fz toward the centre; the unsprung mass's weight and
    d'Alembert force at the wheel centre."""
    pts, r, s, bush = corner()
    a = ref.spin_axis(pts)
    t = 2 * abs(ref.contact_point(pts["wheel_center"], a, r)[1])
    ay = 0.7
    Fz = 0.5 * M * G * (1 - F) + (1 - F) * M * G * ay * H / t
    f_cp = (0.0, -ay * Fz, Fz)                   # toward the centre (-y) on the left wheel
    f_wc = (0.0, MU * G * ay, -MU * G)           # the right turn's inertia pushes it +y
    eq = ref.rig_equilibrium(pts, r, s, bush, force_cp=f_cp, force_wc=f_wc)
    static = ref.rig_equilibrium(pts, r, s, bush)
    assert doc["quantities"]["rear.toe_deg.corner"] == pytest.approx(eq["toe_deg"], abs=1e-6)
    assert doc["quantities"]["rear.toe_deg.corner.outer"] == \
        doc["quantities"]["rear.toe_deg.corner"]
    change = eq["toe_deg"] - static["toe_deg"]
    assert abs(change) > 0.05                    # the bushings steer it visibly
    assert doc["predicted_quantities"]["rear.toe_deg.corner"] == \
        pytest.approx(eq["toe_deg"], abs=0.05 * abs(change))
