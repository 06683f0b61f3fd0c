"""The ``suspopt`` command. Bad input: one line on stderr, exit code 2, nothing written."""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from pathlib import Path

import numpy as np

from .. import __version__
from ..axles import AXLES
from ..errors import InputError, SuspoptError
from .ranges import MAX_POSITIONS, RANGE_HELP, parse_range

# (column, header, format) of the terminal sweep table
TABLE_COLUMNS = (("travel_mm", "travel\nmm", ".1f"), ("rack_mm", "rack\nmm", ".1f"),
                 ("roll_deg", "roll\ndeg", ".2f"), ("camber_deg", "camber\ndeg", ".3f"),
                 ("toe_deg", "toe\ndeg", ".3f"), ("caster_deg", "caster\ndeg", ".2f"),
                 ("kpi_deg", "KPI\ndeg", ".2f"), ("scrub_radius_mm", "scrub\nmm", ".1f"),
                 ("mechanical_trail_mm", "trail\nmm", ".1f"),
                 ("track_change_mm", "Δtrack\nmm", ".2f"), ("rc_height_mm", "RC\nmm", ".1f"),
                 ("spring_mr", "MR\n-", ".4f"), ("road_wheel_angle_deg", "steer\ndeg", ".2f"))


def cmd_kinematics(args) -> int:
    from ..atomic import OutputSet
    from ..errors import KinematicsError
    from ..geometry import load_hardpoints
    from ..kinematics.axle import Axle
    from ..kinematics.plausibility import design_warnings
    from ..kinematics.types import suspension_type
    from ..tables import csv_bytes

    travel = parse_range(args.travel, "travel_mm") if args.travel is not None else None
    rack = parse_range(args.rack, "rack_mm") if args.rack is not None else None
    roll = parse_range(args.roll, "roll_deg") if args.roll is not None else None
    if travel is None and rack is None and roll is None:
        travel = parse_range("-50:50:10", "travel_mm")
    n = np.prod([len(a) for a in (travel, rack, roll) if a is not None])
    if n > MAX_POSITIONS:
        raise InputError(f"the sweep has {n} positions, more than {MAX_POSITIONS}",
                         key="travel_mm/rack_mm/roll_deg")
    if args.plot and Path(args.plot).suffix.lower() not in (".png", ".pdf", ".svg"):
        raise InputError("plot file must end in .png, .pdf or .svg", key="plot")
    if (args.hardpoints is None) == (args.study is None):
        raise InputError("give a hardpoint file or --study STUDY" + (
            ", not both" if args.study else ""), key="hardpoints")
    # every output is checked before the work, and they are committed together after it
    outs = OutputSet(inputs=[args.hardpoints or args.study])
    for path, key in ((args.csv, "csv"), (args.json, "json"), (args.plot, "plot")):
        if path is not None:
            outs.add(path, key=key)

    hp = load_hardpoints(args.hardpoints) if args.study is None else \
        _study_corner(args.study, args.axle)
    for source in hp.sources:                 # an imported CSV is an input too
        outs.add_input(source)
    if rack is not None and np.any(rack != 0) and not suspension_type(hp.type).steered:
        raise InputError(f"a {hp.type} is not steered: it has no rack to sweep",
                         file=hp.file, key="rack_mm")
    try:
        result = Axle(hp).sweep(travel if travel is not None else 0.0,
                                rack if rack is not None else 0.0,
                                roll if roll is not None else 0.0)
    except KinematicsError as err:        # the sweep asked for a position out of reach
        raise InputError(err.reason, file=err.file, key=err.key) from None
    df = result.table
    for line in design_warnings(hp, result.design):     # suspicious, not wrong: exit 0
        print(f"suspopt: warning: {line}", file=sys.stderr)
    with outs.transaction() as tx:
        if args.csv:
            table = df + 0.0                       # no "-0" in the file
            tx.write_bytes(args.csv, csv_bytes(table))     # vectorised: no Python per value
        if args.json:
            tx.write_text(args.json, json.dumps(result.to_json(), indent=2) + "\n")
        if args.plot:
            from ..report.kinematics_plot import plot_sheet
            plot_sheet(df, args.plot, tx=tx,
                       title=f"{hp.suspension.name} — {hp.suspension.side} corner")
    if not args.quiet:
        _print_tables(result)
    return 0


def _study_corner(study_file: str, axle: str):
    """The study's corner of ``axle`` at the study's design (its inputs, the design load
    state): the hardpoint file with the vehicle data the study gives."""
    from ..study.loader import load_study

    problem = load_study(study_file).problem()
    if axle not in problem.axles:
        raise InputError(f"the study has no {axle} axle (it has "
                         f"{', '.join(problem.axles)})", file=study_file, key="axle")
    return problem.axles[axle].hardpoints_at(problem.values(), problem.states[0])


def _print_tables(result) -> None:
    from rich import box
    from rich.table import Table

    from ..console import console, literal
    from ..kinematics.metrics import METRICS

    hp, design, df, reasons = result.hardpoints, result.design, result.table, result.undefined
    con = console()
    name = literal(hp.suspension.name)         # a name is text, not rich markup
    t = Table(title=f"{name} ({hp.suspension.side} corner) — design position", box=box.SIMPLE)
    t.add_column("metric")
    t.add_column("value", justify="right")
    t.add_column("meaning / why undefined")
    for name, val in design.items():
        t.add_row(name, _fmt(val, ".4g"), literal(reasons.get(name, METRICS[name][1])))
    con.print(t)
    s = Table(title=f"sweep: {len(df)} positions", box=box.SIMPLE_HEAD)
    for _, head, _f in TABLE_COLUMNS:
        s.add_column(head, justify="right")
    for row in df[[c for c, _, _ in TABLE_COLUMNS]].itertuples(index=False):
        s.add_row(*(_fmt(v, f) for v, (_, _, f) in zip(row, TABLE_COLUMNS)))
    con.print(s)


def _fmt(val: float, spec: str) -> str:
    if not math.isfinite(val):
        return str(val)
    text = format(val, spec)
    return text.lstrip("-") if float(text) == 0 else text


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="suspopt", description="Optimisation-driven suspension design.")
    ap.add_argument("--version", action="version", version=f"suspopt {__version__}")
    sub = ap.add_subparsers(dest="command", required=True)
    k = sub.add_parser("kinematics", help="kinematic sweep of a hardpoint file",
                       description="Solve a corner over wheel travel, rack travel and/or body "
                                   "roll (full factorial) and report the metrics (docs/conventions.md).",
                       epilog=f"Ranges: {RANGE_HELP}, or one value A.")
    k.add_argument("hardpoints", nargs="?", help="hardpoint TOML file (or --study)")
    k.add_argument("--study", metavar="STUDY", help="solve this study's corner instead, "
                   "with the study's vehicle data (wheelbase, CG height, brake and drive "
                   "shares, c-factor: what the anti-features and steering metrics need)")
    k.add_argument("--axle", choices=[str(a) for a in AXLES], default=str(AXLES[0]),
                   help="the study's axle (with --study; default front)")
    k.add_argument("--travel", metavar="A:B:STEP", help="wheel travel, mm, + bump "
                   "(default -50:50:10 when no sweep is given)")
    k.add_argument("--rack", metavar="A:B:STEP", help="rack travel, mm, + toward the left")
    k.add_argument("--roll", metavar="A:B:STEP", help="body roll, deg, + left side up")
    k.add_argument("--csv", metavar="FILE", help="write the sweep table")
    k.add_argument("--json", metavar="FILE", help="write the design-position metrics")
    k.add_argument("--plot", metavar="FILE", help="write the plot sheet (.png/.pdf/.svg)")
    k.add_argument("--quiet", action="store_true", help="print nothing on success")
    k.set_defaults(func=cmd_kinematics)
    from .study import add_parsers
    add_parsers(sub)
    from .sweep import add_parsers as add_sweep
    add_sweep(sub)
    from .kc import add_parsers as add_kc
    add_kc(sub)
    d = sub.add_parser("docs", help="regenerate the generated reference pages in docs/",
                       description="Write docs/reference/ (study file, quantities, "
                                   "hardpoints per type, this command) from the code.")
    d.add_argument("--out", metavar="DIR", default="docs/reference",
                   help="folder of the generated pages (default docs/reference)")
    d.add_argument("--check", action="store_true",
                   help="write nothing; exit 1 when a page is out of date")
    d.set_defaults(func=cmd_docs)
    return ap


def command_reference() -> str:
    """Every ``suspopt`` command's usage and options, from the parser itself."""
    import argparse
    import os

    from ..study.reference import GENERATED

    saved = os.environ.get("COLUMNS")
    os.environ["COLUMNS"] = "90"               # the same wrapping on every terminal
    ap = build_parser()
    sub = next(a for a in ap._actions if isinstance(a, argparse._SubParsersAction))
    out = [GENERATED, "", "# The `suspopt` command", "",
           "Exit codes: 0 success; 1 the study ran but a target or its verification "
           "failed; 2 bad input (one line on stderr naming the file, the key and the "
           "reason; nothing written). Every command has `--help`.", ""]
    for name, parser in sub.choices.items():
        text = parser.format_help().replace(os.path.basename(ap.prog) + " ", "suspopt ", 1)
        out += [f"## `suspopt {name}`", "", "```", text.rstrip(), "```", ""]
    if saved is None:
        os.environ.pop("COLUMNS")
    else:
        os.environ["COLUMNS"] = saved
    return "\n".join(out)


def cmd_docs(args) -> int:
    from ..study.reference import stale_references, write_references

    folder = Path(args.out)
    extra = {"command.md": command_reference()}
    if args.check:
        stale = stale_references(folder, extra)
        for page in stale:
            print(f"suspopt: {folder / page} is out of date (run `suspopt docs`)",
                  file=sys.stderr)
        return 1 if stale else 0
    for path in write_references(folder, extra):
        print(f"written: {path}")
    return 0


RANGE_OPTIONS = ("--travel", "--rack", "--roll")
#: neutral error keys -> the command-line options that give them
OPTION_OF_KEY = {"travel_mm": "--travel", "rack_mm": "--rack", "roll_deg": "--roll",
                 "csv": "--csv", "json": "--json", "plot": "--plot", "out": "--out",
                 "param": "--param", "workers": "--workers", "batch": "--batch",
                 "dask": "--dask", "resume": "--resume"}


def _cli_terms(err) -> str:
    """The error line with neutral keys spelt as the options the user typed."""
    if err.key:
        key = "/".join(OPTION_OF_KEY.get(k, k) for k in err.key.split("/"))
        err = err.located() if key == err.key else type(err)(err.reason, file=err.file, key=key)
    return str(err)


def _join_negative_ranges(argv: list[str]) -> list[str]:
    """Let ``--travel -50:50:5`` through: argparse would read -50:50:5 as an option."""
    out, i = [], 0
    while i < len(argv):
        nxt = argv[i + 1] if i + 1 < len(argv) else ""
        if argv[i] in RANGE_OPTIONS and nxt[:1] == "-" and nxt[1:2].isdigit() | (nxt[1:2] == "."):
            out.append(f"{argv[i]}={nxt}")
            i += 2
        else:
            out.append(argv[i])
            i += 1
    return out


def main(argv: list[str] | None = None) -> int:
    from ..atomic import Terminated
    from ..console import setup_streams, silence_stdout

    setup_streams()                          # LANG=C / ascii pipes: "?" rather than a crash
    argv = sys.argv[1:] if argv is None else list(argv)
    args = build_parser().parse_args(_join_negative_ranges(argv))
    try:
        code = args.func(args)
        sys.stdout.flush()                   # a closed pipe shows here, not at exit
        return code
    except BrokenPipeError:                  # the reader stopped early (| head); files are in
        silence_stdout()
        return 141                           # as a filter killed by SIGPIPE
    except Terminated:                       # SIGTERM while writing: temporaries removed
        print("suspopt: terminated", file=sys.stderr)
        return 143
    except InputError as err:
        print(f"suspopt: error: {_cli_terms(err)}", file=sys.stderr)
        return 2
    except SuspoptError as err:              # the input was fine; the solve was not
        print(f"suspopt: failed: {_cli_terms(err)}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("suspopt: interrupted", file=sys.stderr)
        return 130


#: the commands whose process ends without the interpreter's teardown (below)
FAST_EXIT = ("run", "report")


def entry() -> None:
    """The ``suspopt`` command: :func:`main`, then the exit. After ``run`` and
    ``report`` every file is written and closed, and the figure workers are stopped;
    the interpreter's teardown (freeing CasADi's and pandas' objects one by one) took
    0.5-0.7 s of a 7 s run, so the process ends at once (``os._exit``), its streams
    flushed. Other commands (a sweep's store and Dask client) exit normally."""
    code = main()
    argv = sys.argv[1:]
    if not argv or argv[0] not in FAST_EXIT:
        sys.exit(code)
    from ..report.render import stop_workers

    stop_workers()
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):
            pass
    os._exit(code)
