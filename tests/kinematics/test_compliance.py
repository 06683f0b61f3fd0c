"""Issue 20: the compliant corner. The linear compliance (the KKT solve the NLP uses)
against references it does not share: finite differences of the nonlinear equilibrium at
small loads, Clapeyron's theorem (the work of the load is twice the bushings' stored
energy), the rigid limit, and a corner without bushings."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import ROOT
from suspopt.geometry.bushings import Bushing
from suspopt.geometry.io import load_hardpoints
from suspopt.kinematics.compliance import (KC, RESPONSES, compliance_function, joints_of,
                                           kc_values, load_directions, rate_values)
from suspopt.kinematics.model import model_for
from suspopt.kinematics.rig import Rig
from suspopt.kinematics.solver import CornerSolver

FILES = ("minicar_front", "generic_double_wishbone_front", "sedan_macpherson_front",
         "sedan_multilink_rear", "generic_semi_trailing_rear", "generic_twist_beam_rear")


def bushed(name, radial=2000.0, axial=600.0, conical=4.0, torsional=1.5, joints=None):
    hp = load_hardpoints(ROOT / "hardpoints" / f"{name}.toml")

    def one(j):       # unchecked: the rigid limit's rates are beyond the plausible ranges
        pivot = j in hp.layout.pivots          # angular rates act on arm pivots only
        return Bushing.model_construct(radial_N_per_mm=radial, axial_N_per_mm=axial,
                                       conical_N_m_per_deg=conical if pivot else 0.0,
                                       torsional_N_m_per_deg=torsional if pivot else 0.0,
                                       axis=None)
    return hp.replace(bushings={j: one(j) for j in (joints or hp.layout.body)})


def linear(hp, q0=None):
    m, J = model_for(hp), joints_of(hp)
    q0 = np.zeros(6) if q0 is None else q0
    return np.array(compliance_function(m, J)(q0, m.pack(hp), rate_values(hp, J)))


def rig(hp):
    m, J = model_for(hp), joints_of(hp)
    return Rig(m, J, m.pack(hp), rate_values(hp, J))


@pytest.mark.parametrize("name", FILES)
def test_linear_compliance_is_the_derivative_of_the_nonlinear_equilibrium(name):
    """At +-5 N the nonlinear equilibrium's central difference is the linear compliance
    to 1e-6 (relative to the largest response of the test): the KKT system, its
    Jacobians and loads against Newton on the exact Lagrangian."""
    hp = bushed(name)
    C = linear(hp)
    r = rig(hp)
    dirs = load_directions(hp.side_sign)
    rest = r.equilibrium(np.zeros(6))
    for k, (test, d) in enumerate(dirs.items()):
        size = 5e3 if test == "aligning" else 5.0
        out = []
        for sign in (1, -1):
            load = sign * size * d
            kw = {"m_z": load[2]} if test == "aligning" else \
                {"f_wc": load} if test == "traction" else {"f_cp": load}
            out.append(r.equilibrium(np.zeros(6), start=rest["y"], **kw)["responses"])
        fd = (out[0] - out[1]) / (2 * size)
        scale = np.max(np.abs(C[:, k]))
        assert scale > 0
        np.testing.assert_allclose(C[:, k], fd, atol=1e-6 * scale + 1e-12,
                                   err_msg=f"{name} {test}")


@pytest.mark.parametrize("name", ("minicar_front", "sedan_multilink_rear",
                                  "generic_semi_trailing_rear"))
def test_work_of_the_load_is_twice_the_stored_energy(name):
    """Clapeyron: under a small traction force F at the wheel centre, F . u_wc (u from the
    linear compliance) equals sum d^T K d of the equilibrium's bushing deflections
    (translational rates only, so every bushing's energy is in K d)."""
    hp = bushed(name, conical=0.0, torsional=0.0)
    C = linear(hp)
    F = 1.0
    u = F * C[RESPONSES.index("wc_x"), list(KC_TESTS()).index("traction")]
    eq = rig(hp).equilibrium(np.zeros(6), f_wc=(F, 0.0, 0.0))
    d = eq["x"][6:].reshape(-1, 3)
    stored = float(np.sum(eq["bushing_forces"] * d))
    assert stored > 0
    assert F * u == pytest.approx(stored, rel=1e-5)


def KC_TESTS():
    from suspopt.kinematics.compliance import TESTS
    return TESTS


@pytest.mark.parametrize("name", ("minicar_front", "sedan_multilink_rear",
                                  "sedan_macpherson_front", "generic_twist_beam_rear"))
def test_infinitely_stiff_bushings_are_the_rigid_kinematics(name):
    """Translational rates of 1e13 N/mm: every compliance below 1e-9 (per kN), and under
    1 kN the equilibrium pose is the rigid continuation solver's to 1e-9 mm / rad."""
    hp = bushed(name, 1e13, 1e13, 0.0, 0.0)
    vals = kc_values(linear(hp))
    assert max(abs(float(v)) for v in vals.values()) < 1e-9
    q = CornerSolver(hp).solve(np.array([15.0])).q[:, 0]
    eq = rig(hp).equilibrium(q, f_cp=(-1000.0, -1000.0 * hp.side_sign, 0.0))
    np.testing.assert_allclose(eq["x"][:6], q, atol=1e-9)


@pytest.mark.parametrize("name", FILES)
def test_a_corner_without_bushings_gives_nothing(name):
    hp = load_hardpoints(ROOT / "hardpoints" / f"{name}.toml")
    assert not hp.bushings and joints_of(hp) == ()
    assert not np.any(linear(hp))


def test_right_corner_gives_the_left_corners_numbers():
    """The loads are mirrored for a right corner: its K&C numbers are the left one's."""
    hp = bushed("sedan_multilink_rear")
    left, right = kc_values(linear(hp)), kc_values(linear(hp.mirrored()))
    for k in KC:
        assert float(right[k]) == pytest.approx(float(left[k]), rel=1e-9, abs=1e-12)


def test_softer_bushing_more_compliance_and_signs():
    """Physical sense on the sedan five-link: halving every rate doubles every compliance
    (one linear spring system scaled), and the wheel centre moves with the force (toward
    the centre under a force toward the centre, rearward under braking)."""
    stiff = kc_values(linear(bushed("sedan_multilink_rear")))
    soft = kc_values(linear(bushed("sedan_multilink_rear", 1000.0, 300.0, 2.0, 0.75)))
    for k in KC:
        assert float(soft[k]) == pytest.approx(2 * float(stiff[k]), rel=1e-9)
    assert float(stiff["lateral_compliance_mm_per_kN"]) > 0
    assert float(stiff["braking_compliance_mm_per_kN"]) > 0


def test_over_travel_the_linearisation_follows_the_pose():
    """Away from the design position (15 mm bump, translational rates only so nothing is
    wound up) the linear compliance at the solved pose is the nonlinear rig's central
    difference at +-1 kN within its second-order error (2 %)."""
    hp = bushed("minicar_front", conical=0.0, torsional=0.0)
    q = CornerSolver(hp).solve(np.array([15.0])).q[:, 0]
    lin = kc_values(linear(hp, q))
    nl = rig(hp).kc(q)
    for k in KC:
        assert float(lin[k]) == pytest.approx(nl[k], rel=0.02, abs=1e-4), k


# -- against the independent force-balance reference (tests/kinematics/kc_reference.py) --
REF_JOINTS = ("upper_front_inner", "upper_rear_inner", "lower_front_inner",
              "lower_rear_inner", "tierod_inner")


def _reference_inputs(hp, axis):
    bush = {j: (b.radial_N_per_mm, b.axial_N_per_mm, axis) for j, b in hp.bushings.items()}
    return ({k: np.asarray(v) for k, v in hp.points.items()}, hp.wheel.loaded_radius_mm,
            hp.side_sign, bush)


@pytest.fixture(scope="module")
def ref():
    import sys
    sys.path.insert(0, str(ROOT / "tests" / "kinematics"))
    import kc_reference
    return kc_reference


@pytest.mark.parametrize("name", ("sedan_multilink_rear", "generic_multilink_rear"))
@pytest.mark.parametrize("mirrored", (False, True))
def test_five_link_against_the_force_balance_reference(ref, name, mirrored):
    """suspopt's linear compliance (energy + constraints, KKT) against the reference's
    force balance solved by scipy.optimize.root, central difference at +-100 N (its
    truncation ~2e-5 there): every K&C quantity to 1e-4 relative."""
    hp = bushed(name, conical=0.0, torsional=0.0, joints=REF_JOINTS)
    hp = hp.mirrored() if mirrored else hp
    lin = kc_values(linear(hp))
    want = ref.rig_compliance(*_reference_inputs(hp, None), load=100.0)
    for k in KC:
        assert float(lin[k]) == pytest.approx(want[k], rel=1e-4, abs=1e-7), k


@pytest.mark.parametrize("joint", REF_JOINTS)
def test_one_bushing_against_the_screw_closed_form(ref, joint):
    """One compliant bushing (axis along z, so the rate along the link is the series
    1/(u^T K^-1 u)), the other four links and the contact point's height rigid: the
    knuckle has one freedom, and the compliance is the closed form of its twist
    (do/ds)(dW/ds) / (k_u (dL/ds)^2) from the Plücker lines, in the reference."""
    hp = bushed("generic_multilink_rear", radial=2000.0, axial=500.0, conical=0.0,
                torsional=0.0, joints=(joint,))
    lin = kc_values(linear(hp))
    pts, r, s, _ = _reference_inputs(hp, None)
    want = ref.one_spring_compliance(pts, r, s, joint=joint, bushing=(2000.0, 500.0, None))
    for k in KC:
        assert float(lin[k]) == pytest.approx(want[k], rel=1e-6, abs=1e-9), k


@pytest.mark.parametrize("name", FILES)
def test_the_layouts_pivots_are_the_joints_that_hold_a_turning_part(name):
    """Angular rates are refused off the layout's pivots (geometry), so the types must
    give a part rotation exactly there (kinematics)."""
    import casadi as ca

    from suspopt.kinematics.templates import Corner

    hp = load_hardpoints(ROOT / "hardpoints" / f"{name}.toml")
    m = model_for(hp)
    P, _ = m.layout.unpack(ca.SX.sym("p", len(m.layout)))
    C = Corner(m.type, P, ca.SX.sym("q", 6), 0.0, hp.side_sign)
    held = {j for j in hp.layout.body if m.type.part_rotation(C, j) is not None}
    assert held == set(hp.layout.pivots)
