"""One evaluation-context protocol, one factory, one axle naming.

The NLP's context and the numeric one implement the same :class:`Context` (the
verification's also :class:`VerifyContext`); :func:`numeric_context` builds the numeric
one for a design with the corners at its values; the axles are named by
:class:`AxleName`, which reads and writes exactly as the study's strings."""

from __future__ import annotations

import json

import casadi as ca
import numpy as np
import pytest

from conftest import ROOT
from suspopt.axles import AXLES, AxleName
from suspopt.optimise.context import Context, VerifyContext
from suspopt.optimise.numeric import NumericContext, numeric_context
from suspopt.optimise.stations import NlpContext
from suspopt.study.loader import load_study

STUDY = ROOT / "studies" / "minicar_rates.toml"


def test_axle_names_read_and_write_as_the_strings():
    """Equal to, hashed as and formatted as "front"/"rear" (study keys, paths, JSON)."""
    assert AXLES == ("front", "rear") and AXLES[0] is AxleName.FRONT
    assert f"axle.{AxleName.REAR}.tyre_rate_N_per_mm" == "axle.rear.tyre_rate_N_per_mm"
    assert {"front": 1, "rear": 2}[AxleName.REAR] == 2
    assert json.dumps({AxleName.FRONT: AxleName.REAR}) == '{"front": "rear"}'
    assert str(AxleName.FRONT) == "front" and AxleName("rear") is AxleName.REAR
    assert AxleName.FRONT.other is AxleName.REAR and AxleName.REAR.other is AxleName.FRONT


@pytest.fixture(scope="module")
def problem():
    return load_study(STUDY).problem()


def test_both_contexts_implement_the_protocol(problem):
    num = numeric_context(problem)
    nlp = NlpContext(problem, ca.MX.sym("xs", len(problem.variables)))
    assert isinstance(num, Context) and isinstance(num, VerifyContext)
    assert isinstance(nlp, Context) and not isinstance(nlp, VerifyContext)
    # the same quantity, through the protocol, in both: a number and an expression
    path = "axle.front.spring_rate_N_per_mm"
    assert num.input(path) == problem.inputs.get(path).value
    assert isinstance(nlp.input(path), ca.MX)


def test_the_factory_builds_the_design_at_its_values(problem):
    """Defaults: every input at the problem's values and each corner at them (the
    corners the loader built); given values move the corners' points and rates."""
    ctx = numeric_context(problem)
    assert ctx.values == problem.values()
    for axle, am in problem.axles.items():
        hp = ctx.hardpoints[axle]
        for name, point in am.hardpoints.points.items():
            np.testing.assert_array_equal(hp[name], point)
    path = "axle.front.spring_rate_N_per_mm"
    moved = {**problem.values(), path: 2 * problem.values()[path]}
    ctx2 = numeric_context(problem, moved)
    assert ctx2.hardpoints["front"].spring.rate_N_per_mm == pytest.approx(moved[path])
    # given hardpoints are used as they are (the verification's read-back files)
    ctx3 = numeric_context(problem, moved, ctx.hardpoints)
    assert ctx3.hardpoints is ctx.hardpoints and isinstance(ctx3, NumericContext)
