"""``suspopt kinematics --study``: a study's corner with the study's vehicle data (the
study's values win over a corner file's own [vehicle] table)."""

import csv

import pytest

from conftest import ROOT, bare_corner_text, refused
from suspopt.cli.main import main

STUDY = ROOT / "studies" / "minicar_front_kinematics.toml"


def test_the_study_gives_the_steering_and_anti_features_their_vehicle_data(tmp_path, capsys):
    out = tmp_path / "k.csv"
    assert main(["kinematics", "--study", str(STUDY), "--rack", "48", "--travel", "0",
                 "--csv", str(out), "--quiet"]) == 0, capsys.readouterr().err
    (row,) = list(csv.DictReader(out.open()))
    # seed 001: the minicar front at its 48 mm of rack gives about 90 % Ackermann (the
    # ideal inner angle for the actual outer one); its c-factor is the study's
    assert float(row["ackermann_ideal_inner_pct"]) == pytest.approx(90.0, abs=0.5)
    assert row["anti_dive_pct"] not in ("", "nan")
    bare = tmp_path / "bare.toml"
    bare.write_text(bare_corner_text("minicar_front.toml"))
    alone = tmp_path / "alone.csv"
    assert main(["kinematics", str(bare), "--rack", "48", "--travel", "0", "--csv",
                 str(alone), "--quiet"]) == 0
    (row,) = list(csv.DictReader(alone.open()))
    assert row["anti_dive_pct"] in ("", "nan")     # a corner without vehicle data: undefined


@pytest.mark.parametrize("argv,pattern", [
    ([], "hardpoints: give a hardpoint file or --study STUDY$"),
    ([str(ROOT / "hardpoints" / "minicar_front.toml"), "--study", str(STUDY)],
     "hardpoints: give a hardpoint file or --study STUDY, not both$"),
    (["--study", str(STUDY), "--axle", "rear"],
     "minicar_front_kinematics.toml: axle: the study has no rear axle \\(it has front\\)$"),
])
def test_kinematics_study_refusals_are_one_line(argv, pattern, tmp_path, capsys):
    refused(capsys, tmp_path, ["kinematics", *argv, "--csv", str(tmp_path / "k.csv"),
                               "--quiet"], pattern, named=("hardpoints", "axle"))
