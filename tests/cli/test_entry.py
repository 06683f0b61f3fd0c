"""The ``suspopt`` command as a process: after ``report`` (and ``run``) it ends without
the interpreter's teardown, with its exit code, its output flushed and every file
written; other commands exit normally."""

import shutil
import subprocess
import sys

from conftest import ROOT


def _suspopt(*args):
    return subprocess.run([sys.executable, "-m", "suspopt.cli", *args], cwd=ROOT,
                          capture_output=True, text=True)


def test_report_ends_at_once_with_its_files_and_output(example_run, tmp_path):
    _, _, out = example_run("minicar_front_kinematics.toml")
    folder = tmp_path / "r"
    shutil.copytree(out, folder)
    for name in ("report.html", "report.pdf", "report_curves.csv"):
        (folder / name).unlink()
    p = _suspopt("report", str(folder))
    assert p.returncode == 0, p.stderr
    assert p.stdout.startswith("written: ") and p.stdout.rstrip().endswith("report_curves.csv")
    assert (folder / "report.pdf").read_bytes().rstrip().endswith(b"%%EOF")
    assert (folder / "report.html").read_text().rstrip().endswith("</html>")


def test_a_refused_input_keeps_its_exit_code_and_line(tmp_path):
    p = _suspopt("report", str(tmp_path / "nothing"))
    assert p.returncode == 2 and p.stderr.count("\n") == 1 and "suspopt: error:" in p.stderr
    p = _suspopt("check", str(tmp_path / "missing.toml"))
    assert p.returncode == 2 and p.stderr.count("\n") == 1
