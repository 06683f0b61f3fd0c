"""Running a study: solve, verify, and the result read back by name.

``run_study`` is the whole job of ``suspopt run`` without the command line: it returns
a :class:`StudyResult` (``result.targets["front.rc_height_mm"].verified``) and writes
the optimised hardpoint files and ``results.json`` into the output folder together,
or nothing.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

from .. import __version__
from ..atomic import OutputSet
from ..dynamics.screw import size_warning
from ..kinematics.plausibility import design_warnings
from ..errors import InputError
from ..optimise.nlp import NlpResult, limited_by, solve
from ..optimise.paths import paths
from ..optimise.rates import NotConvex, RateLayer, warm_start
from ..optimise.problem import Problem
from .loader import Study
from .report_data import REPORT_DATA, collect
from .verify import (NOT_INDEPENDENT, design_quantities, optimised_hardpoints, read_back,
                     verify)

RESULTS = "results.json"
SOFT = ("equal", "curve")                    # targets the objective pulls to their goal
REPORTS = ("report.html", "report.pdf")      # drawn by suspopt.report (a layer above)


@dataclass
class VariableResult:
    name: str
    baseline: float
    optimised: float
    lower: float
    upper: float
    unit: str

    @property
    def active(self) -> bool:
        """At (within 1e-6 of its width) one of its bounds."""
        tol = 1e-6 * max(self.upper - self.lower, 1e-9)
        return self.optimised <= self.lower + tol or self.optimised >= self.upper - tol


@dataclass
class TargetResult:
    name: str
    quantity: str
    kind: str
    goal: float | list | None
    tolerance: float | None
    predicted: float | None
    verified: float | None
    unit: str
    passed: bool
    agrees: bool | None                  # None: not independently verified
    over_travel_mm: list[float] | None = None
    verified_range: list[float] | None = None
    message: str = ""
    verification: str = "independent"    # or "not independently verified"
    limited_by: list[dict] | None = None  # a missed soft target: what holds it (nlp)


@dataclass
class StudyResult:
    study: Study
    problem: Problem
    nlp: NlpResult
    variables: list[VariableResult]
    targets: dict[str, TargetResult]
    quantities: dict[str, float | None]
    hardpoint_texts: dict[str, str]
    warnings: list[str] = field(default_factory=list)      # suspicious, not wrong
    hardpoint_files: dict[str, str] = field(default_factory=dict)
    choices: dict | None = None         # [[choose]]: every alternative, and the chosen
    context: object = None              # the verification's numeric context (the report's)
    #: every quantity by the condensed formulas of the NLP and the sweeps (``quantities``
    #: holds the verification models' values under the same names)
    predicted_quantities: dict[str, float | None] = field(default_factory=dict)

    @property
    def status(self) -> str:
        return self.nlp.status

    @property
    def soft_targets_missed(self) -> list[str]:
        """The equal and curve targets a converged ("optimal") solve leaves unmet as
        verified: the design is the best compromise the limits allow, not one that
        meets what was asked. None in an analysis (nothing was traded)."""
        if self.status != "optimal" or not self.variables:
            return []
        return [t.name for t in self.targets.values() if t.kind in SOFT and not t.passed]

    @property
    def status_text(self) -> str:
        """The status as a reader should take it: "optimal", "compromise (N soft
        target(s) missed)", "infeasible" or "failed"."""
        missed = self.soft_targets_missed
        if missed:
            return f"compromise ({len(missed)} soft target{'s' * (len(missed) > 1)} missed)"
        return self.status

    @property
    def ok(self) -> bool:
        """Optimal, and every target verified as met."""
        return self.status == "optimal" and all(t.passed for t in self.targets.values())

    def to_json(self) -> dict:
        """The ``results.json`` document (DESIGN.md)."""
        n = self.nlp
        return {
            "study": self.study.name,
            "description": self.study.spec.study.description,
            "mode": self.study.spec.study.mode,
            "status": n.status,
            "variables": [{"name": v.name, "baseline": v.baseline, "optimised": v.optimised,
                           "lower": v.lower, "upper": v.upper, "unit": v.unit,
                           "active": v.active} for v in self.variables],
            "targets": [{"name": t.name, "quantity": t.quantity, "kind": t.kind,
                         "goal": t.goal, "tolerance": t.tolerance, "predicted": t.predicted,
                         "verified": t.verified, "unit": t.unit, "pass": t.passed,
                         "agrees": t.agrees, "verification": t.verification,
                         "over_travel_mm": t.over_travel_mm,
                         "verified_range": t.verified_range, "message": t.message,
                         **({"limited_by": t.limited_by} if t.limited_by is not None
                            else {})}
                        for t in self.targets.values()],
            "soft_targets_missed": self.soft_targets_missed,
            "solver": {"iterations": n.iterations, "time_s": n.time_s, "message": n.message,
                       "starts": n.starts, "objective": _num(n.objective), "kkt": n.kkt,
                       "history": n.history},
            "conflicts": n.conflicts,
            "warnings": self.warnings,
            "quantities": self.quantities,
            "predicted_quantities": self.predicted_quantities,
            "inputs": {p: _num(v) for p, v in n.values.items()},
            "hardpoint_files": self.hardpoint_files,
            **({"choices": self.choices} if self.choices is not None else {}),
            "suspopt_version": __version__,
            "study_sha256": self.study.sha256,
        }


def _num(v):
    return v if v is not None and math.isfinite(v) else None


def _solve(study: Study, problem: Problem, progress) -> NlpResult:
    """The convex rate layer when it can (or must) solve the study, else IPOPT, started
    from the rate layer's springs and bars when hardpoints move too."""
    method = study.spec.solver.method
    if method != "ipopt" and problem.variables:
        try:
            return RateLayer(problem).solve()
        except NotConvex as err:
            if method == "convex":
                raise InputError(f"not a convex rate problem: {err}", file=study.file,
                                 key="solver.method") from None
    start = warm_start(problem) if method != "ipopt" and problem.variables else None
    return solve(problem, progress=progress, start=start)


def evaluate(study: Study, progress=None) -> StudyResult:
    """Solve (or analyse) and verify; nothing is written. With ``[[choose]]``, every
    alternative is solved and verified, and the best is the result: verified as meeting
    every target first, then the lowest objective, then the first listed; the table of
    all of them is ``result.choices``."""
    if not study.choices:
        return _evaluate(study, progress)
    runs = [(over, _evaluate(alt, progress)) for over, alt in study.choices]

    def rank(k):
        r = runs[k][1]
        obj = r.nlp.objective
        return (not r.ok, obj if math.isfinite(obj) else math.inf, k)
    best = min(range(len(runs)), key=rank)
    result = runs[best][1]
    result.choices = {
        "keys": list(runs[0][0]),
        "chosen": best,
        "rule": "every target verified first, then the lowest objective, then the first",
        "options": [{
            "values": over, "status": r.status, "ok": r.ok, "objective": _num(r.nlp.objective),
            "iterations": r.nlp.iterations, "message": r.nlp.message,
            "variables": {v.name: v.optimised for v in r.variables},
            "targets": {t.name: {"predicted": t.predicted, "verified": t.verified,
                                 "pass": t.passed} for t in r.targets.values()}}
            for over, r in runs]}
    return result


def _evaluate(study: Study, progress=None) -> StudyResult:
    problem = study.problem()
    nlp = _solve(study, problem, progress)
    texts = {a: _provenance(study, a, nlp.status) + t
             for a, t in optimised_hardpoints(problem, nlp.values).items()}
    ctx = read_back(problem, nlp.values, texts)
    verified, quantities = verify(problem, nlp.values, texts, nlp.predicted, ctx)
    variables = [VariableResult(v.path, v.baseline, nlp.values[v.path], v.lower, v.upper,
                                v.unit) for v in problem.variables]
    targets = {}
    for t in problem.targets:
        ver = verified[t.name]
        goal = {"equal": t.goal, "bounds": [t.lower, t.upper], "curve": "curve",
                "minimise": "minimise", "maximise": "maximise"}[t.kind]
        over = [float(t.stations[0]), float(t.stations[-1])] if len(t.stations) > 1 else None
        targets[t.name] = TargetResult(
            t.name, t.ref.name, t.kind, goal, t.tolerance, _num(nlp.predicted.get(t.name)),
            ver.value, t.unit, ver.passed, ver.agrees, over,
            list(ver.range) if ver.range else None, ver.message,
            "independent" if t.ref.quantity.verified_independently else NOT_INDEPENDENT)
        if problem.variables and nlp.status == "optimal" and t.kind in SOFT and \
                not ver.passed:
            targets[t.name].limited_by = limited_by(problem, nlp, t.name)
    warnings = []
    for a, am in problem.axles.items():                # the final design, as verified
        design = {k.split(".", 1)[1]: (float("nan") if v is None else v)
                  for k, v in quantities.items() if k.startswith(a + ".")}
        hp = am.hardpoints_at(nlp.values, problem.states[0])
        warnings += [f"{a}: {w}" for w in design_warnings(hp, design)]
    adj = problem.settings.get("adjuster")
    if adj and adj["kind"] == "trapezoidal":
        w = size_warning(nlp.values[paths.adjuster.screw.diameter_mm],
                         nlp.values[paths.adjuster.screw.pitch_mm])
        warnings += [f"adjuster: {w}"] if w else []
    return StudyResult(study, problem, nlp, variables, targets, quantities, texts, warnings,
                       context=ctx,
                       predicted_quantities=design_quantities(problem, ctx, "condensed"))


def _provenance(study: Study, axle: str, status: str) -> str:
    """The optimised file's header: where it came from (TOML comments)."""
    return (f"# {axle} corner written by suspopt {__version__} ({status}) from "
            f"{study.hardpoints[axle].file}\n# study {study.name}: {study.file} "
            f"(sha256 {study.sha256[:16]})\n")


def output_set(study: Study, out_dir, reports: bool = True, force: bool = False
               ) -> tuple[OutputSet, dict[str, Path]]:
    """The run's outputs, checked before any solving: the folder and its files (with
    ``reports``, the report files too). The folder is replaced as a whole (the files
    in it that suspopt did not write are carried over); one that holds another study's
    results is refused unless ``force``."""
    outs = OutputSet(inputs=[study.file] + [f for hp in study.hardpoints.values()
                                            for f in hp.sources])
    folder = outs.add_folder(out_dir, key="out", whole=True)
    earlier = _earlier(study, folder, force)
    files = {RESULTS: outs.add(folder / RESULTS, key="out"),
             REPORT_DATA: outs.add(folder / REPORT_DATA, key="out")}
    for name in REPORTS if reports else ():
        files[name] = outs.add(folder / name, key="out")
    for axle, hp in study.hardpoints.items():
        name = f"{axle}_{Path(hp.file).stem}_optimised.toml"
        files[axle] = outs.add(folder / name, key="out")
    written = {p.name for p in files.values()}
    for name in [*REPORTS, *earlier]:        # an earlier run's, not this one's: not kept
        if name not in written:
            outs.discard(folder / name)
    return outs, files


MAX_RESULTS_BYTES = 64 << 20


def _earlier(study: Study, folder: Path, force: bool) -> list[str]:
    """The optimised hardpoint files an earlier run of this study wrote in ``folder``;
    InputError when the folder holds another study's results (unless ``force``)."""
    path = folder / RESULTS
    if not path.is_file():
        return []
    try:
        if path.stat().st_size > MAX_RESULTS_BYTES:
            raise ValueError("too large")
        doc = json.loads(path.read_text(encoding="utf-8"))
        name, sha = doc["study"], doc.get("study_sha256")
        hp = doc.get("hardpoint_files") or {}
        if not isinstance(name, str) or not isinstance(hp, dict):
            raise ValueError("not a suspopt result")
    except (OSError, ValueError, KeyError, TypeError, RecursionError):
        if force:
            return []
        raise InputError("holds a results.json that is not a suspopt result; refusing "
                         "to replace the folder (--force replaces it)", file=str(folder),
                         key="out") from None
    stale = [v for v in hp.values() if isinstance(v, str) and v == Path(v).name
             and v.endswith("_optimised.toml")]
    same = name == study.name and (sha == study.sha256 or _same_file(folder, study.file))
    if same or force:
        return stale
    other = name if name != study.name else f"{name}, from another study file"
    raise InputError(f"holds the results of another study ({other}); refusing to "
                     f"replace them (--force replaces them, or give another --out)",
                     file=str(folder), key="out")


def _same_file(folder: Path, study_file) -> bool:
    """Whether the folder's results came from ``study_file`` (report_data.json names it,
    as given on the command line: absolute, or relative to where the run started)."""
    try:
        path = folder / REPORT_DATA
        if path.stat().st_size > MAX_RESULTS_BYTES:
            return False
        given = json.loads(path.read_text(encoding="utf-8")).get("study_file")
        return isinstance(given, str) and bool(given) and Path(given).is_file() and \
            Path(given).samefile(study_file)
    except (OSError, ValueError, AttributeError, RecursionError):
        return False


def report_data(result: StudyResult) -> dict:
    """What the report draws (:mod:`.report_data`), JSON-ready."""
    return _finite(collect(result.problem, result.study, result.nlp.values, result.context,
                           result.quantities))


def write(result: StudyResult, outs: OutputSet, files: dict[str, Path], render=None) -> None:
    """Write the hardpoint files, results.json, report_data.json and (with ``render``,
    ``(results, data, folder) -> {file name: bytes}``) the reports together, or nothing."""
    result.hardpoint_files = {a: files[a].name for a in result.hardpoint_texts}
    doc = _finite(result.to_json())
    data = report_data(result)
    reports = render(doc, data, files[RESULTS].parent) if render else {}
    with outs.transaction() as tx:
        for axle, text in result.hardpoint_texts.items():
            tx.write_text(files[axle], text)
        tx.write_text(files[RESULTS], json.dumps(doc, indent=2, allow_nan=False) + "\n")
        tx.write_text(files[REPORT_DATA], json.dumps(data, allow_nan=False) + "\n")
        for name, blob in reports.items():
            tx.write_bytes(files[name], blob)


def _finite(node):
    """JSON has no NaN or infinity: an undefined number is null."""
    if isinstance(node, dict):
        return {k: _finite(v) for k, v in node.items()}
    if isinstance(node, (list, tuple)):
        return [_finite(v) for v in node]
    if isinstance(node, float) and not math.isfinite(node):
        return None
    return node
