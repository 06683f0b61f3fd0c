"""The generated references are up to date with the code (`suspopt docs --check`)."""

import shutil

from conftest import ROOT
from suspopt.cli.main import main
from suspopt.optimise.quantities import registry
from suspopt.study.schema.study import StudyFile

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


def _commands(page):
    """The `suspopt ...` lines of a page's code blocks."""
    out, inside = [], False
    for line in page.read_text().splitlines():
        if line.startswith("```"):
            inside = not inside
            continue
        if inside and line.startswith("suspopt "):
            out.append(line.split()[1:])
    return out


def test_every_command_the_examples_show_runs(tmp_path, monkeypatch, capsys):
    """Run in a copy of the studies and hardpoints, as a reader would from the root."""
    shutil.copytree(ROOT / "studies", tmp_path / "studies")
    shutil.copytree(ROOT / "hardpoints", tmp_path / "hardpoints")
    monkeypatch.chdir(tmp_path)
    commands = _commands(ROOT / "docs" / "examples.md")
    assert len(commands) >= 7
    for argv in commands:
        assert main(argv + ["--quiet"]) == 0, (argv, capsys.readouterr().err)


def test_no_page_links_outside_the_repository():
    import re

    for page in (ROOT / "docs").rglob("*.md"):
        for target in re.findall(r"\]\(([^)]+)\)", page.read_text()):
            if target.startswith(("http://", "https://")):
                continue
            assert (page.parent / target.split("#")[0]).resolve().is_relative_to(ROOT), \
                (page, target)
            assert (page.parent / target.split("#")[0]).exists(), (page, target)
