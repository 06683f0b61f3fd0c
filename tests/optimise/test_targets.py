"""Target kinds (suspopt.optimise.targets): a new kind is one class.

A throw-away kind, the value at one wheel travel (as MotionSolve's ValueAtG is a value
at one lateral acceleration), is defined here, registered by its ``kind=``, and a small
design problem is solved with it and verified on the written file re-solved; nothing
else in suspopt is told about it.
"""

from dataclasses import dataclass

import casadi as ca
import numpy as np
import pytest

from conftest import ROOT
from suspopt.geometry import load_hardpoints
from suspopt.optimise import nlp
from suspopt.optimise.inputs import Input, InputSet
from suspopt.optimise.numeric import NumericContext
from suspopt.optimise.problem import DesignVariable, Problem
from suspopt.optimise.quantities import Quantity, QuantityRef
from suspopt.optimise.targets import DEFAULT_MARGIN, KINDS, Minimise, Target, target_kind
from suspopt.optimise.transcription import transcription
from suspopt.study.loader import load_study
from suspopt.study.verify import optimised_hardpoints, read_back, verify

HP = ROOT / "hardpoints"
STUDY = f"""[study]
name = "at_travel"
mode = "optimise"
[axle.front]
hardpoints = "{HP / 'minicar_front.toml'}"
[[variables]]
path = "axle.front.hardpoints.lca_front.z"
range = [-25.0, 25.0]
[[variables]]
path = "axle.front.hardpoints.lca_rear.z"
range = [-25.0, 25.0]
[[variables]]
path = "axle.front.hardpoints.uca_front.z"
range = [-25.0, 25.0]
[[variables]]
path = "axle.front.hardpoints.uca_rear.z"
range = [-25.0, 25.0]
[[targets]]
quantity = "front.camber_deg"
over_travel_mm = [-30.0, 30.0]
min = -20.0
"""
AT_MM, RISE, TOL = 15.0, 0.3, 0.05         # camber at 15 mm bump: baseline + 0.3 ± 0.05 deg


@pytest.fixture
def at_travel():
    """The kind, defined and registered for this test, unregistered after it."""

    @dataclass(frozen=True, kw_only=True)
    class AtTravel(Target, kind="at_travel"):
        """goal ± tolerance at one travel ``at_mm`` (interpolated over the stations)."""

        goal: float
        at_mm: float

        @property
        def scale(self):
            return self.tolerance

        def weights(self, z):
            """The linear interpolation at at_mm as weights on the values at ``z``."""
            return np.array([np.interp(self.at_mm, z, e) for e in np.eye(len(z))])

        def parameters(self):
            return (self.goal,)

        def structure(self):
            return super().structure() + (self.at_mm,)

        def nlp(self, v, p, epigraph):
            (goal,) = p
            at = ca.dot(ca.DM(self.weights(self.stations)), v)
            return (at - goal) / self.scale, None

        def band(self):
            return -(1 - DEFAULT_MARGIN), 1 - DEFAULT_MARGIN

        def reduce(self, values, z):
            return float(np.interp(self.at_mm, np.atleast_1d(z), np.atleast_1d(values)))

        def passes(self, v, values, predicted, stat, fuller):
            return abs(v - self.goal) <= self.tolerance * (1 + 1e-9)

        def goal_record(self):
            return [self.goal, self.at_mm]

        @classmethod
        def goal_text(cls, goal, tolerance):
            return f"{goal[0]:g} ± {tolerance:g} at {goal[1]:g} mm"

    yield AtTravel
    del KINDS["at_travel"]


def test_a_new_kind_is_one_class_solved_and_verified(tmp_path, at_travel):
    f = tmp_path / "study.toml"
    f.write_text(STUDY)
    problem = load_study(f).problem()
    base = problem.targets[0]

    def camber_at(values, hp):
        """The camber at exactly AT_MM, the corner re-solved there (continuation)."""
        ctx = NumericContext(problem, values, {"front": hp})
        return float(np.asarray(base.ref.verify(ctx, np.array([AT_MM])), float)[0])
    camber0 = camber_at(problem.values(), load_hardpoints(HP / "minicar_front.toml"))
    goal = camber0 + RISE
    stations = np.union1d(base.stations, [AT_MM])
    t = target_kind("at_travel")("camber at 15 mm", base.ref, stations,
                                 base.verify_stations, goal=goal, at_mm=AT_MM,
                                 tolerance=TOL)
    assert KINDS["at_travel"] is at_travel and t.kind == "at_travel"
    problem.targets = [t]

    r = nlp.solve(problem)
    assert r.status == "optimal"
    assert abs(r.predicted[t.name] - goal) <= TOL
    texts = optimised_hardpoints(problem, r.values)
    verified, _ = verify(problem, r.values, texts, r.predicted, read_back(problem, r.values,
                                                                          texts))
    v = verified[t.name]
    assert v.passed and v.agrees
    # the written file, re-solved at exactly 15 mm of bump: within the band (the
    # baseline was 0.3 deg, six tolerances, away)
    at = camber_at(r.values, read_back(problem, r.values, texts).hardpoints["front"])
    assert abs(at - goal) <= TOL and abs(at - camber0) >= RISE - TOL
    assert v.value == pytest.approx(at, abs=1e-9)
    assert not t.passes(goal + 1.01 * TOL, None, None, 0.0, 0.0)
    assert t.goal_text(t.goal_record(), TOL) == f"{goal:g} ± 0.05 at 15 mm"


def test_each_epigraph_starts_at_its_own_targets_extreme():
    """Two minimax targets on x (mm, scale 10), started at x = 2: the largest of
    [x, -x] at the design alone (one station, two parts) and x - 5 at two stations. Their
    epigraphs start at max(2, -2)/10 = 0.2 and (2 - 5)/10 = -0.3, each its own target's
    (not the second's value in the first's place). The optimum of |x| + (x - 5) on
    [1, 3] is the lower bound, x = 1."""
    plain = lambda ctx, axle, state, z: ctx.input("x") - 5.0                # noqa: E731
    both = lambda ctx, axle, state, z: ca.vertcat(ctx.input("x"), -ctx.input("x"))  # noqa
    largest = Quantity("abs_x", "mm", "", both, parts="largest")
    shifted = Quantity("x_minus_5", "mm", "", plain)
    one, two = np.array([0.0]), np.array([0.0, 1.0])
    problem = Problem(InputSet([Input("x", 2.0, "mm", "")]), {}, ("design",),
                      [DesignVariable("x", 2.0, 1.0, 3.0, "mm")],
                      [Minimise("abs", QuantityRef("abs_x", largest, None, ""), one, one),
                       Minimise("shift", QuantityRef("x_minus_5", shifted, None, ""), two,
                                two)])
    tr = transcription(problem)
    assert tr.x0[-2:] == pytest.approx([0.2, -0.3], abs=1e-12)
    r = nlp.solve(problem)
    assert r.status == "optimal" and r.values["x"] == pytest.approx(1.0, abs=1e-6)
    assert r.predicted == pytest.approx({"abs": 1.0, "shift": -4.0}, abs=1e-6)
