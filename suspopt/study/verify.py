"""Verification: the optimised design is written out, read back, and re-solved.

Each axle's optimised hardpoint file is serialised exactly as it will be written, parsed
back into a fresh hardpoint set, and the continuation solver re-solves it over each
target's dense verification stations. A target's ``verified`` value and ``pass`` come
from that, never from the NLP.

A quantity whose verification restates the NLP's own expression
(:attr:`~suspopt.optimise.quantities.Quantity.verified_independently` false) cannot
disagree with it: its targets' ``agrees`` is None, "not independently verified".
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import KinematicsError
from ..geometry.io import hardpoints_from_toml, hardpoints_toml
from ..optimise.numeric import NumericContext, numeric_context
from ..optimise.problem import Problem
from ..optimise.quantities import names, resolve
from ..optimise.targets import AGREEMENT, Target

NOT_INDEPENDENT = "not independently verified"
SIMULATION = "checked by the simulation"
CHECKED = SIMULATION + " (an analysis output: no NLP expression to agree with)"


@dataclass
class Verified:
    value: float | None
    passed: bool
    agrees: bool | None           # None: not independently verified (see the module)
    message: str = ""
    range: tuple[float, float] | None = None      # min and max over the stations



def optimised_hardpoints(problem: Problem, values) -> dict[str, str]:
    """Per axle, the text of its optimised hardpoint file (design load state)."""
    return {a: hardpoints_toml(am.hardpoints_at(values, problem.states[0]))
            for a, am in problem.axles.items()}


def read_back(problem: Problem, values, texts: dict[str, str]) -> NumericContext:
    """The numeric context on the optimised files as written and parsed back."""
    hps = {a: hardpoints_from_toml(t, f"{a}_optimised.toml") for a, t in texts.items()}
    return numeric_context(problem, values, hps)


def verify(problem: Problem, values, texts: dict[str, str], predicted: dict[str, float],
           ctx: NumericContext | None = None
           ) -> tuple[dict[str, Verified], dict[str, float | None]]:
    """Verify every target on the read-back files; also every quantity at design, by
    its verification model. ``ctx``: the read-back context to use (its simulations are
    kept for the report)."""
    ctx = ctx or read_back(problem, values, texts)
    out = {t.name: _verify_target(t, ctx, predicted.get(t.name))
           for t in problem.targets + problem.checks}
    return out, design_quantities(problem, ctx, "verify")


def design_quantities(problem: Problem, ctx: NumericContext, model: str = "verify"
                      ) -> dict[str, float | None]:
    """Every quantity the study can evaluate, at design, on ``ctx``: by its
    verification model (``model="verify"``: results.json's ``quantities``) or by the
    condensed formula the NLP and the sweeps use (``"condensed"``:
    ``predicted_quantities``). None where it is undefined."""
    out = {}
    given = {i.path: i.value for i in problem.inputs}
    for name in names(tuple(problem.axles), given, problem.states):
        ref = resolve(name, tuple(problem.axles), problem.states)
        try:
            v = np.asarray(getattr(ref, model)(ctx, 0.0), float).ravel()
        except KinematicsError:
            v = np.array([math.nan])
        # one number per name (a quantity still giving one per load state: undefined)
        out[name] = float(v[0]) if v.size == 1 and math.isfinite(v[0]) else None
    return out


def target_values(t: Target, ctx) -> np.ndarray:
    """A target's values at its verification stations on ``ctx``, by its quantity's
    verification model (the report's baseline is judged by this too)."""
    zs = t.verify_stations
    return np.asarray(t.ref.verify(ctx, zs if len(zs) > 1 else 0.0), float).ravel()


def _verify_target(t: Target, ctx, predicted) -> Verified:
    zs = t.verify_stations
    try:
        vals = target_values(t, ctx)
    except KinematicsError as err:
        return Verified(None, False, False, f"verification could not solve: {err.reason}")
    if not np.all(np.isfinite(vals)):
        return Verified(None, False, False, "undefined at some verification station")
    v = t.reduce(vals, zs)
    scale = t.ref.quantity.scale
    stat = t.ref.quantity.verify_rel_tol      # a statistical verification's own spread
    fuller = t.ref.quantity.model_rel_tol     # a fuller verification model's allowance
    passed = t.passes(v, vals, predicted, stat, fuller)
    if not t.ref.quantity.target:          # a bound on a simulation's result
        return Verified(v, bool(passed), None, CHECKED, (float(vals.min()), float(vals.max())))
    agrees = t.agrees(v, predicted, stat + fuller)
    msg = "" if agrees else (f"prediction {predicted:.6g} and verification {v:.6g} "
                             "disagree" if predicted is not None else "")
    if stat and agrees:
        msg = f"statistical verification (a random road): within {100 * stat:g} %"
    elif fuller and agrees and abs(v - predicted) > AGREEMENT * scale:
        msg = (f"the fuller verification model differs by {100 * (v / predicted - 1):+.2f} % "
               f"(agreement within {100 * fuller:g} %)")
    if not t.ref.quantity.verified_independently:
        # the NLP's own expression on the written file: its agreement follows by
        # construction and proves nothing (None); a disagreement still says something
        msg = "; ".join(m for m in (NOT_INDEPENDENT + ": the verification evaluates the "
                                    "NLP's own expression on the written file", msg) if m)
        return Verified(v, bool(passed), None if agrees else False, msg,
                        (float(vals.min()), float(vals.max())))
    return Verified(v, bool(passed), bool(agrees), msg, (float(vals.min()), float(vals.max())))
