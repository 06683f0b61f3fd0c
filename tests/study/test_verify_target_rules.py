"""A target's pass and agreement (study/verify) on constructed values: each rule checked
by numbers worked out by hand (the bands and windows of the README and DESIGN.md), never
the code against itself."""

import math

import numpy as np
import pytest

from conftest import ROOT
from suspopt.errors import KinematicsError
from suspopt.optimise.quantities import Quantity, QuantityRef, resolve
from suspopt.optimise.targets import Bounds, Curve, target_kind
from suspopt.study.verify import _verify_target

STUDIES = ROOT / "studies"


# -- verify: a target's pass and agreement on constructed values ---------------------------
class Ctx:
    """The verification's value at each station: ``values`` (one per station) or one
    number everywhere."""

    def __init__(self, values):
        self.values = values

    def metric(self, axle, name, z, state):
        if np.ndim(z) == 0:
            return float(np.atleast_1d(self.values)[0])
        v = np.atleast_1d(np.asarray(self.values, float))
        return np.broadcast_to(v, np.shape(z)).copy()


class Failing:
    def metric(self, axle, name, z, state):
        raise KinematicsError("the tie rod cannot reach")


def metric_target(name, kind, stations=(0.0,), **kw):
    ref = resolve(name, ("front",), ("design",))
    z = np.asarray(stations, float)
    return target_kind(kind)(name, ref, z, z, **kw)


def own_target(kind, unit="mm", stations=(0.0,), **qkw):
    """A target on a quantity with a verification of its own (the value of the context)
    and the given relative allowances."""
    fn = lambda ctx, axle, state, z: ctx.metric(None, "", z, state)    # noqa: E731
    q = Quantity("q", unit, "", fn, verify=lambda ctx, a, s, z: fn(ctx, a, s, z), **qkw)
    z = np.asarray(stations, float)

    def make(**kw):
        return target_kind(kind)("q", QuantityRef("q", q, None, ""), z, z, **kw)
    return make


def test_an_equal_target_passes_inside_its_tolerance_and_fails_outside():
    """rc 60 +- 3 mm: 62.9 and 57.1 pass, 63.1 and 56.9 fail (the band is symmetric);
    the reported value over stations is the one farthest from the goal."""
    t = metric_target("front.rc_height_mm", "equal", goal=60.0, tolerance=3.0)
    for v, ok in ((62.9, True), (57.1, True), (63.1, False), (56.9, False), (63.0, True)):
        assert _verify_target(t, Ctx(v), v).passed is ok, v
    t = metric_target("front.rc_height_mm", "equal", stations=(-10, 0, 10), goal=60.0,
                      tolerance=3.0)
    r = _verify_target(t, Ctx([61.0, 58.5, 59.0]), 58.5)
    assert r.value == 58.5 and r.passed and r.range == (58.5, 61.0)
    r = _verify_target(t, Ctx([61.0, 59.0, 63.5]), 63.5)
    assert r.value == 63.5 and not r.passed


def test_an_equal_targets_statistical_spread_widens_its_band():
    """A statistical verification (1 % spread) passes 60 +- (3 + 0.6): 63.5 passes,
    63.7 fails; without the spread 63.5 fails."""
    make = own_target("equal", verify_rel_tol=0.01)
    assert _verify_target(make(goal=60.0, tolerance=3.0), Ctx(63.5), 63.5).passed
    assert not _verify_target(make(goal=60.0, tolerance=3.0), Ctx(63.7), 63.7).passed
    make = own_target("equal")
    assert not _verify_target(make(goal=60.0, tolerance=3.0), Ctx(63.5), 63.5).passed


def test_bounds_hold_over_every_station_to_a_slack_of_1e_6_of_the_scale():
    """[9, 14] deg (scale 1 deg: slack 1e-6 deg): 14 + 5e-7 passes, 14 + 5e-6 fails, and
    one station outside fails the target whichever station it is."""
    t = metric_target("front.kpi_deg", "bounds", lower=9.0, upper=14.0)
    assert _verify_target(t, Ctx(14.0 + 5e-7), 14.0).passed
    assert not _verify_target(t, Ctx(14.0 + 5e-6), 14.0).passed
    assert _verify_target(t, Ctx(9.0 - 5e-7), 9.0).passed
    assert not _verify_target(t, Ctx(9.0 - 5e-6), 9.0).passed
    t = metric_target("front.kpi_deg", "bounds", stations=(-20, 0, 20), lower=9.0,
                      upper=14.0)
    assert _verify_target(t, Ctx([9.5, 11.0, 13.5]), 9.5).passed
    assert not _verify_target(t, Ctx([8.9, 11.0, 13.5]), 8.9).passed
    assert not _verify_target(t, Ctx([9.5, 11.0, 14.1]), 14.1).passed
    # mm: scale 10 mm, slack 1e-5 mm
    r = metric_target("front.rc_height_mm", "bounds", upper=100.0)
    assert _verify_target(r, Ctx(100.0 + 5e-6), 100.0).passed
    assert not _verify_target(r, Ctx(100.0 + 5e-5), 100.0).passed
    lo = metric_target("front.rc_height_mm", "bounds", lower=-50.0)
    assert _verify_target(lo, Ctx(1e6), 1e6).passed          # no upper bound
    assert not _verify_target(lo, Ctx(-50.0 - 5e-5), -50.0).passed


def test_a_statistical_spread_widens_bounds_by_the_bounds_own_size():
    """2 % spread on [100, 200] mm: 98.5 and 203.5 pass, 97.5 and 204.5 fail."""
    make = own_target("bounds", verify_rel_tol=0.02)
    t = make(lower=100.0, upper=200.0)
    for v, ok in ((98.5, True), (203.5, True), (97.5, False), (204.5, False)):
        assert _verify_target(t, Ctx(v), v).passed is ok, v


def test_a_curve_passes_on_its_rms_and_agrees_within_1_percent_of_its_tolerance():
    """Goal 0 at every station, values 0.03, -0.03, 0.03 deg: RMS 0.03 deg. Tolerance
    0.04 passes, 0.02 fails; the prediction agrees within 1 % of the tolerance (0.0004
    deg at 0.04), not of the degree (0.01)."""
    z = np.array([-10.0, 0.0, 10.0])
    ref = resolve("front.toe_deg", ("front",), ("design",))

    def curve(tol):
        return Curve("c", ref, z, z, tolerance=tol,
                          curve=(z, np.zeros(3)))
    ctx = Ctx([0.03, -0.03, 0.03])
    r = _verify_target(curve(0.04), ctx, 0.03)
    assert r.value == pytest.approx(0.03) and r.passed and r.agrees
    assert not _verify_target(curve(0.02), ctx, 0.03).passed
    assert _verify_target(curve(0.04), ctx, 0.0303).agrees is True       # 0.0003 off
    assert _verify_target(curve(0.04), ctx, 0.0305).agrees is False      # 0.0005 off


def test_an_optimised_target_passes_when_prediction_and_verification_agree():
    """minimise/maximise have no band: they pass exactly when the verification agrees
    (1 % of 10 mm = 0.1 mm), and fail without a prediction."""
    for kind in ("minimise", "maximise"):
        t = metric_target("front.rc_height_mm", kind)
        assert _verify_target(t, Ctx(50.0), 50.09).passed
        assert not _verify_target(t, Ctx(50.0), 50.11).passed
        r = _verify_target(t, Ctx(50.0), None)
        assert not r.passed and r.agrees is False and r.message == ""
    # a fuller model's 5 % allowance: 100 against 104 agrees, against 106 not
    make = own_target("minimise", model_rel_tol=0.05)
    assert _verify_target(make(), Ctx(104.0), 100.0).passed
    assert not _verify_target(make(), Ctx(106.0), 100.0).passed


def test_agreement_messages_name_the_difference():
    make = own_target("bounds", model_rel_tol=0.05)
    r = _verify_target(make(lower=0.0, upper=1e3), Ctx(103.0), 100.0)
    assert r.agrees and r.passed
    assert "+3.00 %" in r.message and "within 5 %" in r.message
    r = _verify_target(make(lower=0.0, upper=1e3), Ctx(100.05), 100.0)   # within 0.1 mm
    assert r.agrees and r.message == ""
    r = _verify_target(make(lower=0.0, upper=1e3), Ctx(110.0), 100.0)
    assert r.agrees is False and r.message == "prediction 100 and verification 110 disagree"
    s = own_target("bounds", verify_rel_tol=0.03)(lower=0.0, upper=1e3)
    r = _verify_target(s, Ctx(102.0), 100.0)
    assert r.agrees and r.message == "statistical verification (a random road): within 3 %"


def test_a_verification_that_cannot_solve_or_is_undefined_fails_with_its_reason():
    t = metric_target("front.rc_height_mm", "bounds", lower=0.0, upper=100.0)
    r = _verify_target(t, Failing(), 50.0)
    assert (r.value, r.passed, r.agrees) == (None, False, False)
    assert r.message == "verification could not solve: the tie rod cannot reach"
    t = metric_target("front.rc_height_mm", "bounds", stations=(0, 5), lower=0.0,
                      upper=100.0)
    r = _verify_target(t, Ctx([50.0, math.nan]), 50.0)
    assert (r.value, r.passed, r.agrees) == (None, False, False)
    assert r.message == "undefined at some verification station"


class Travel:
    """A metric linear in travel (1 + 0.1 z), so a value at the wrong station shows."""

    def metric(self, axle, name, z, state):
        return 1.0 + 0.1 * np.asarray(z, float)


def test_a_single_verification_station_is_the_design_position():
    t = metric_target("front.rc_height_mm", "bounds", lower=0.0, upper=10.0)
    assert _verify_target(t, Travel(), 1.0).value == 1.0
    t = metric_target("front.rc_height_mm", "bounds", stations=(-10.0, 10.0), lower=0.0,
                      upper=10.0)
    r = _verify_target(t, Travel(), 0.0)
    assert r.range == (0.0, 2.0) and r.value == 0.0      # nearest to the lower bound


def test_a_restated_verification_still_reports_its_value_and_range():
    fn = lambda ctx, axle, state, z: ctx.metric(None, "", z, state)    # noqa: E731
    q = Quantity("r_mm", "mm", "", fn)
    z = np.array([-5.0, 5.0])
    t = Bounds("r", QuantityRef("r", q, None, ""), z, z, lower=0.0, upper=9.0)
    r = _verify_target(t, Ctx([2.0, 4.0]), 2.0)
    assert (r.value, r.range, r.passed, r.agrees) == (2.0, (2.0, 4.0), True, None)
    assert r.message == "not independently verified: the verification evaluates the NLP's " \
        "own expression on the written file"
