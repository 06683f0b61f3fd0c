"""Issue 20, bushings as inputs: a study's [axle.<a>.bushings.<joint>] over the corner
file's, key by key; its rates are inputs (and so decision variables); bad bushings are
refused in one line naming the file and the key."""

from __future__ import annotations

import textwrap

import pytest

from conftest import ROOT, refused, study_refused
from suspopt.study.loader import load_study

HEAD = textwrap.dedent(f"""\
    [study]
    name = "bushed"
    mode = "analyse"
    [vehicle]
    wheelbase_mm = 2350.0
    [load_states.laden]
    mass_kg = 775.0
    front_fraction = 0.5
    cg_height_mm = 350.0
    [axle.front]
    hardpoints = "{ROOT / 'hardpoints' / 'minicar_front.toml'}"
    unsprung_mass_kg = 30.0
    """)
TARGET = '[[targets]]\nquantity = "front.kc.lateral_toe_deg_per_kN"\nmax = 1.0\n'


def bushing(joint="lca_front", **rates):
    rates = rates or {"radial_N_per_mm": 2000.0, "axial_N_per_mm": 600.0}
    body = "".join(f"{k} = {v}\n" for k, v in rates.items())
    return f"[axle.front.bushings.{joint}]\n{body}"


def test_study_bushing_rates_are_inputs_and_reach_the_corner(tmp_path):
    f = tmp_path / "s.toml"
    f.write_text(HEAD + bushing(conical_N_m_per_deg=3.0, radial_N_per_mm=1500.0,
                                axial_N_per_mm=500.0) + TARGET)
    s = load_study(f)
    rates = {i.path: (i.value, i.unit) for i in s.inputs if ".bushings." in i.path}
    assert rates == {"axle.front.bushings.lca_front.radial_N_per_mm": (1500.0, "N/mm"),
                     "axle.front.bushings.lca_front.axial_N_per_mm": (500.0, "N/mm"),
                     "axle.front.bushings.lca_front.conical_N_m_per_deg": (3.0, "N m/deg"),
                     "axle.front.bushings.lca_front.torsional_N_m_per_deg": (0.0, "N m/deg")}
    assert list(s.hardpoints["front"].bushings) == ["lca_front"]


def test_a_study_table_overrides_the_corner_files_key_by_key(tmp_path):
    """A corner file with its own [bushings]: the study's key replaces that key only."""
    corner = (ROOT / "hardpoints" / "minicar_front.toml").read_text()
    hp = tmp_path / "corner.toml"
    hp.write_text(corner + "\n[bushings.tierod_inner]\nradial_N_per_mm = 3000.0\n"
                  "axial_N_per_mm = 2500.0\naxis = [0.0, 1.0, 0.0]\n")
    f = tmp_path / "s.toml"
    f.write_text(HEAD.replace(str(ROOT / "hardpoints" / "minicar_front.toml"), str(hp))
                 + "[axle.front.bushings.tierod_inner]\naxial_N_per_mm = 900.0\n" + TARGET)
    b = load_study(f).hardpoints["front"].bushings["tierod_inner"]
    assert (b.radial_N_per_mm, b.axial_N_per_mm) == (3000.0, 900.0)
    assert b.axis == [0.0, -1.0, 0.0]        # the adams file's +y is ISO 8855's -y


@pytest.mark.parametrize("extra, pattern", [
    (bushing("lca_outer"), r"axle\.front\.bushings\.lca_outer: .*no body-side joint "
                           r"'lca_outer'.*lca_front"),
    (bushing(radial_N_per_mm=2000.0), r"bushings\.lca_front\.axial_N_per_mm: missing key"),
    (bushing(radial_N_per_m=2.0e6, axial_N_per_mm=600.0),
     r"radial_N_per_m: unknown key \(did you mean 'radial_N_per_mm'\?\)"),
    (bushing(radial_N_per_mm=2.0e7, axial_N_per_mm=600.0),
     r"radial_N_per_mm: .*not plausible for a bushing radial rate"),
    (bushing(radial_N_per_mm=-5.0, axial_N_per_mm=600.0), r"radial_N_per_mm: .*greater than 0"),
    (bushing(radial_N_per_mm=2000.0, axial_N_per_mm=600.0, axis="[0.0, 0.0, 0.0]"),
     r"axis: .*zero vector"),
])
def test_bad_bushings_are_refused(capsys, tmp_path, extra, pattern):
    study_refused(capsys, tmp_path, HEAD + extra + TARGET, pattern)


def test_a_hardpoint_file_bushing_on_a_knuckle_point_is_refused(capsys, tmp_path):
    corner = (ROOT / "hardpoints" / "minicar_front.toml").read_text()
    hp = tmp_path / "corner.toml"
    hp.write_text(corner + "\n[bushings.uca_outer]\nradial_N_per_mm = 3000.0\n"
                  "axial_N_per_mm = 2500.0\n")
    refused(capsys, tmp_path, ["kinematics", hp, "--quiet"],
            r"bushings\.uca_outer: a double_wishbone corner has no body-side joint",
            named=hp)


def test_a_variable_on_a_bushing_rate(tmp_path):
    f = tmp_path / "s.toml"
    f.write_text(HEAD.replace('"analyse"', '"optimise"') + bushing() + TARGET + textwrap.dedent("""\
        [[variables]]
        path = "axle.front.bushings.lca_front.radial_N_per_mm"
        lower = 500.0
        upper = 8000.0
        """))
    var, = load_study(f).problem().variables
    assert (var.lower, var.upper, var.unit) == (500.0, 8000.0, "N/mm")


def test_angular_rates_off_the_pivots_are_refused(capsys, tmp_path):
    """A tie rod's inner joint is a single point: a conical rate there acts on nothing,
    and is refused rather than ignored."""
    study_refused(capsys, tmp_path, HEAD + bushing(
        "tierod_inner", radial_N_per_mm=3000.0, axial_N_per_mm=3000.0,
        conical_N_m_per_deg=5.0) + TARGET,
        r"tierod_inner\.conical_N_m_per_deg: tierod_inner is a single-point joint")
