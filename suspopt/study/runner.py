"""Running a study: solve, verify, and the result read back by name.

:func:`evaluate` is the solving part of ``suspopt run`` without the command line: it
returns a :class:`StudyResult` (``result.targets["front.rc_height_mm"].verified``), whose
variables and targets are the records of ``results.json`` (:mod:`suspopt.documents`);
:class:`.result_folder.ResultFolder` records it.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field

from .. import __version__
from ..documents.results import MemberLoad, Results, Solver, Target, Variable
from ..dynamics.screw import size_warning
from ..kinematics.plausibility import design_warnings
from ..errors import InputError, SuspoptError
from ..optimise.nlp import NlpResult, limited_by, solve
from ..optimise.paths import paths
from ..optimise.rates import NotConvex, RateLayer, warm_start
from ..optimise.problem import Problem
from ..optimise.targets import target_kind
from . import member_table
from .loader import Study
from .verify import (NOT_INDEPENDENT, SIMULATION, design_quantities, optimised_hardpoints, read_back,
                     verify)



@dataclass
class StudyResult:
    study: Study
    problem: Problem
    nlp: NlpResult
    variables: list[Variable]
    targets: dict[str, Target]
    quantities: dict[str, float | None]
    hardpoint_texts: dict[str, str]
    warnings: list[str] = field(default_factory=list)      # suspicious, not wrong
    hardpoint_files: dict[str, str] = field(default_factory=dict)
    choices: dict | None = None         # [[choose]]: every alternative, and the chosen
    context: object = None              # the verification's numeric context (the report's)
    #: every quantity by the condensed formulas of the NLP and the sweeps (``quantities``
    #: holds the verification models' values under the same names)
    predicted_quantities: dict[str, float | None] = field(default_factory=dict)
    #: the verified design's member loads per load case (None: the study has none)
    member_loads: list[MemberLoad] | None = None

    @property
    def status(self) -> str:
        return self.nlp.status

    @property
    def soft_targets_missed(self) -> list[str]:
        """The soft targets (equal, curve) a converged ("optimal") solve leaves unmet as
        verified: the design is the best compromise the limits allow, not one that
        meets what was asked. None in an analysis (nothing was traded)."""
        if self.status != "optimal" or not self.variables:
            return []
        return [t.name for t in self.targets.values()
                if target_kind(t.kind).soft and not t.passed]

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

    def document(self) -> Results:
        """The ``results.json`` document (docs/getting-started.md)."""
        n = self.nlp
        return Results(
            study=self.study.name, description=self.study.spec.study.description,
            mode=self.study.spec.study.mode, status=n.status, variables=self.variables,
            targets=list(self.targets.values()),
            soft_targets_missed=self.soft_targets_missed,
            solver=Solver(iterations=n.iterations, time_s=n.time_s, message=n.message,
                          starts=n.starts, objective=_num(n.objective), kkt=n.kkt,
                          history=n.history),
            conflicts=n.conflicts, warnings=self.warnings, quantities=self.quantities,
            predicted_quantities=self.predicted_quantities,
            inputs={p: _num(v) for p, v in n.values.items()},
            hardpoint_files=self.hardpoint_files, choices=self.choices,
            member_loads=self.member_loads, suspopt_version=__version__, study_sha256=self.study.sha256)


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


def evaluate(study: Study, progress=None, phase=None) -> StudyResult:
    """Solve (or analyse) and verify; nothing is written. With ``[[choose]]``, every
    alternative is solved and verified, and the best is the result: verified as meeting
    every target first, then the lowest objective, then the first listed; the table of
    all of them is ``result.choices``."""
    if not study.choices:
        return _evaluate(study, progress, phase)
    runs = [(over, _evaluate(alt, progress, phase)) for over, alt in study.choices]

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


def _evaluate(study: Study, progress=None, phase=None) -> StudyResult:
    problem = study.problem()
    nlp = _solve(study, problem, progress)
    if phase is not None:                        # the console names what runs now
        phase("verifying: the written design re-solved, its simulations run")
    texts = {a: _provenance(study, a, nlp.status) + t
             for a, t in optimised_hardpoints(problem, nlp.values).items()}
    ctx = read_back(problem, nlp.values, texts)
    verified, quantities = verify(problem, nlp.values, texts, nlp.predicted, ctx)
    variables = [Variable.of(v.path, v.baseline, nlp.values[v.path], v.lower, v.upper,
                             v.unit) for v in problem.variables]
    targets = {}
    for t in _in_file_order(problem.targets + problem.checks):
        ver = verified[t.name]
        goal = t.goal_record()
        over = [float(t.stations[0]), float(t.stations[-1])] if len(t.stations) > 1 else None
        targets[t.name] = Target(
            name=t.name, quantity=t.ref.name, kind=t.kind, goal=goal, tolerance=t.tolerance,
            predicted=_num(nlp.predicted.get(t.name)), verified=ver.value, unit=t.unit,
            passed=ver.passed, agrees=ver.agrees, over_travel_mm=over,
            verified_range=list(ver.range) if ver.range else None, message=ver.message,
            verification=SIMULATION if not t.ref.quantity.target else "independent"
            if t.ref.quantity.verified_independently else NOT_INDEPENDENT)
        if problem.variables and nlp.status == "optimal" and t.soft and not ver.passed:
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
    try:
        rows = member_table.table(ctx)
        members = None if rows is None else [MemberLoad(**r) for r in rows]
    except SuspoptError as err:
        members = None
        warnings.append(f"member loads: not computed ({err})")
    return StudyResult(study, problem, nlp, variables, targets, quantities, texts, warnings,
                       context=ctx,
                       predicted_quantities=design_quantities(problem, ctx, "condensed"),
                       member_loads=members)


def _in_file_order(targets: list) -> list:
    """The study's targets as its file lists them (a simulation check among the
    others), the rest ([adjuster.limits]) after them in their own order."""
    def place(k_t):
        k, t = k_t
        m = re.fullmatch(r"targets\[(\d+)\]", t.key)
        return (0, int(m.group(1))) if m else (1, k)
    return [t for _, t in sorted(enumerate(targets), key=place)]


def _provenance(study: Study, axle: str, status: str) -> str:
    """The optimised file's header: where it came from (TOML comments)."""
    return (f"# {axle} corner written by suspopt {__version__} ({status}) from "
            f"{study.hardpoints[axle].file}\n# study {study.name}: {study.file} "
            f"(sha256 {study.sha256[:16]})\n")
