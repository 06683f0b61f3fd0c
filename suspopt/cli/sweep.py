"""``suspopt sweep``: a study's ``[sweep]`` (or ``--param``) on local workers or Dask."""

from __future__ import annotations

import math
import sys
from pathlib import Path

from ..console import console, literal
from ..errors import InputError
from .ranges import RANGE_HELP


def cmd_sweep(args) -> int:
    from ..study.sweep.points import make_plan
    from .ranges import parse_param
    from ..study.sweep.run import run_sweep
    from ..study.loader import load_study

    study = load_study(args.study)
    for note in study.notes:
        print(f"suspopt: note: {note}", file=sys.stderr)
    params = [parse_param(p) for p in args.param] if args.param else None
    if args.workers is not None and args.workers < 1:
        raise InputError(f"--workers must be at least 1, got {args.workers}", key="workers")
    if args.batch is not None and args.batch < 1:
        raise InputError(f"--batch must be at least 1, got {args.batch}", key="batch")
    plan = make_plan(study, params=params, mode=args.mode, method=args.method,
                     samples=args.samples, seed=args.seed)
    if args.batch:
        plan.batch = args.batch
    out = Path(args.out) if args.out else Path("reports") / f"{study.name}_sweep"
    con = None if args.quiet else console()
    if con is None:
        outcome = run_sweep(study, plan, out, workers=args.workers, dask=args.dask,
                            resume=args.resume, plots=not args.no_plots)
    else:
        from rich.progress import (BarColumn, MofNCompleteColumn, Progress, TextColumn,
                                   TimeElapsedColumn)

        from ..study.sweep.progress import Pace, eta_text, rate_text

        with Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                      TextColumn("{task.fields[rate]}"), TimeElapsedColumn(),
                      TextColumn("{task.fields[eta]}"), console=con,
                      transient=False) as bar:
            task = bar.add_task(f"{literal(study.name)} ({plan.mode}, {plan.method})",
                                total=plan.n, rate="", eta=eta_text(None))
            pace = Pace()

            def progress(done, total):
                rate, left = pace.update(done, total)
                bar.update(task, completed=done, rate=rate_text(rate), eta=eta_text(left))

            def announce(where):
                bar.console.print(f"sweeping {plan.n} points {literal(where)}")
            outcome = run_sweep(study, plan, out, workers=args.workers, dask=args.dask,
                                resume=args.resume, progress=progress, announce=announce,
                                plots=not args.no_plots)
        _summary(con, outcome, plan)
    for line in outcome.warnings:
        print(f"suspopt: warning: {line}", file=sys.stderr)
    if outcome.failed:
        print(f"suspopt: warning: {outcome.failed} of {outcome.total} points failed "
              "(their status and error are in sweep.csv)", file=sys.stderr)
    return 0


def _summary(con, outcome, plan) -> None:
    from rich import box
    from rich.table import Table

    from ..study.sweep.plots import main_quantities
    df = outcome.frame
    ok = df[df["status"] == "ok"]
    t = Table(title=f"sweep: {outcome.total} points ({outcome.computed} computed now, "
                    f"{outcome.failed} failed), {outcome.seconds:.1f} s {outcome.where}",
              box=box.SIMPLE_HEAD)
    for col in ("column", "min", "mean", "max", "at min: point"):
        t.add_column(col, justify="left" if col == "column" else "right")
    cols = list(plan.paths) + main_quantities(df, plan)
    if plan.mode == "optimise":
        cols += [c for c in df.columns if c.startswith("optimised.")][:6]
    for c in dict.fromkeys(cols):
        v = ok[c].to_numpy(float) if c in ok else []
        fin = [x for x in v if math.isfinite(x)]
        if not fin:
            t.add_row(literal(c), "—", "—", "—", "")
            continue
        k = int(ok[c].idxmin()) if len(fin) else None
        t.add_row(literal(c), f"{min(fin):.6g}", f"{sum(fin) / len(fin):.6g}",
                  f"{max(fin):.6g}", str(int(df.loc[k, "point_id"])) if k is not None else "")
    con.print(t)
    if outcome.failed:
        bad = df[df["status"] != "ok"].head(5)
        for _, r in bad.iterrows():
            con.print(f"  point {int(r['point_id'])}: {literal(r['status'])}: "
                      f"{literal(r['error'])}")
    con.print(f"written: {literal(outcome.folder)}/ (sweep.sqlite, sweep.csv, "
              f"sweep.parquet, {len(outcome.plots)} plots, plots.json)")


def add_parsers(sub) -> None:
    s = sub.add_parser(
        "sweep", help="run a batch sweep of a study (analyse or optimise each point)",
        description="Sweep study inputs (the study's [sweep], or --param) over a grid, a "
                    "Latin hypercube or a list; evaluate every quantity at each point, or "
                    "solve each point. Results go to a SQLite store in the output folder "
                    "as they finish (--resume continues a killed sweep), then sweep.csv, "
                    "sweep.parquet and the plots.")
    s.add_argument("study", help="study TOML file")
    s.add_argument("--out", metavar="DIR",
                   help="output folder (default reports/<study name>_sweep)")
    s.add_argument("--workers", type=int, metavar="N",
                   help="local worker processes (default: the number of cores, at most 8; "
                        "an analysis this process finishes in a few seconds runs here, "
                        "without the workers' start-up)")
    s.add_argument("--dask", metavar="ADDRESS",
                   help="run on an existing Dask cluster (tcp://host:port)")
    s.add_argument("--resume", action="store_true",
                   help="continue the sweep stored in the output folder")
    s.add_argument("--param", action="append", metavar="PATH=A:B:STEP",
                   help=f"sweep PATH={RANGE_HELP}, or PATH=V1,V2,... (repeatable; "
                        "replaces the study's [[sweep.parameters]])")
    s.add_argument("--mode", choices=("analyse", "optimise"))
    s.add_argument("--method", choices=("grid", "lhs", "list"))
    s.add_argument("--samples", type=int, metavar="N", help="lhs: number of points")
    s.add_argument("--seed", type=int, metavar="N", help="lhs: the sampler's seed")
    s.add_argument("--batch", type=int, metavar="N", help="points per task")
    s.add_argument("--no-plots", action="store_true", help="write no plots")
    s.add_argument("--quiet", action="store_true", help="print nothing on success")
    s.set_defaults(func=cmd_sweep)
