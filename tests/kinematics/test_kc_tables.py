"""The K&C tables (suspopt.kinematics.kc_tables): the compliance columns against the
nonlinear rig solved independently here, the force sheets' slopes against the linear
compliance, a rigid corner's zeros, and the two files holding the same numbers."""

import io
import re

import numpy as np
import pandas as pd
import pytest

from conftest import HP, bare_corner_text
from suspopt.geometry import load_hardpoints
from suspopt.kinematics.compliance import joints_of, rate_values
from suspopt.kinematics.kc_tables import FORCES, LONG_COLUMNS, kc_tables
from suspopt.kinematics.rig import Rig
from suspopt.kinematics.solver import CornerSolver

BUSHINGS = """
[bushings.lca_front]
radial_N_per_mm = 2000.0
axial_N_per_mm = 800.0
{angular}
[bushings.lca_rear]
radial_N_per_mm = 1500.0
axial_N_per_mm = 600.0

[bushings.tierod_inner]
radial_N_per_mm = 3000.0
axial_N_per_mm = 3000.0
"""
ANGULAR = "conical_N_m_per_deg = 5.0\ntorsional_N_m_per_deg = 2.0\n"
#: DESIGN.md's K&C table, written out here: quantity -> (test, response index of the
#: rig's (toe, camber, wc_x, wc_inboard, wc_z), sign)
DESIGN_KC = {
    "lateral_toe_deg_per_kN": ("lateral", 0, 1), "lateral_camber_deg_per_kN": ("lateral", 1, 1),
    "lateral_compliance_mm_per_kN": ("lateral", 3, 1), "braking_toe_deg_per_kN": ("braking", 0, 1),
    "braking_compliance_mm_per_kN": ("braking", 2, -1),
    "traction_toe_deg_per_kN": ("traction", 0, 1),
    "aligning_toe_deg_per_kN_m": ("aligning", 0, 1),
    "aligning_camber_deg_per_kN_m": ("aligning", 1, 1)}
TRAVEL = np.arange(-40.0, 41.0, 20.0)


def bushed(tmp_path, angular=ANGULAR, name="bushed.toml"):
    f = tmp_path / name
    f.write_text(bare_corner_text("minicar_front.toml") + BUSHINGS.format(angular=angular))
    return load_hardpoints(f)


@pytest.fixture(scope="module")
def corner(tmp_path_factory):
    hp = bushed(tmp_path_factory.mktemp("kc"))
    return hp, kc_tables(hp, travel=TRAVEL)


def rig_kc(hp, q0, h=20.0):
    """The K&C quantities by central differences of the nonlinear rig at +-h N (N m),
    the loads (left corner, ISO 8855) spelt out from DESIGN.md."""
    s = CornerSolver(hp)
    joints = joints_of(hp)
    rig = Rig(s.model, joints, s.p, rate_values(hp, joints))
    rest = rig.equilibrium(q0)
    load = {"lateral": lambda f: {"f_cp": (0.0, -f, 0.0)},     # toward the centre: -y
            "braking": lambda f: {"f_cp": (-f, 0.0, 0.0)},     # rearward
            "traction": lambda f: {"f_wc": (f, 0.0, 0.0)},     # forward, at the wheel centre
            "aligning": lambda f: {"m_z": 1000.0 * f}}         # N m -> N mm, about +z
    out = {}
    for key, (test, k, sign) in DESIGN_KC.items():
        up, down = (rig.equilibrium(q0, start=rest["y"], **load[test](f))["responses"][k]
                    for f in (h, -h))
        out[key] = sign * (up - down) / (2 * h) * 1000.0          # per kN (kN m)
    return out


def test_travel_compliance_at_design_is_the_nonlinear_rigs(corner):
    hp, t = corner
    row = t.sheets["travel"].data.set_index("travel_mm").loc[0.0]
    ref = rig_kc(hp, np.zeros(6))
    for key, v in ref.items():
        assert abs(v) > 1e-3, key                  # every test gives something here
        assert row[f"kc.{key}"] == pytest.approx(v, rel=1e-3), key


def test_travel_compliance_off_design_is_the_rigs_at_that_station(tmp_path):
    """Translational bushings only: no wind-up away from the design position, so the
    linear compliance is the exact derivative at every station (one mapped call)."""
    hp = bushed(tmp_path, angular="")
    sheet = kc_tables(hp, travel=TRAVEL).sheets["travel"].data.set_index("travel_mm")
    q = CornerSolver(hp).solve(TRAVEL).q
    for k, z in enumerate(TRAVEL):
        ref = rig_kc(hp, q[:, k])
        for key, v in ref.items():
            assert sheet.loc[z, f"kc.{key}"] == pytest.approx(v, rel=1e-4, abs=1e-7), (z, key)


def test_force_sheets_slope_at_zero_is_the_linear_compliance(corner):
    """The nonlinear rig's sweeps (the sheets) against the KKT compliance (the travel
    sheet at design): Richardson's central difference of the +-0.5 and +-1 kN rows."""
    _, t = corner
    lin = t.sheets["travel"].data.set_index("travel_mm").loc[0.0]
    col = {0: "toe_change_deg", 1: "camber_change_deg", 2: "wheel_centre_x_mm",
           3: "wheel_centre_inboard_mm"}
    for key, (test, k, sign) in DESIGN_KC.items():
        s = t.sheets[test]
        d = s.data.set_index(s.input)[col[k]]
        assert d.loc[0.0] == 0.0
        d1, d2 = ((d.loc[h] - d.loc[-h]) / (2 * h) for h in (0.5, 1.0))
        slope = sign * (4 * d1 - d2) / 3
        assert slope == pytest.approx(lin[f"kc.{key}"], rel=1e-4), key


def test_force_sheets_cover_five_kilonewtons_each_way(corner):
    _, t = corner
    for test, (name, unit) in FORCES.items():
        s = t.sheets[test]
        assert s.input == name and s.units[name] == unit
        np.testing.assert_allclose(s.data[name], np.arange(-5.0, 5.01, 0.5))
    # large loads are nonlinear: the 5 kN toe is not 10 times the 0.5 kN toe
    d = t.sheets["aligning"].data.set_index("aligning_moment_kN_m")["toe_change_deg"]
    assert d.loc[5.0] != pytest.approx(10 * d.loc[0.5], rel=1e-4)


def test_a_corner_without_bushings_has_zero_compliance():
    hp = load_hardpoints(HP / "minicar_front.toml")
    assert not hp.bushings
    t = kc_tables(hp, travel=TRAVEL)
    kc = [c for c in t.sheets["travel"].data if c.startswith("kc.")]
    assert len(kc) == len(DESIGN_KC)
    assert (t.sheets["travel"].data[kc].to_numpy() == 0).all()
    for test in FORCES:
        s = t.sheets[test]
        assert (s.data[s.outputs].to_numpy() == 0).all()


def test_rigid_metrics_are_the_kinematics_commands(tmp_path, capsys):
    """Consistency check (the same solver, not a verification): the kinematic sheets are
    what `suspopt kinematics` writes for the same corner and ranges."""
    from suspopt.cli.main import main

    f = HP / "minicar_front.toml"
    t = kc_tables(load_hardpoints(f), travel=TRAVEL)
    for what, arg, grid in (("travel", "--travel", "-40:40:20"), ("roll", "--roll", "-3:3:0.25"),
                            ("rack", "--rack", "-40:40:2")):
        csv = tmp_path / f"{what}.csv"
        assert main(["kinematics", str(f), arg, grid, "--csv", str(csv), "--quiet"]) == 0
        ref = pd.read_csv(csv)
        s = t.sheets[what]
        metrics = [c for c in s.outputs if not c.startswith("kc.")]
        assert len(metrics) > 25 and {"camber_deg", "toe_deg", "track_change_mm",
                                      "wheelbase_change_mm", "spring_mr"} <= set(metrics)
        np.testing.assert_allclose(s.data[s.input], ref[s.input])
        np.testing.assert_allclose(s.data[metrics].to_numpy(float),
                                   ref[metrics].to_numpy(float), rtol=1e-12, atol=1e-12)
        # what the sheet leaves out is undefined at every station of the command's table
        left = set(ref.columns) - set(s.data.columns) - {"travel_mm", "rack_mm", "roll_deg",
                                                         "wheel_travel_mm"}
        assert ref[sorted(left)].isna().all().all()
    capsys.readouterr()


def test_csv_and_xlsx_hold_the_same_numbers_with_units(corner):
    _, t = corner
    long = pd.read_csv(io.BytesIO(t.csv_bytes()))
    assert tuple(long.columns) == LONG_COLUMNS
    book = pd.read_excel(io.BytesIO(t.xlsx_bytes()), sheet_name=None)
    assert list(book) == list(t.sheets) == ["travel", "roll", "rack", *FORCES]
    for test, df in book.items():
        heads = [re.fullmatch(r"(\S+) \[([^\]]+)\]", h) for h in df.columns]
        assert all(heads), df.columns
        names = [m[1] for m in heads]
        units = {m[1]: m[2] for m in heads}
        rows = long[long["test"] == test]
        inp = rows["input"].iloc[0]
        assert names[0] == inp and (rows["input_unit"] == units[inp]).all()
        for out, part in rows.groupby("output", sort=False):
            assert (part["output_unit"] == units[out]).all(), out
            np.testing.assert_allclose(part["input_value"], df[f"{inp} [{units[inp]}]"])
            # openpyxl writes 16 significant digits ("%.16g"), the CSV the shortest
            # round trip: the same double within half a unit of the 16th digit
            np.testing.assert_allclose(part["value"], df[f"{out} [{units[out]}]"],
                                       rtol=1e-15, atol=0, equal_nan=True)
        assert list(rows["output"].unique()) == names[1:]
    assert set(long.loc[long["output"] == "camber_deg", "output_unit"]) == {"deg"}
    assert set(long.loc[long["output"] == "kc.lateral_toe_deg_per_kN",
                        "output_unit"]) == {"deg/kN"}
    assert set(long.loc[long["test"] == "aligning", "input_unit"]) == {"kN m"}


def test_a_default_range_out_of_reach_is_halved(tmp_path):
    """The minicar rear as a front corner: its rack reaches -26 mm, so the default
    -40..40 mm is narrowed to -20..20 mm (a note says so); a given range is refused."""
    from suspopt.errors import InputError

    f = tmp_path / "rear_as_front.toml"
    f.write_text(bare_corner_text("minicar_rear.toml").replace('axle = "rear"',
                                                               'axle = "front"'))
    hp = load_hardpoints(f)
    t = kc_tables(hp, travel=TRAVEL)
    rack = t.sheets["rack"].data["rack_mm"]
    assert (rack.min(), rack.max()) == (-20.0, 20.0)
    assert len(t.notes) == 1 and "rack -40..40 mm out of reach" in t.notes[0]
    with pytest.raises(InputError, match="out of reach"):
        kc_tables(hp, travel=TRAVEL, rack=np.arange(-40.0, 41.0, 2.0))
