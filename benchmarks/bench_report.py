"""Report generation for the full-vehicle study: `suspopt report` (figures drawn once
by forked workers, saved as SVG for the HTML and as PDF for the PDF in one pass, laid
out by ReportLab, placed by pypdf) against a baseline in the same run: the same figures through matplotlib's
usual pyplot path (``plt.figure``, constrained layout, one PNG at 150 dpi per figure,
the way a script writes a plot sheet), which is what a hand-written report does.

Floor (issue 12): <= 10 s for the full-vehicle report (HTML and PDF).
Run: python benchmarks/bench_report.py   (solves the study once first, not timed)
"""

from __future__ import annotations

import io
import os
import tempfile
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from suspopt.cli.main import main  # noqa: E402
from suspopt.report.contents import build, load  # noqa: E402
from suspopt.report.document import Figure  # noqa: E402
from suspopt.report import render  # noqa: E402
from suspopt.report.render import _DRAWN, render_folder, report_workers  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def baseline(folder) -> float:
    """Every figure redrawn on a pyplot figure with constrained layout, saved as PNG."""
    results, data = load(folder)
    doc = build(results, data, folder)
    t0 = time.perf_counter()
    for s in doc.sections:
        for b in s.blocks:
            if isinstance(b, Figure) and b.draw:
                fig = b.draw()
                if fig is None:
                    continue
                pf = plt.figure(figsize=fig.get_size_inches(), layout="constrained")
                for ax in fig.axes:                 # the same content, pyplot's way
                    nax = pf.add_subplot(*ax.get_subplotspec().get_geometry()[:2],
                                         ax.get_subplotspec().num1 + 1)
                    for line in ax.get_lines():
                        nax.plot(*line.get_data(), color=line.get_color(),
                                 ls=line.get_linestyle())
                    nax.set_xlabel(ax.get_xlabel())
                    nax.set_ylabel(ax.get_ylabel())
                pf.savefig(io.BytesIO(), format="png", dpi=150)
                plt.close(pf)
    return time.perf_counter() - t0


def main_():
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "out"
        main(["run", str(ROOT / "studies" / "full_vehicle.toml"), "--out", str(out),
              "--quiet"])
        times = []
        for _ in range(3):
            t0 = time.perf_counter()
            files = render_folder(out)
            times.append(time.perf_counter() - t0)
        t_base = baseline(out)
        best = min(times)
        print(f"full_vehicle report: HTML {len(files['report.html']) / 1e3:.0f} kB, PDF "
              f"{len(files['report.pdf']) / 1e3:.0f} kB")
        print(f"suspopt report (HTML + PDF, vector): best of 3 {best:.2f} s "
              f"(runs {', '.join(f'{t:.2f}' for t in times)})")
        print(f"baseline (pyplot, constrained layout, PNG only): {t_base:.2f} s; "
              f"ratio baseline / suspopt {t_base / best:.2f}x")
        import json
        ipopt = json.loads((out / "results.json").read_text())["solver"]["time_s"]
        print(f"the study's IPOPT time {ipopt:.2f} s: the report is {best / ipopt:.1f}x it")
        # every figure drawn anew: in this process, then in forked workers
        fresh = {}
        for workers in ("1", str(report_workers())):
            os.environ["SUSPOPT_REPORT_WORKERS"] = workers
            render.stop_workers()             # started anew with this count
            _DRAWN.clear()
            t0 = time.perf_counter()
            render_folder(out)
            fresh[workers] = time.perf_counter() - t0
        one, many = fresh["1"], fresh[str(report_workers())]
        print(f"figures drawn anew: 1 process {one:.2f} s, {report_workers()} worker "
              f"processes {many:.2f} s; ratio {one / many:.2f}x")


if __name__ == "__main__":
    main_()
