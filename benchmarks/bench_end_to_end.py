"""A study from the command line to the written report (issue 22): ``suspopt run`` in a
fresh interpreter (its imports counted, as a user waits for them), with a warm compile
cache, and ``suspopt report`` on the folder it wrote.

Compared in the same run with
- the study's own IPOPT time (results.json ``solver.time_s``): the ratio is what the
  rest of the run costs per second of optimisation;
- the same command with the report's figures drawn in its own process, one after the
  other (``SUSPOPT_REPORT_WORKERS=1``: no workers set up during the solve, nothing drawn
  while the K&C tables are written).

Floor (issue 22) for the README's main study: <= 6 s and <= 8x its IPOPT time, HTML
and PDF included (goal 3 s).
Run: python benchmarks/bench_end_to_end.py [STUDY.toml ...]
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MAIN = ROOT / "studies" / "minicar_front_kinematics.toml"
REPEAT = 3


def _suspopt(args, env) -> float:
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "suspopt.cli", *args, "--quiet"], cwd=ROOT,
                   env=env, check=True)
    return time.perf_counter() - t0


def _best(args, env, out=None) -> tuple[float, float | None]:
    """(the shortest wall time of REPEAT runs, that run's IPOPT time when ``out`` is
    its result folder)."""
    runs = []
    for _ in range(REPEAT):
        wall = _suspopt(args, env)
        ipopt = json.loads((out / "results.json").read_text())["solver"]["time_s"] \
            if out is not None else None
        runs.append((wall, ipopt))
    return min(runs)


def study(path: Path, tmp: Path) -> None:
    out = tmp / path.stem
    env = dict(os.environ)
    env.pop("SUSPOPT_REPORT_WORKERS", None)
    run = ["run", str(path), "--out", str(out)]
    _suspopt(run, env)                             # fills the compile cache
    t_run, ipopt = _best(run, env, out)
    t_report, _ = _best(["report", str(out)], env)
    t_serial, ipopt_serial = _best(run, dict(env, SUSPOPT_REPORT_WORKERS="1"), out)
    print(f"{path.name}: IPOPT {ipopt:.2f} s in the timed run ({ipopt_serial:.2f} s "
          f"without workers starting beside it)")
    print(f"  suspopt run (fresh process, HTML + PDF): best of {REPEAT} {t_run:.2f} s = "
          f"{t_run / ipopt:.1f}x IPOPT")
    print(f"  baseline, figures drawn in-process one by one: {t_serial:.2f} s; "
          f"ratio baseline / suspopt {t_serial / t_run:.2f}x")
    print(f"  suspopt report (HTML + PDF): {t_report:.2f} s = {t_report / ipopt:.1f}x IPOPT")
    if path == MAIN:
        ok = t_run <= 6.0 and t_run <= 8 * ipopt
        print(f"  floor (<= 6 s and <= 8x IPOPT = {8 * ipopt:.2f} s): "
              f"{'met' if ok else 'NOT met'}")


def main(argv) -> None:
    paths = [Path(a).resolve() for a in argv] or [MAIN]
    with tempfile.TemporaryDirectory() as tmp:
        for p in paths:
            study(p, Path(tmp))


if __name__ == "__main__":
    main(sys.argv[1:])
