"""Hardpoint files: frames, mirroring, round trips, CSV and Adams names."""

import numpy as np
import pytest

from conftest import DATA, HP, all_hardpoint_files
from suspopt.geometry import (load_hardpoints, read_points_csv, rename_points, save_hardpoints,
                              write_points_csv)

# seed 001 Table 9, as printed (MotionView frame: x rearward, y right, z up)
TABLE9 = {"wheel_center": (2980, -650, -41.51), "lca_outer": (2957.1, -603.4, -172.9),
          "uca_outer": (2972.7, -543.2, 88.7), "tierod_inner": (3122.5, -220, -103.51),
          "lca_rear": (3113.9, -231.5, -195.4), "spring_lower": (2970.1, -438, -161.51)}


def test_adams_frame_is_converted_to_iso8855(minicar):
    for name, (x, y, z) in TABLE9.items():
        np.testing.assert_allclose(minicar[name], [-x, -y, z], atol=0)
    assert minicar.suspension.side == "left" and minicar.side_sign == 1.0


def test_ground_plane_from_loaded_radius(minicar):
    # zero camber: the ground is 343 mm below the wheel centre (seed 001: z = -384.51)
    from suspopt.kinematics import CornerSolver
    assert CornerSolver(minicar).design()["contact_point_z_mm"] == pytest.approx(-384.51, abs=1e-9)


@pytest.mark.parametrize("path", all_hardpoint_files(), ids=lambda p: p.name)
@pytest.mark.parametrize("frame", ["iso8855", "adams"])
def test_save_load_round_trip(path, frame, tmp_path):
    hp = load_hardpoints(path)
    out = tmp_path / "copy.toml"
    save_hardpoints(hp, out, frame=frame)
    back = load_hardpoints(out)
    assert back.suspension.frame == frame
    assert set(back.points) == set(hp.points)
    for k in hp.points:
        np.testing.assert_allclose(back[k], hp[k], atol=1e-6)
    assert back.wheel == hp.wheel and back.vehicle == hp.vehicle and back.spring == hp.spring


def test_mirror_flips_y_and_side(minicar):
    right = minicar.mirrored()
    assert right.suspension.side == "right" and right.side_sign == -1.0
    for k in minicar.points:
        np.testing.assert_allclose(right[k], minicar[k] * [1, -1, 1])
    twice = right.mirrored()
    for k in minicar.points:
        np.testing.assert_array_equal(twice[k], minicar[k])


def test_adams_csv_with_explicit_mapping_matches_the_toml(tmp_path, sedan):
    # seed 003 Table 1 as printed, OCR name "hpl_lc_rear" included
    csv = tmp_path / "table1.csv"
    csv.write_text("name,x,y,z\n"
                   "hpl_lca_front,60,-400,190\nhpl_lca_outer,240,-700,175\n"
                   "hpl_lc_rear,460,-390,205\nhpl_spring_lwr_seat,300,-590,465\n"
                   "hpl_strut_lwr_mount,300,-600,290\nhpl_subframe_front,-140,-550,215\n"
                   "hpl_subframe_rear,66,-450,190\nhpl_tierod_inner,467,-400,330\n"
                   "hpl_tierod_outer,410,-690,300\nhpl_top_mount,317.5,-580,755\n"
                   "hpl_wheel_center,260,-776,340\n")
    toml = tmp_path / "sedan.toml"
    toml.write_text('[suspension]\nname = "sedan via csv"\ntype = "macpherson"\n'
                    'frame = "adams"\nside = "left"\n[wheel]\nloaded_radius_mm = 340.0\n'
                    '[import]\ncsv = "table1.csv"\nnames = "adams"\n'
                    '[import.mapping]\nlca_rear = "hpl_lc_rear"\n'
                    '[hardpoints]\nspindle = [259.712728, -676.003571, 339.205185]\n')
    hp = load_hardpoints(toml)
    for k in ("lca_front", "lca_rear", "lca_outer", "strut_top", "strut_lower",
              "spring_upper", "spring_lower", "tierod_inner", "tierod_outer", "wheel_center"):
        np.testing.assert_allclose(hp[k], sedan[k], atol=1e-9, err_msg=k)
    assert "subframe_front" in hp.points          # unmapped points are kept as extras


def test_right_side_adams_names_use_hpr_prefix():
    pts = {"hpr_lca_front": np.zeros(3), "hpl_lca_front": np.ones(3)}
    out = rename_points(pts, "adams", "right")
    np.testing.assert_array_equal(out["lca_front"], np.zeros(3))


def test_explicit_spring_seat_wins_over_top_mount():
    pts = {"hpl_top_mount": np.array([0., 0, 1]), "hpl_spring_upr_seat": np.array([0., 0, 2])}
    out = rename_points(pts, "adams", "left")
    assert out["strut_top"][2] == 1 and out["spring_upper"][2] == 2


def test_csv_reader_rejects_bad_rows(tmp_path):
    from suspopt.errors import InputError
    f = tmp_path / "bad.csv"
    f.write_text("name,x,y,z\nlca_front,1,2\n")
    with pytest.raises(InputError, match="4 columns"):
        read_points_csv(f)
    f.write_text("name,x,y,z\nlca_front,1,two,3\n")
    with pytest.raises(InputError, match="lca_front"):
        read_points_csv(f)


def test_shipped_rear_table_is_the_printed_one_shifted_by_the_wheelbase():
    """Table 10 as printed does not load (tests/data); the shipped rear corner is it with
    +2350 mm in x on every point but the wheel centre (seed 001 digest, section 0.1)."""
    import tomllib

    printed = tomllib.loads((DATA / "minicar_rear_as_printed.toml").read_text())["hardpoints"]
    shipped = tomllib.loads((HP / "minicar_rear.toml").read_text())["hardpoints"]
    assert set(printed) == set(shipped)
    for name, (x, y, z) in printed.items():
        dx = 0.0 if name == "wheel_center" else 2350.0
        assert shipped[name] == [x + dx, y, z], name


@pytest.mark.parametrize("path", all_hardpoint_files(), ids=lambda p: p.name)
@pytest.mark.parametrize("side", ["left", "right"])
def test_adams_csv_export_imports_back(path, side, tmp_path):
    hp = load_hardpoints(path)
    hp = hp if side == hp.suspension.side else hp.mirrored()
    write_points_csv(hp, tmp_path / "pts.csv", names="adams", frame="adams")
    prefix = "hpl_" if side == "left" else "hpr_"
    assert all(line.startswith(prefix) for line in
               (tmp_path / "pts.csv").read_text().splitlines()[1:])
    toml = tmp_path / "via_csv.toml"
    toml.write_text(f'[suspension]\nname = "x"\ntype = "{hp.type}"\nframe = "adams"\n'
                    f'side = "{side}"\n[wheel]\nloaded_radius_mm = '
                    f'{hp.wheel.loaded_radius_mm}\n[import]\ncsv = "pts.csv"\nnames = "adams"\n')
    back = load_hardpoints(toml)
    assert set(back.points) == set(hp.points)
    for k in hp.points:
        np.testing.assert_allclose(back[k], hp[k], atol=1e-6, err_msg=k)
