"""Every example study run on two versions of suspopt, their results compared.

    python benchmarks/same_results.py BASE_REV [--studies NAME ...] [--sweeps]

Runs each study of ``studies/`` (``suspopt run``; with ``--sweeps`` also ``suspopt
sweep`` on the sweep studies) once with the code at ``BASE_REV`` (checked out into a
temporary git worktree; its outputs kept in the git folder, ``same-results/<sha>/``, so a second
comparison against the same base reuses them) and once with the working tree, then
compares the two ``results.json`` (and ``sweep.csv``) field by field. What may differ:
timings, the version, the output paths. Numbers agree within ``--rtol`` (default 1e-6:
a restructured expression graph may round differently and IPOPT then walks a
slightly different path). Exit 1 and a list of differences if anything else differs.
"""
from __future__ import annotations

import argparse
import csv
import json
import math
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
# Fields whose value is a time or a version: not behaviour. Matched by exact key,
# so that an input such as ``brakes.time_constant_s`` is still compared.
IGNORED = {"time_s", "elapsed_s", "wall_s", "timings", "version", "suspopt_version"}


def _studies(names: list[str] | None, sweeps: bool) -> list[tuple[str, Path]]:
    jobs = []
    for path in sorted((ROOT / "studies").glob("*.toml")):
        is_sweep = path.stem.endswith("_sweep")
        if names and path.stem not in names:
            continue
        if is_sweep and not sweeps:
            continue
        jobs.append(("sweep" if is_sweep else "run", path))
    return jobs


def _run(tree: Path, verb: str, study: Path, out: Path) -> None:
    env = dict(os.environ, PYTHONPATH=str(tree))
    # the command's entry, before and after it became the package suspopt.cli
    entry = ("import sys\ntry:\n    from suspopt.cli.main import main\n"
             "except ImportError:\n    from suspopt.cli import main\nsys.exit(main())")
    cmd = [sys.executable, "-c", entry,
           verb, str(study), "--out", str(out), "--quiet"]
    if verb == "run":
        cmd.insert(-1, "--force")
    done = subprocess.run(cmd, env=env, cwd=tree, capture_output=True, text=True)
    if done.returncode != 0:
        raise SystemExit(f"{tree}: {verb} {study.name} failed ({done.returncode}):\n"
                         f"{done.stderr[-2000:]}")


def _compare(a, b, where: str, rtol: float, out: list[str]) -> None:
    if isinstance(a, dict) and isinstance(b, dict):
        for key in sorted(set(a) | set(b)):
            if key in IGNORED:
                continue
            if key not in a or key not in b:
                out.append(f"{where}.{key}: only in {'base' if key in a else 'new'}")
                continue
            _compare(a[key], b[key], f"{where}.{key}", rtol, out)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            out.append(f"{where}: {len(a)} items vs {len(b)}")
            return
        for i, (x, y) in enumerate(zip(a, b)):
            _compare(x, y, f"{where}[{i}]", rtol, out)
    elif (isinstance(a, (int, float)) and isinstance(b, (int, float))
          and not isinstance(a, bool) and not isinstance(b, bool)):
        if not (math.isclose(a, b, rel_tol=rtol, abs_tol=rtol * 1e-3)
                or (math.isnan(a) and math.isnan(b))):
            out.append(f"{where}: {a!r} vs {b!r}")
    elif a != b:
        out.append(f"{where}: {a!r} vs {b!r}")


def _numbers(text: str):
    try:
        return float(text)
    except ValueError:
        return text


def _compare_csv(a: Path, b: Path, where: str, rtol: float, out: list[str]) -> None:
    rows = [[{k: _numbers(v) for k, v in r.items()} for r in csv.DictReader(p.open())]
            for p in (a, b)]
    _compare(rows[0], rows[1], where, rtol, out)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("base", help="git revision to compare against (e.g. main~3)")
    parser.add_argument("--studies", nargs="*", help="study stems (default: all)")
    parser.add_argument("--sweeps", action="store_true", help="also the sweep studies")
    parser.add_argument("--rtol", type=float, default=1e-6)
    parser.add_argument("--added-ok", action="store_true",
                        help="a key only the new results have is not a difference (a "
                             "feature adds quantities; none of the old may change)")
    parser.add_argument("--ignore", nargs="*", default=[], metavar="KEY",
                        help="more keys to leave out (e.g. study_sha256 when the study "
                             "files themselves changed)")
    args = parser.parse_args(argv)

    IGNORED.update(args.ignore)
    sha = subprocess.run(["git", "rev-parse", args.base], cwd=ROOT, check=True,
                         capture_output=True, text=True).stdout.strip()
    common = subprocess.run(["git", "rev-parse", "--git-common-dir"], cwd=ROOT, check=True,
                            capture_output=True, text=True).stdout.strip()
    base_out = (ROOT / common).resolve() / "same-results" / sha   # shared by worktrees
    jobs = _studies(args.studies, args.sweeps)
    problems: list[str] = []
    with tempfile.TemporaryDirectory() as tmp:
        base_tree = Path(tmp) / "base"
        subprocess.run(["git", "worktree", "add", "--detach", str(base_tree), sha],
                       cwd=ROOT, check=True, capture_output=True)
        try:
            for verb, study in jobs:
                if not (base_tree / "studies" / study.name).exists():
                    print(f"{study.stem:40s} new (not in the base)")
                    continue
                a = base_out / study.stem
                if not (a / ".done").exists():
                    _run(base_tree, verb, base_tree / "studies" / study.name, a)
                    (a / ".done").touch()
                b = Path(tmp) / "new" / study.stem
                _run(ROOT, verb, study, b)
                found: list[str] = []
                if verb == "run":
                    _compare(json.loads((a / "results.json").read_text()),
                             json.loads((b / "results.json").read_text()),
                             study.stem, args.rtol, found)
                else:
                    _compare_csv(a / "sweep.csv", b / "sweep.csv", study.stem,
                                 args.rtol, found)
                added = [f for f in found if f.endswith("only in new")] if args.added_ok else []
                found = [f for f in found if f not in added]
                more = f" ({len(added)} keys added)" if added else ""
                print(f"{study.stem:40s} "
                      f"{'same' if not found else f'{len(found)} differences'}{more}")
                problems += found
        finally:
            subprocess.run(["git", "worktree", "remove", "--force", str(base_tree)],
                           cwd=ROOT, capture_output=True)
    for line in problems[:200]:
        print("  " + line)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
