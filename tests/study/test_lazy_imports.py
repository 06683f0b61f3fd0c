"""A study that needs neither the convex rate layer, the spectral comfort model, the
report nor a cluster loads none of their libraries (issue 22: cvxpy, scipy.signal,
scipy.optimize, .interpolate and .linalg, matplotlib, ReportLab and Dask
cost seconds to import, paid only when used)."""

import json
import os
import subprocess
import sys

from conftest import ROOT

HEAVY = ("cvxpy", "scipy.signal", "scipy.optimize", "scipy.interpolate", "scipy.linalg",
         "matplotlib", "reportlab", "dask", "distributed")


def _loaded_after(code: str, env=None) -> list[str]:
    probe = (f"import sys\n{code}\n"
             f"import json; print(json.dumps([m for m in {HEAVY!r} if m in sys.modules]))")
    out = subprocess.run([sys.executable, "-c", probe], cwd=ROOT, capture_output=True,
                         text=True, check=True,
                         env=None if env is None else {**os.environ, **env}).stdout
    return json.loads(out.splitlines()[-1])


def test_a_kinematics_study_solves_and_verifies_without_them():
    assert _loaded_after(
        "from suspopt.study.loader import load_study\n"
        "from suspopt.study.runner import evaluate\n"
        "assert evaluate(load_study('studies/minicar_front_kinematics.toml')).ok") == []


def test_the_rate_layer_loads_cvxpy_when_it_solves():
    """The probe can see an import: a rates study through the convex layer loads cvxpy."""
    assert "cvxpy" in _loaded_after(
        "from suspopt.study.loader import load_study\n"
        "from suspopt.study.runner import evaluate\n"
        "evaluate(load_study('studies/minicar_rates.toml'))")



def test_a_run_whose_workers_draw_the_figures_never_loads_matplotlib(tmp_path):
    """With figure workers, the run's own process lays the report out (ReportLab) and
    never draws: matplotlib is imported in the workers only."""
    loaded = _loaded_after(
        "from suspopt.cli.main import main\n"
        f"assert main(['run', 'studies/minicar_front_kinematics.toml', '--out', "
        f"{str(tmp_path / 'out')!r}, '--quiet']) == 0\n", env={"SUSPOPT_REPORT_WORKERS": "2"})
    assert "matplotlib" not in loaded and "reportlab" in loaded
    assert (tmp_path / "out" / "report.pdf").stat().st_size > 10_000
