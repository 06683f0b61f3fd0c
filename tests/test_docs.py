"""The generated references are up to date with the code (`suspopt docs --check`)."""

import shutil

from conftest import ROOT
from suspopt.cli import main
from suspopt.optimise.quantities import registry
from suspopt.study.schema import StudyFile

REF = ROOT / "docs" / "reference"


def test_checked_in_references_are_current(capsys):
    code = main(["docs", "--check", "--out", str(REF)])
    assert code == 0, capsys.readouterr().err + "\nrun `suspopt docs` and commit docs/"


def test_a_stale_page_is_caught(capsys, tmp_path):
    shutil.copytree(REF, tmp_path / "ref")
    page = tmp_path / "ref" / "quantities.md"
    page.write_text(page.read_text().replace("| `roll_gradient_deg_per_g` |", "| `roll` |"))
    assert main(["docs", "--check", "--out", str(tmp_path / "ref")]) == 1
    assert "quantities.md is out of date" in capsys.readouterr().err
    assert main(["docs", "--out", str(tmp_path / "ref")]) == 0
    assert main(["docs", "--check", "--out", str(tmp_path / "ref")]) == 0


def test_every_table_and_quantity_is_documented():
    study = (REF / "study-file.md").read_text()
    for name in StudyFile.model_fields:
        assert f"[{name}" in study or f"[[{name}" in study, name
    quantities = (REF / "quantities.md").read_text()
    for pattern in registry():
        shown = pattern.replace("{axle}", "<axle>").replace("{case}", "<case>")
        assert f"| `{shown}` |" in quantities, pattern
