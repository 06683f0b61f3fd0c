"""The study commands: ``suspopt run``, ``suspopt check``, ``suspopt schema``."""

from __future__ import annotations

import json
import math
import sys
from functools import partial
from pathlib import Path

from ..console import console, literal
from .live import live


def _load(path):
    from ..study.loader import load_study

    study = load_study(path)
    for note in study.notes:
        print(f"suspopt: note: {note}", file=sys.stderr)
    return study


def cmd_check(args) -> int:
    study = _load(args.study)
    problem = study.problem()
    if study.spec.sweep is not None:           # its paths, columns and points too
        from ..study.sweep.points import make_plan
        make_plan(study)
    if args.inputs:
        for i in study.inputs:
            print(f"{i.path}\t{_g(i.value)}\t{i.unit}\t{i.description}")
        return 0
    if args.quantities:
        from ..optimise.quantities import names, resolve
        given = {i.path: i.value for i in study.inputs}
        for name in names(tuple(problem.axles), given, problem.states):
            q = resolve(name, tuple(problem.axles), problem.states).quantity
            print(f"{name}\t{q.unit}\t{q.description}")
        return 0
    if not args.quiet:
        print(f"{study.file}: ok: {study.spec.study.mode}, {len(problem.variables)} "
              f"variable(s), {len(problem.targets)} target(s)"
              + (f" and {len(problem.checks)} simulation check(s)" if problem.checks else "")
              + ", axles "
              f"{', '.join(problem.axles) or 'none'}, load state(s) "
              f"{', '.join(problem.states)}"
              + (f", {len(study.choices)} alternatives ([[choose]])" if study.choices else ""))
    return 0


def _moves_title(variables) -> str:
    """The moves table's title: what its rows are (the hardpoints' frame only when it
    has hardpoints)."""
    hardpoints = any(".hardpoints." in v.name for v in variables)
    others = any(".hardpoints." not in v.name for v in variables)
    frame = "hardpoints in ISO 8855 mm: x forward, y left, z up"
    if hardpoints and others:
        return f"moves ({frame}; the rest in their units)"
    return f"moves ({frame})" if hardpoints else "moves (in their units)"


def cmd_run(args) -> int:
    from ..report.render import draw_ahead, render, start_workers
    from ..study.result_folder import ResultFolder
    from ..study.runner import evaluate

    from ..errors import InputError

    if args.out is not None and not args.out.strip():
        raise InputError("empty folder name (leave --out out for reports/<study name>)",
                         key="out")
    study = _load(args.study)
    out = Path(args.out) if args.out is not None else Path("reports") / study.name
    con = None if args.quiet else console()
    with live(con) as line:
        folder = ResultFolder(study, out, force=args.force,          # checked first
                              render=partial(render, progress=line.step),
                              draw_ahead=draw_ahead)
        start_workers()                # the figure workers set up while this one solves
        line.phase(f"solving {study.name} ...")

        def progress(k, f, viol):
            line.phase(f"solving: IPOPT iteration {k}: objective {f:.6g}, "
                       f"infeasibility {viol:.3g}")
        result = evaluate(study, progress=progress, phase=line.phase)
        line.phase("writing the results")
        folder.record(result, phase=line.phase)
    for line in result.warnings:                   # suspicious, not wrong: exit unchanged
        print(f"suspopt: warning: {line}", file=sys.stderr)
    if con is not None:
        _summary(con, result, out)
    if result.status == "infeasible":
        print(f"suspopt: infeasible: {result.nlp.message}", file=sys.stderr)
    elif result.status != "optimal":
        print(f"suspopt: failed: the solver did not converge ({result.nlp.message})",
              file=sys.stderr)
    else:
        missed = result.soft_targets_missed
        for name in missed:
            print(f"suspopt: compromise: {_missed(result.targets[name])}", file=sys.stderr)
        failed = [t.name for t in result.targets.values() if not t.passed
                  and t.name not in missed]
        if failed:
            print(f"suspopt: failed: verification does not confirm {', '.join(failed)}",
                  file=sys.stderr)
    return 0 if result.ok else 1


def _missed(t) -> str:
    """One line: a soft target the converged design does not meet, and what holds it."""
    from ..optimise.targets import target_kind

    what = target_kind(t.kind).shortfall_text(t.verified, t.unit, t.goal, t.tolerance, _g)
    limits = ", ".join(f"{x.name} ({x.bound}{' bound' * (x.kind == 'variable bound')})"
                       for x in t.limited_by or [])
    return (f"{t.name} not met ({what}) at the converged solution"
            + (f"; limited by {limits}" if limits else ""))


def cmd_report(args) -> int:
    """Rebuild report.html / report.pdf from a result folder, without solving."""
    from ..atomic import OutputSet
    from ..errors import InputError
    from ..report.render import HTML, PDF, render

    from ..atomic import recover
    from ..documents.report_curves import CURVES, csv_text
    from ..report.contents import load

    folder = Path(args.result_dir)
    if folder.is_dir():
        recover(folder)                    # a run killed while swapping the folder in
    for name in ("results.json", "report_data.json"):
        if not (folder / name).is_file():
            raise InputError(f"no {name} here (a folder written by suspopt run)",
                             file=str(folder), key="RESULT_DIR")
    formats = [f for f, on in ((HTML, args.html), (PDF, args.pdf)) if on] or [HTML, PDF]
    outs = OutputSet(inputs=[folder / "results.json", folder / "report_data.json"])
    # the two report files of the same results: renamed one by one (the folder is not
    # swapped: `suspopt report .` is fine, and the results do not change)
    targets = {f: outs.add(folder / f, key="RESULT_DIR") for f in formats}
    curves = outs.add(folder / CURVES, key="RESULT_DIR")
    results, data = load(folder)           # typed: one line when tampered with

    def refuse(reason):                    # a plot the report cannot embed
        raise InputError(reason, key="RESULT_DIR")
    try:
        with live(None if args.quiet else console()) as line:
            blobs = render(results, data, folder, formats, warn=refuse,
                           progress=line.step)
    except (ValueError, KeyError, TypeError, IndexError, AttributeError,
            ZeroDivisionError, RecursionError) as err:
        if isinstance(err, InputError):
            raise
        raise InputError(f"not a readable suspopt result ({type(err).__name__}: "
                         f"{str(err).splitlines()[0][:160] if str(err) else ''})",
                         file=str(folder), key="RESULT_DIR") from None
    with outs.transaction() as tx:
        for f, blob in blobs.items():
            tx.write_bytes(targets[f], blob)
        tx.write_text(curves, csv_text(data))
    if not args.quiet:
        print(f"written: {', '.join(str(p) for p in [*(targets[f] for f in blobs), curves])}")
    return 0


def cmd_schema(args) -> int:
    from ..study.schema.study import StudyFile

    doc = StudyFile.model_json_schema()
    doc["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    doc["title"] = "suspopt study file"
    print(json.dumps(doc, indent=2))
    return 0


def _summary(con, result, out: Path) -> None:
    from rich import box
    from rich.table import Table

    from ..optimise.targets import target_kind

    n = result.nlp
    how = "convex rate layer, " if n.message.startswith("convex") else ""
    if result.study.spec.study.mode == "analyse" and n.status == "optimal":
        head = f"analysed — the design as given (not optimised), {n.time_s:.2f} s"
    else:
        head = f"{result.status_text} — {how}{n.iterations} iterations, {n.time_s:.2f} s"
    t = Table(title=f"{literal(result.study.name)}: {head}", box=box.SIMPLE_HEAD)
    for col in ("target", "goal", "predicted", "verified", "unit", "pass", "agrees"):
        t.add_column(col, justify="left" if col in ("target", "unit") else "right")
    for r in result.targets.values():
        over = f" over {r.over_travel_mm[0]:g}..{r.over_travel_mm[1]:g} mm" \
            if r.over_travel_mm else ""
        agrees = {True: "yes", False: "[bold red]NO[/]",
                  None: r.verification or "not independently verified"}[r.agrees]
        t.add_row(literal(r.name + over), target_kind(r.kind).goal_text(r.goal, r.tolerance),
                  _g(r.predicted), _g(r.verified),
                  literal(r.unit), "yes" if r.passed else "[bold red]NO[/]", agrees)
    con.print(t)
    if result.variables:
        v = Table(title=_moves_title(result.variables), box=box.SIMPLE_HEAD)
        for col in ("variable", "baseline", "optimised", "move", "unit", "bounds", "active"):
            v.add_column(col, justify="left" if col in ("variable", "unit") else "right")
        for r in result.variables:
            v.add_row(literal(r.name), _g(r.baseline), _g(r.optimised),
                      f"{r.optimised - r.baseline:+.4g}", literal(r.unit or ""),
                      f"[{_g(r.lower)}, {_g(r.upper)}]", "yes" if r.active else "")
        con.print(v)
    if result.choices:
        c = Table(title=literal("alternatives ([[choose]]): one solve each"),
                  box=box.SIMPLE_HEAD)
        for col in [*result.choices["keys"], "status", "targets met", "objective", "chosen"]:
            c.add_column(literal(col), justify="right")
        for k, o in enumerate(result.choices["options"]):
            met = sum(t["pass"] for t in o["targets"].values())
            c.add_row(*(literal(str(v)) for v in o["values"].values()), o["status"],
                      f"{met}/{len(o['targets'])}", _g(o["objective"]),
                      "yes" if k == result.choices["chosen"] else "")
        con.print(c)
    kc = [f"{a}_kc.csv/.xlsx" for a in result.hardpoint_files if (out / f"{a}_kc.csv").is_file()]
    files = [literal(f) for f in result.hardpoint_files.values()] + kc + [
        "results.json", "report_data.json", "report_curves.csv", "report.html", "report.pdf"]
    con.print(f"written: {literal(out)}/ ({', '.join(files)})")


def _g(v) -> str:
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "—"
    return f"{v:.6g}"


def add_parsers(sub) -> None:
    r = sub.add_parser("run", help="optimise (or analyse) a study, verify, write results",
                       description="Solve a study file with IPOPT, verify the optimum with "
                                   "the continuation solver on the written files, and write "
                                   "the optimised hardpoint files and results.json.")
    r.add_argument("study", help="study TOML file")
    r.add_argument("--out", metavar="DIR", help="output folder (default reports/<study name>); "
                   "replaced as a whole, the files suspopt did not write carried over")
    r.add_argument("--force", action="store_true",
                   help="replace an output folder that holds another study's results "
                        "(refused without it: another name, or another study file)")
    r.add_argument("--quiet", action="store_true", help="print nothing on success")
    r.set_defaults(func=cmd_run)
    c = sub.add_parser("check", help="validate a study and its hardpoint files",
                       description="Validate a study file and its hardpoint files without "
                                   "solving (exit 0: valid, 2: bad input).")
    c.add_argument("study", help="study TOML file")
    c.add_argument("--inputs", action="store_true", help="list every input path")
    c.add_argument("--quantities", action="store_true", help="list every quantity name")
    c.add_argument("--quiet", action="store_true", help="print nothing when valid")
    c.set_defaults(func=cmd_check)
    p = sub.add_parser("report", help="rebuild the HTML/PDF report from a result folder",
                       description="Rebuild report.html and/or report.pdf from the "
                                   "results.json and report_data.json that suspopt run wrote, "
                                   "without solving anything.")
    p.add_argument("result_dir", metavar="RESULT_DIR", help="a folder written by suspopt run")
    p.add_argument("--html", action="store_true", help="write report.html")
    p.add_argument("--pdf", action="store_true", help="write report.pdf (both when neither)")
    p.add_argument("--quiet", action="store_true", help="print nothing on success")
    p.set_defaults(func=cmd_report)
    s = sub.add_parser("schema", help="print the study file's JSON Schema (for editors)")
    s.set_defaults(func=cmd_schema)

