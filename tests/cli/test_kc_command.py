"""``suspopt kc``: a hardpoint file's or a study's K&C tables, the files named as DESIGN
says, bad input refused with nothing written; ``suspopt run`` writes the same tables of
the optimised corners."""

import shutil

import numpy as np
import pandas as pd
import pytest

from conftest import HP, ROOT, refused
from suspopt.cli.main import main

STUDY = ROOT / "studies" / "minicar_front_kinematics.toml"


def sheet(csv, test):
    """One test of a long-form CSV as a wide table (input first)."""
    d = pd.read_csv(csv)
    d = d[d["test"] == test]
    wide = d.pivot(index="input_value", columns="output", values="value")
    return wide[list(dict.fromkeys(d["output"]))].reset_index().rename(
        columns={"input_value": d["input"].iloc[0]})


def test_hardpoint_file_gives_kc_csv_and_xlsx(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    shutil.copy(HP / "minicar_front.toml", tmp_path / "corner.toml")
    assert main(["kc", "corner.toml", "--travel", "-20:20:10"]) == 0
    out = tmp_path / "reports" / "corner_kc"              # the default folder
    assert sorted(p.name for p in out.iterdir()) == ["kc.csv", "kc.xlsx"]
    assert "written:" in capsys.readouterr().out
    book = pd.read_excel(out / "kc.xlsx", sheet_name=None)
    assert list(book) == ["travel", "roll", "rack", "lateral", "braking", "traction",
                          "aligning"]
    assert book["travel"]["travel_mm [mm]"].tolist() == [-20, -10, 0, 10, 20]
    assert book["lateral"].columns[0] == "lateral_force_kN [kN]"


def test_study_gives_each_axles_corner_as_the_study_has_it(tmp_path, capsys):
    """The study's corner (its values and vehicle data) and not the bare file: the travel
    sheet is `suspopt kinematics --study`'s table (a consistency check, the same
    solver)."""
    out = tmp_path / "kc"
    assert main(["kc", str(STUDY), "--out", str(out), "--travel", "-30:30:10",
                 "--quiet"]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["front_kc.csv", "front_kc.xlsx"]
    ref = tmp_path / "k.csv"
    assert main(["kinematics", "--study", str(STUDY), "--travel", "-30:30:10", "--csv",
                 str(ref), "--quiet"]) == 0
    ref = pd.read_csv(ref)
    got = sheet(out / "front_kc.csv", "travel")
    # anti-dive needs the study's vehicle data: defined here, undefined for the bare file
    assert np.isfinite(got["anti_dive_pct"]).all()
    for c in got.columns:
        if not c.startswith("kc."):
            np.testing.assert_allclose(got[c], ref[c], rtol=1e-12, atol=1e-12, err_msg=c)
    assert capsys.readouterr().out == ""


def test_study_axle_option_selects_one(tmp_path):
    study = ROOT / "studies" / "full_vehicle.toml"
    out = tmp_path / "kc"
    assert main(["kc", str(study), "--axle", "rear", "--out", str(out), "--travel", "0",
                 "--quiet"]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["rear_kc.csv", "rear_kc.xlsx"]


@pytest.mark.parametrize("argv, named, pattern", [
    (["missing.toml"], "missing.toml", "file not found"),
    ([STUDY, "--axle", "rear"], STUDY, r"axle: the study has no rear axle"),
    ([HP / "minicar_front.toml", "--axle", "front"], "minicar_front.toml",
     "selects an axle of a study"),
    ([HP / "minicar_front.toml", "--travel", "5:1:1"], "--travel", "B must not be below A"),
    ([HP / "minicar_front.toml", "--travel", "0:400:50"], "minicar_front.toml",
     r"--travel: wheel travel \+\d+\.\d+ mm, out of reach"),
    ([HP / "generic_twist_beam_rear.toml", "--rack", "-10:10:10"], "twist_beam",
     "not steered"),
    ([HP / "minicar_rear.toml", "--rack", "-10:10:10"], "minicar_rear.toml",
     "rear corner"),
    ([HP / "minicar_front.toml", "--out", ""], "--out", "empty folder name"),
])
def test_bad_input_is_refused_and_nothing_written(tmp_path, capsys, monkeypatch, argv,
                                                  named, pattern):
    monkeypatch.chdir(tmp_path)
    refused(capsys, tmp_path, ["kc", *argv] + ([] if "--out" in argv else
                                               ["--out", tmp_path / "out"]),
            pattern, named=str(named))


def test_an_output_that_is_an_input_is_refused(tmp_path, capsys):
    f = tmp_path / "kc.csv"                          # a hardpoint file named like the output
    f.write_text((HP / "minicar_front.toml").read_text())
    refused(capsys, tmp_path, ["kc", f, "--out", tmp_path], "is an input of this run",
            named="kc.csv")


@pytest.mark.parametrize("name, axles", [("full_vehicle.toml", ("front", "rear")),
                                         ("minicar_front_kinematics.toml", ("front",))])
def test_run_writes_the_optimised_corners_tables(example_run, name, axles):
    """Beside the optimised files, of the optimised corners: the travel sheet at design
    is the verification's value on the written file (the minicar's roll centre moved
    from 99 to 75 mm)."""
    code, doc, out = example_run(name)
    assert sorted(p.name for p in out.glob("*_kc.*")) == sorted(
        f"{a}_kc.{ext}" for a in axles for ext in ("csv", "xlsx"))
    for axle in axles:
        assert (out / f"{axle}_kc.csv").is_file() and (out / f"{axle}_kc.xlsx").is_file()
        travel = sheet(out / f"{axle}_kc.csv", "travel").set_index("travel_mm")
        np.testing.assert_allclose(travel.index, np.arange(-80.0, 81.0, 2.0))
        # the optimised design's (the verification's values on the written file)
        for q in ("camber_deg", "toe_deg", "rc_height_mm"):
            v = doc["quantities"].get(f"{axle}.{q}")
            if v is not None:
                assert travel.loc[0.0, q] == pytest.approx(v, rel=1e-9, abs=1e-9), q
        book = pd.read_excel(out / f"{axle}_kc.xlsx", sheet_name=None)
        assert {"travel", "roll", *("lateral", "braking")} <= set(book)


def test_a_run_whose_corner_gives_no_tables_says_so_and_drops_the_old_ones(tmp_path,
                                                                          monkeypatch):
    """A failed design that does not close over the tables' travel: the run's other
    files are written, the tables are not (a warning says why), and an earlier run's
    tables in the folder do not stay beside the new design."""
    import json

    from suspopt.errors import KinematicsError
    from suspopt.study import result_folder
    from suspopt.study.loader import load_study
    from suspopt.study.runner import evaluate

    f = tmp_path / "tiny.toml"
    f.write_text('[study]\nname = "tiny"\nmode = "analyse"\n[axle.front]\nhardpoints = '
                 f'"{HP / "minicar_front.toml"}"\n[[targets]]\nquantity = '
                 '"front.kpi_deg"\nmax = 25.0\n')
    study, out = load_study(f), tmp_path / "out"
    result = evaluate(study)
    result_folder.ResultFolder(study, out, reports=False).record(result)
    assert {"front_kc.csv", "front_kc.xlsx"} <= {p.name for p in out.iterdir()}

    def unreachable(hp, **kw):
        raise KinematicsError("wheel travel +80.00 mm, out of reach", file=hp.file)
    monkeypatch.setattr(result_folder, "kc_tables", unreachable)
    result = evaluate(study)
    result_folder.ResultFolder(study, out, reports=False).record(result)
    names = {p.name for p in out.iterdir()}
    assert "results.json" in names and not {"front_kc.csv", "front_kc.xlsx"} & names
    warnings = json.loads((out / "results.json").read_text())["warnings"]
    assert "front: K&C tables not written: wheel travel +80.00 mm, out of reach" in warnings


def test_a_studys_bushings_reach_its_corners_tables(tmp_path):
    """The study's [axle.front.bushings.*] over a corner file without bushings: the
    tables are those of the corner file with the same bushings written in it."""
    rates = "radial_N_per_mm = 1500.0\naxial_N_per_mm = 500.0\nconical_N_m_per_deg = 3.0\n"
    corner = (HP / "minicar_front.toml").read_text()
    study = tmp_path / "s.toml"
    study.write_text(f'[study]\nname = "bushed"\nmode = "analyse"\n[axle.front]\n'
                     f'hardpoints = "{HP / "minicar_front.toml"}"\n'
                     f"[axle.front.bushings.lca_front]\n{rates}"
                     '[[targets]]\nquantity = "front.kc.lateral_toe_deg_per_kN"\nmax = 1.0\n')
    bushed = tmp_path / "bushed.toml"
    bushed.write_text(corner + f"\n[bushings.lca_front]\n{rates}")
    for f, out in ((study, "s"), (bushed, "h")):
        assert main(["kc", str(f), "--out", str(tmp_path / out), "--travel", "-10:10:10",
                     "--quiet"]) == 0
    got = pd.read_csv(tmp_path / "s" / "front_kc.csv")
    ref = pd.read_csv(tmp_path / "h" / "kc.csv")
    pd.testing.assert_frame_equal(got, ref)
    kc = got[got["output"].str.startswith("kc.") | (got["test"] == "lateral")]
    assert (kc["value"].abs() > 0).sum() > len(kc) / 2      # the bushing gives
