"""The kinematics command's outputs follow the DESIGN.md contract."""

import json
import math

import numpy as np
import pandas as pd

from conftest import HP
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
