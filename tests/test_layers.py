"""The import direction holds (import-linter layers contracts in pyproject) and no module
imports in a circle, lazy imports inside functions included."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
LINT = Path(sys.executable).with_name("lint-imports")


def lint(root: Path):
    env = dict(os.environ, PYTHONPATH=str(root))
    return subprocess.run([str(LINT), "--config", str(ROOT / "pyproject.toml")], cwd=root,
                          capture_output=True, text=True, env=env)


def test_data_flows_one_way():
    out = lint(ROOT)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "2 kept, 0 broken" in out.stdout


def test_an_upward_import_breaks_the_contract(tmp_path):
    shutil.copytree(ROOT / "suspopt", tmp_path / "suspopt",
                    ignore=shutil.ignore_patterns("__pycache__"))
    frames = tmp_path / "suspopt" / "geometry" / "frames.py"
    frames.write_text(frames.read_text() + "\nfrom ..optimise import quantities  # noqa\n")
    out = lint(tmp_path)
    assert out.returncode != 0
    assert "suspopt.geometry.frames -> suspopt.optimise.quantities" in out.stdout
