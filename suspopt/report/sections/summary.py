"""The sections of ``results.json``: the summary, the decision variables (and the
``[[choose]]`` alternatives), the targets, the solver's history."""

from __future__ import annotations

from functools import partial

from .. import figures as F
from ..document import Figure, Section, Table, _goal, _where, status_label
from ..style import FAIL, PASS, fmt, signed


def summary(results, data) -> Section:
    t = results.targets
    n_pass = sum(bool(x.passed) for x in t)
    ok = results.status == "optimal" and n_pass == len(t)
    s = Section("summary", "Summary")
    n = results.solver
    verdict = (f"{n_pass} of {len(t)} targets verified as met "
               f"({'every target met' if ok else 'NOT every target met'})")
    if status_label(results) == "analysed":
        s.blocks.append(f"Status: analysed — the design as given, not optimised — "
                        f"{verdict}.")
    else:
        missed = results.soft_targets_missed or []
        status = results.status + (f" — a compromise: {', '.join(missed)} not met at "
                                   "the converged solution" if missed else "")
        s.blocks.append(
            f"Status: {status} — {verdict}. Solver: "
            f"{n.iterations} iterations in {fmt(n.time_s, 3)} s ({n.message}).")
    rows, cls = [], []
    for x in t:
        rows.append([x.name, _goal(x), fmt(x.verified), x.unit, PASS if x.passed else FAIL])
        cls.append("pass" if x.passed else "fail")
    if rows:
        s.blocks.append(Table("Every target: verified value against its goal",
                              ["target", "goal", "verified", "unit", "result"], rows,
                              [False, True, True, False, False], cls))
    moves = sorted(results.variables, key=lambda v: -abs(v.optimised - v.baseline)
                   / max(v.upper - v.lower, 1e-12))[:6]
    if moves:
        s.blocks.append("Largest changes (share of each variable's range): " + "; ".join(
            f"{v.name} {fmt(v.baseline)} → {fmt(v.optimised)}"
            + ("" if v.unit in ("-", "") else f" {v.unit}")
            for v in moves) + ".")
    for w in results.warnings:
        s.blocks.append(f"Warning: {w}")
    for w in data.notes:
        s.blocks.append(f"Note: {w}")
    return s


def _choices(results) -> Table | None:
    c = results.choices
    if not c:
        return None
    rows = []
    for k, o in enumerate(c.options):
        met = sum(bool(t.passed) for t in o.targets.values())
        rows.append([str(v) for v in o.values.values()] + [
            o.status, f"{met}/{len(o.targets)}", fmt(o.objective),
            "chosen" if k == c.chosen else ""])
    return Table(f"Alternatives ([[choose]]), one solve each; the rule: {c.rule}",
                 list(c.keys) + ["status", "targets met", "objective", ""], rows,
                 [False] * len(c.keys) + [False, True, True, False],
                 ["" for _ in rows])


def variables(results) -> Section | None:
    v = results.variables
    if not v:
        return None
    rows = [[x.name, x.unit, fmt(x.baseline), fmt(x.optimised),
             signed(x.optimised - x.baseline), fmt(x.lower), fmt(x.upper),
             "active" if x.active else ""] for x in v]
    alternatives = _choices(results)
    return Section("variables", "Decision variables", [
        "Hardpoint coordinates are ISO 8855 (x forward, y left, z up), mm. A variable is "
        "active when it ends at one of its bounds.",
        Table("Decision variables: before → after, with bounds",
              ["variable", "unit", "baseline", "optimised", "change", "lower", "upper",
               "bound"], rows, [False, False, True, True, True, True, True, False])]
        + ([alternatives] if alternatives else []))


def targets(results, data) -> Section | None:
    t = results.targets
    if not t:
        return None
    rows, cls = [], []
    for x in t:
        rows.append([x.name, _where(x), _goal(x), fmt(data.baseline_targets.get(x.name)),
                     fmt(x.predicted), fmt(x.verified), x.unit, PASS if x.passed else FAIL,
                     {True: "yes", False: "NO"}.get(
                         x.agrees, x.verification or "not independently verified")])
        cls.append("pass" if x.passed else "fail")
    blocks = [
        "Baseline: the design as given, verified the same way (a target over travel: "
        "at the same stations, reduced the same way). "
        "Predicted: the NLP's value at its optimum (condensed models, the NLP's stations). "
        "Verified: the independent evaluation of the written design (continuation solver "
        "at dense stations, time-domain simulations); a target over travel shows its "
        "worst station. 'Agrees' flags predicted and verified values more than 1 % of "
        "the quantity's scale apart; 'not independently verified': the verification "
        "evaluates the NLP's own expression on the written design, so agreement would "
        "follow by construction; 'checked by the simulation': a bound on a simulation's "
        "result (an event of the handling model, say), which the optimiser does not "
        "hold and no NLP value predicts.",
        Table("Targets: predicted vs verified vs tolerance",
              ["target", "where", "goal", "baseline", "predicted", "verified",
               "unit", "result", "agrees"], rows,
              [False, False, True, True, True, True, False, False, False], cls)]
    blocks += [f"{x.name}: {x.message}" for x in t if x.message]
    blocks += [f"{x.name}: not met at the converged solution; limited by "
               + ", ".join(f"{m.name} ({m.bound}, {fmt(100 * m.share, 3)} %)"
                           for m in x.limited_by) + "."
               for x in t if x.limited_by]
    return Section("targets", "Targets", blocks)


def solver(results) -> Section:
    n = results.solver
    s = Section("solver", "Solver history")
    rows = [["status", status_label(results)], ["message", str(n.message)],
            ["iterations", str(n.iterations)], ["time", f"{fmt(n.time_s, 3)} s"],
            ["objective", fmt(n.objective)], ["starts", str(n.starts)]]
    s.blocks.append(Table("Solver", ["item", "value"], rows, [False, False]))
    for c in results.conflicts or []:
        s.blocks.append(f"Conflict: {c}")
    if n.history:
        s.blocks.append(Figure("solver_history", "IPOPT: objective and infeasibility per "
                               "iteration.", partial(F.solver_history, n.history)))
    return s
