"""The kinematics command: its outputs follow the DESIGN.md contract, and it refuses what
it cannot reach (travel, rack, roll) and outputs it cannot write, leaving earlier results
alone. Ranges at their edges: test_ranges_and_warnings.py."""

import json
import math
import re

import numpy as np
import pandas as pd

from conftest import HP, run_kinematics
from suspopt.cli.main import main
from suspopt.kinematics.metrics import METRICS


def test_csv_json_and_plot(tmp_path, capsys):
    csv, js, png = tmp_path / "k.csv", tmp_path / "k.json", tmp_path / "k.png"
    code = main(["kinematics", str(HP / "minicar_front.toml"), "--travel", "-50:60:10",
                 "--rack", "-20:20:20", "--csv", str(csv), "--json", str(js), "--plot", str(png)])
    out = capsys.readouterr().out
    assert code == 0
    assert "design position" in out and "kpi_deg" in out and "camber" in out
    df = pd.read_csv(csv)
    assert list(df.columns[:3]) == ["travel_mm", "rack_mm", "roll_deg"]
    assert set(METRICS) <= set(df.columns)
    assert len(df) == 12 * 3
    np.testing.assert_allclose(sorted(df["travel_mm"].unique()), np.arange(-50, 61, 10))
    doc = json.loads(js.read_text())
    m = doc["metrics"]
    # KPI of the seed 001 table by hand: atan(60.2 / 261.6)
    assert math.isclose(m["kpi_deg"], math.degrees(math.atan2(60.2, 261.6)), abs_tol=1e-9)
    assert m["anti_squat_pct"] is None and "anti_squat_pct" in doc["undefined"]
    assert doc["units"]["camber_gain_deg_per_mm"] == "deg/mm"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 20_000


def test_negative_ranges_need_no_equals_sign(tmp_path, capsys):
    csv = tmp_path / "k.csv"
    assert main(["kinematics", str(HP / "sedan_macpherson_front.toml"), "--travel", "-30:-10:10",
                 "--roll", "-1.5", "--csv", str(csv), "--quiet"]) == 0
    df = pd.read_csv(csv)
    assert df["travel_mm"].tolist() == [-30, -20, -10] and (df["roll_deg"] == -1.5).all()
    assert capsys.readouterr().out == ""


def test_run_documents_force(capsys):
    import pytest
    with pytest.raises(SystemExit) as exit_:
        main(["run", "--help"])
    assert exit_.value.code == 0
    text = " ".join(capsys.readouterr().out.split())
    assert "--force replace an output folder that holds another study's results" in text


# -- refusals of the command itself: reach, outputs ---------------------------------
def test_failed_run_leaves_earlier_results_alone(capsys, tmp_path):
    old = tmp_path / "out.csv"
    old.write_text("earlier results\n")
    code = main(["kinematics", str(HP / "minicar_front.toml"), "--travel", "0:400:50",
                 "--csv", str(old), "--quiet"])
    assert code == 2 and old.read_text() == "earlier results\n"
    assert [p.name for p in tmp_path.iterdir()] == ["out.csv"]


def test_unreachable_roll_names_travel_and_roll(capsys, tmp_path):
    code, err, written = run_kinematics(capsys, tmp_path, HP / "minicar_front.toml",
                                        "--roll", "0:40:10")
    assert code == 2 and written == []
    assert re.search(r"--travel/--roll: travel \+0\.00 mm at roll \+\d+\.00 deg needs wheel "
                     r"travel -\d+\.\d+ mm, out of reach", err), err


def test_unreachable_travel(capsys, tmp_path):
    code, err, written = run_kinematics(capsys, tmp_path, HP / "minicar_front.toml",
                                        "--travel", "0:400:50")
    assert code == 2 and written == []
    assert len(err.strip().splitlines()) == 1
    assert re.search(r"--travel: wheel travel \+\d+\.\d+ mm, out of reach", err)
    assert "minicar_front.toml" in err


def test_unreachable_rack(capsys, tmp_path):
    code, err, written = run_kinematics(capsys, tmp_path, HP / "minicar_front.toml",
                                        "--rack", "0:200:20")
    assert code == 2 and written == []
    assert re.search(r"--rack: rack travel \+\d+\.\d+ mm, out of reach", err)


def test_output_folder_must_exist(capsys, tmp_path):
    code = main(["kinematics", str(HP / "minicar_front.toml"), "--csv",
                 str(tmp_path / "no" / "such" / "dir.csv"), "--quiet"])
    err = capsys.readouterr().err
    assert code == 2 and "--csv: output folder" in err


def test_good_file_writes_everything(capsys, tmp_path):
    code, err, written = run_kinematics(capsys, tmp_path, HP / "minicar_front.toml",
                                        "--travel=-50:60:10")
    assert code == 0 and err == ""
    assert sorted(written) == ["out.csv", "out.json", "out.png"]


def test_rack_sweep_of_a_type_without_steering_is_refused(capsys, tmp_path):
    out = tmp_path / "o.csv"
    f = HP / "generic_twist_beam_rear.toml"
    code = main(["kinematics", str(f), "--rack", "-10:10:5", "--csv", str(out), "--quiet"])
    err = capsys.readouterr().err
    assert code == 2 and not out.exists()
    (line,) = err.strip().splitlines()
    assert re.search(r"generic_twist_beam_rear\.toml: --rack: a twist_beam is not steered", line)
    # the five-link's toe link is its tie rod: a rack sweep is a rear-steer actuator
    assert main(["kinematics", str(HP / "generic_multilink_rear.toml"), "--rack", "-5:5:5",
                 "--csv", str(out), "--quiet"]) == 0
