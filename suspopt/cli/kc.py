"""``suspopt kc``: a corner's K&C tables (:mod:`suspopt.kinematics.kc_tables`) as a
long-form CSV and an XLSX workbook."""

from __future__ import annotations

import sys
from pathlib import Path

from ..axles import AXLES
from ..errors import InputError
from .ranges import RANGE_HELP, parse_range


def _corners(path: str, axle: str | None):
    """(name, inputs, {file prefix: corner}): a hardpoint file's corner, or each axle's
    corner of a study as its numeric context gives it (the study's values, its design
    load state, its bushing overrides)."""
    from ..geometry import load_hardpoints
    from ..input_files import load_toml

    if "study" not in load_toml(path):
        if axle is not None:
            raise InputError("--axle selects an axle of a study; a hardpoint file is one "
                             "corner", file=path, key="axle")
        hp = load_hardpoints(path)
        return Path(path).stem, [path, *hp.sources], {"kc": hp}
    from ..optimise.numeric import numeric_context
    from ..study.loader import load_study

    study = load_study(path)
    problem = study.problem()
    if axle is not None and axle not in problem.axles:
        raise InputError(f"the study has no {axle} axle (it has "
                         f"{', '.join(problem.axles) or 'none'})", file=path, key="axle")
    corners = numeric_context(problem).hardpoints
    axles = [axle] if axle is not None else list(problem.axles)
    if not axles:
        raise InputError("the study has no axle: no corner to tabulate", file=path,
                         key="axle")
    inputs = [path] + [f for hp in study.hardpoints.values() for f in hp.sources]
    return study.name, inputs, {f"{a}_kc": corners[a] for a in axles}


def cmd_kc(args) -> int:
    from ..atomic import OutputSet
    from ..kinematics.kc_tables import kc_tables, require_xlsx

    ranges = {k: parse_range(v, f"{k}_{u}") if v is not None else None
              for k, u, v in (("travel", "mm", args.travel), ("roll", "deg", args.roll),
                              ("rack", "mm", args.rack))}
    if args.out is not None and not args.out.strip():
        raise InputError("empty folder name (leave --out out for reports/<name>_kc)",
                         key="out")
    require_xlsx()
    name, inputs, corners = _corners(args.input, args.axle)
    outs = OutputSet(inputs=inputs)
    folder = outs.add_folder(args.out if args.out is not None
                             else Path("reports") / f"{name}_kc", key="out")
    files = {p: [outs.add(folder / f"{p}.{ext}", key="out") for ext in ("csv", "xlsx")]
             for p in corners}
    tables = {p: kc_tables(hp, **ranges) for p, hp in corners.items()}
    blobs = {p: (t.csv_bytes(), t.xlsx_bytes()) for p, t in tables.items()}
    with outs.transaction() as tx:
        for p, (csv, xlsx) in blobs.items():
            tx.write_bytes(files[p][0], csv)
            tx.write_bytes(files[p][1], xlsx)
    for p, t in tables.items():
        for note in t.notes:
            print(f"suspopt: note: {p.removesuffix('_kc') or 'corner'}: {note}",
                  file=sys.stderr)
    if not args.quiet:
        print(f"written: {', '.join(str(f) for fs in files.values() for f in fs)}")
    return 0


def add_parsers(sub) -> None:
    k = sub.add_parser("kc", help="K&C tables of a corner (CSV and XLSX)",
                       description="Tabulate a corner's kinematics and compliance as a K&C "
                                   "rig reports them: metrics and linear compliances over "
                                   "travel, metrics over roll and rack, and the nonlinear "
                                   "rig's lateral, braking, traction and aligning-moment "
                                   "tests at the design position (-5..5 kN, kN m). "
                                   "Writes a long-form CSV and an XLSX workbook, one sheet "
                                   "per test, units in the headers (the rig and its "
                                   "signs: docs/kc.md).",
                       epilog=f"Ranges: {RANGE_HELP}, or one value A.")
    k.add_argument("input", metavar="HARDPOINTS.toml|STUDY.toml",
                   help="a hardpoint file (its corner, kc.csv/kc.xlsx) or a study (each "
                        "axle's corner as the study gives it, <axle>_kc.csv/.xlsx)")
    k.add_argument("--axle", choices=[str(a) for a in AXLES],
                   help="only this axle of the study (default: every axle)")
    k.add_argument("--out", metavar="DIR", help="output folder (default reports/<study or "
                   "hardpoint file name>_kc)")
    k.add_argument("--travel", metavar="A:B:STEP", help="wheel travel, mm, + bump "
                   "(default -80:80:2, halved while out of reach)")
    k.add_argument("--roll", metavar="A:B:STEP", help="body roll, deg, + left side up "
                   "(default -3:3:0.25, halved while out of reach)")
    k.add_argument("--rack", metavar="A:B:STEP", help="rack travel, mm, + toward the left; "
                   "a steered front corner (default -40:40:2, halved while out of reach)")
    k.add_argument("--quiet", action="store_true", help="print nothing on success")
    k.set_defaults(func=cmd_kc)
