"""Tests added for the survivors of a mutation run (mutmut 3 over
``optimise/quantities``, ``study/verify``, ``study/limits`` and ``study/sweep_points``
with their fast tests): each checks a rule by numbers worked out by hand (the unit scales,
the bands and windows of the README and DESIGN.md), never the code against itself."""

import math

import numpy as np
import pytest

from conftest import ROOT
from suspopt.errors import InputError, KinematicsError
from suspopt.optimise.quantities import (QUANTITIES, Quantity, QuantityRef, register,
                                         resolve)
from suspopt.optimise.targets import KINDS, Bounds, Curve, target_kind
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


# -- limits: where an input is accepted ----------------------------------------------------
@pytest.mark.parametrize("path,unit,domain", [
    # the study file's own ranges (study/schema.py), with open ends where it says gt/lt
    ("load_states.laden.front_fraction", "-", (0.0, 1.0, True, True)),    # dict entry
    ("adjuster.screw.collar_friction", "-", (0.0, 1.0, False, True)),    # nested model
    ("braking.rolling_radius_mm", "mm", (100.0, 800.0, True, False)),
    ("braking.tyre_C", "-", (1.0, 3.0, True, False)),
    ("load_cases.cornering.ay_g", "g", (-3.0, 3.0, False, False)),       # list entry
    ("axle.front.strut.spring_offset_mm", "mm", (-150.0, 150.0, False, False)),
    ("axle.rear.strut.guide_spacing_mm", "mm", (0.0, 1500.0, True, False)),
    # gt 0 and no upper: 1e6 x the unit's scale (kg m2: 1)
    ("load_states.unladen.roll_inertia_kg_m2", "kg m2", (0.0, 1e6, True, False)),
    # a plausible range inside the field's: mu gt 0, le 2, plausible 0.05..3
    ("braking.mu", "-", (0.05, 2.0, False, False)),
    ("adjuster.screw.diameter_mm", "mm", (1.0, 200.0, False, False)),
    # no field (derived): 1e6 x the scale (mm 10, - 0.1)
    ("axle.front.spring_free_length_mm", "mm", (-1e7, 1e7, False, False)),
    ("braking.mu_min", "-", (-1e5, 1e5, False, False)),
    ("axle.front.hardpoints.uca_outer.z", "mm", (-1e5, 1e5, False, False)),
])
def test_input_domain_is_the_study_files_range(path, unit, domain):
    from suspopt.study.limits import input_domain
    assert input_domain(path, unit)[:4] == domain


def test_a_variable_bound_on_an_open_end_is_refused():
    """front_fraction lies in (0, 1): a variable may reach 0.01 and 0.99, not 0 or 1;
    collar friction in [0, 1): 0 is fine, 1 is not."""
    from suspopt.study.limits import check_variable_bounds
    p = "load_states.design.front_fraction"
    check_variable_bounds(p, "-", 0.01, 0.99, file="s.toml", key="variables[0].range")
    for lo, hi, bad in ((0.0, 0.5, "variables[0].lower"), (0.5, 1.0, "variables[0].upper")):
        with pytest.raises(InputError) as e:
            check_variable_bounds(p, "-", lo, hi, file="s.toml",
                                  key=("variables[0].lower", "variables[0].upper"))
        assert e.value.key == bad and e.value.file == "s.toml"
        assert "outside (0, 1) (the study file's range)" in e.value.reason
    q = "adjuster.screw.collar_friction"
    check_variable_bounds(q, "-", 0.0, 0.5, file="s.toml", key="k")
    with pytest.raises(InputError, match=r"outside \[0, 1\)"):
        check_variable_bounds(q, "-", 0.0, 1.0, file="s.toml", key="k")
    with pytest.raises(InputError, match="would reach nan"):
        check_variable_bounds("axle.front.spring_free_length_mm", "mm", math.nan, 1.0,
                              file="s.toml", key="k")


def test_target_values_against_the_unit_scale():
    """deg: magnitude up to 1e6 deg, tolerance at least 1e-6 deg; N: 1e8 N and 1e-4 N."""
    from types import SimpleNamespace

    from suspopt.study.limits import check_target_values

    def t(**kw):
        return SimpleNamespace(**{**dict(equal=None, min=None, max=None, tolerance=None,
                                         margin=None), **kw})
    kpi = resolve("front.kpi_deg", ("front",), ("design",))
    check_target_values(t(equal=1e6, tolerance=1e-6), kpi, file="s", key="targets[0]")
    with pytest.raises(InputError) as e:
        check_target_values(t(min=-1.01e6), kpi, file="s", key="targets[0]")
    assert e.value.key == "targets[0].min" and "at most 1e+06 deg" in e.value.reason
    with pytest.raises(InputError) as e:
        check_target_values(t(equal=1.0, tolerance=0.9e-6), kpi, file="s", key="targets[3]")
    assert e.value.key == "targets[3].tolerance" and "at least 1e-06 deg" in e.value.reason
    force = [n for n, q in QUANTITIES.items() if q.unit == "N" and "{" not in n][0]
    f = resolve(force, ("front",), ("design",))
    check_target_values(t(max=1e8, tolerance=1e-4), f, file="s", key="k")
    for kw in ({"max": 1.01e8}, {"margin": -1.01e8}, {"tolerance": 0.9e-4}):
        with pytest.raises(InputError):
            check_target_values(t(**kw), f, file="s", key="k")


def test_station_count_is_refused_above_its_limit_only():
    """[0, 100] mm at 0.1 mm: 1001 stations (allowed at 1001); [-30, 30] at 0.05 mm
    1201."""
    from suspopt.study.limits import station_count
    station_count(0.0, 100.0, 0.1, limit=1001, what="NLP", target_key="t", file="f",
                  key="k")
    with pytest.raises(InputError) as e:
        station_count(-30.0, 30.0, 0.05, limit=1001, what="NLP", target_key="targets[2]",
                      file="f", key="solver.station_spacing_mm")
    assert e.value.key == "solver.station_spacing_mm" and e.value.file == "f"
    assert "makes 1.2e+03 NLP stations, more than 1001" in e.value.reason


# -- sweep_points: the points, the columns, the curves, the digest ------------------------
@pytest.fixture(scope="module")
def minicar():
    from suspopt.study.loader import load_study
    return load_study(STUDIES / "minicar_front_kinematics.toml")


def sweep(**kw):
    from suspopt.study.schema import Sweep, SweepParameter
    params = kw.pop("parameters", [dict(path="axle.front.loaded_radius_mm",
                                        values=[250.0, 260.0])])
    return Sweep(parameters=[SweepParameter(**p) for p in params], **kw)


def test_a_grid_runs_the_first_parameter_slowest_and_a_list_side_by_side():
    from suspopt.study.sweep.points import _points
    params = [dict(path="a", values=[1.0, 2.0]), dict(path="b", range=[0.0, 1.0], steps=3)]
    pts = _points(sweep(parameters=params), "s.toml")
    assert pts.tolist() == [[1, 0], [1, 0.5], [1, 1], [2, 0], [2, 0.5], [2, 1]]
    lst = _points(sweep(method="list", parameters=[
        dict(path="a", values=[1.0, 2.0, 3.0]), dict(path="b", values=[7.0, 8.0, 9.0])]), "s")
    assert lst.tolist() == [[1, 7], [2, 8], [3, 9]]


def test_a_latin_hypercube_puts_one_sample_in_each_stratum():
    """LHS of 8 samples over [10, 20] x [-1, 1]: per parameter, each of the 8 equal
    slices of its range holds exactly one sample; the seed fixes the points."""
    from suspopt.study.sweep.points import _points
    sw = sweep(method="lhs", samples=8, seed=3, parameters=[
        dict(path="a", range=[10.0, 20.0]), dict(path="b", range=[-1.0, 1.0])])
    pts = _points(sw, "s")
    assert pts.shape == (8, 2)
    for col, (lo, hi) in zip(pts.T, ((10.0, 20.0), (-1.0, 1.0))):
        assert sorted(np.floor((col - lo) / (hi - lo) * 8).astype(int)) == list(range(8))
    assert np.array_equal(_points(sw, "s"), pts)
    other = sweep(method="lhs", samples=8, seed=4, parameters=[
        dict(path="a", range=[10.0, 20.0]), dict(path="b", range=[-1.0, 1.0])])
    assert not np.array_equal(_points(other, "s"), pts)


def test_a_grid_of_more_than_a_million_points_is_refused_a_million_is_not():
    from suspopt.study.sweep.points import _points
    big = [dict(path="a", range=[0.0, 1.0], steps=1001), dict(path="b", range=[0.0, 1.0],
                                                              steps=1000)]
    with pytest.raises(InputError) as e:
        _points(sweep(parameters=big), "s.toml")
    assert (e.value.file, e.value.key) == ("s.toml", "sweep.parameters")
    assert e.value.reason == "the grid has 1001000 points, more than 1000000"
    ok = [dict(path="a", range=[0.0, 1.0], steps=1000), dict(path="b", range=[0.0, 1.0],
                                                             steps=1000)]
    assert _points(sweep(parameters=ok), "s.toml").shape == (1_000_000, 2)


def test_cli_params_parse_and_refuse_with_one_line():
    from suspopt.study.sweep.points import parse_cli_param
    p = parse_cli_param("axle.front.loaded_radius_mm=250:270:5")
    assert (p.path, list(p.range), p.steps, p.values) == \
        ("axle.front.loaded_radius_mm", [250.0, 270.0], 5, None)
    p = parse_cli_param(" vehicle.wheelbase_mm =2500,2600,,2700")
    assert p.path == "vehicle.wheelbase_mm" and p.values == [2500.0, 2600.0, 2700.0]
    for text in ("=1,2", "x=", "x", "a=b=1"):
        with pytest.raises(InputError) as e:
            parse_cli_param(text)
        assert e.value.key == "param" and e.value.reason.startswith(f"--param {text!r}: ")
    # pydantic's message, not the help URL its text ends with
    with pytest.raises(InputError) as e:
        parse_cli_param("x=1:2:1")
    assert e.value.key == "param"
    assert e.value.reason == "--param 'x=1:2:1': Input should be greater than or equal to 2"
    with pytest.raises(InputError) as e:
        parse_cli_param("x=3:2:4")
    assert e.value.reason == "--param 'x=3:2:4': range [3.0, 2.0] must be [low, high]"
    with pytest.raises(InputError) as e:                 # not a number: float's message
        parse_cli_param("x=1:b:3")
    assert e.value.reason == "--param 'x=1:b:3': could not convert string to float: 'b'"


def test_command_line_overrides_replace_the_files_sweep(minicar):
    from suspopt.study.sweep.points import make_plan
    base = sweep(parameters=[dict(path="axle.front.loaded_radius_mm", range=[250.0, 270.0],
                                  steps=3)])
    plan = make_plan(minicar, base)
    assert (plan.mode, plan.method, plan.n) == ("analyse", "grid", 3)
    plan = make_plan(minicar, base, method="lhs", samples=5, seed=2)
    assert (plan.method, plan.n, plan.seed) == ("lhs", 5, 2)
    plan = make_plan(minicar, base, mode="optimise")
    assert plan.mode == "optimise"
    with pytest.raises(InputError) as e:
        make_plan(minicar, base, method="lhs", samples=0)
    assert e.value.key == "sweep" and e.value.file == minicar.file
    assert e.value.reason == "Input should be greater than or equal to 1"
    with pytest.raises(InputError) as e:              # a model validator's message
        make_plan(minicar, base, method="lhs")
    assert e.value.reason == 'method = "lhs" needs samples'


def test_travel_and_digest(minicar):
    """No travel_mm: no curve stations; [-30, 30] at 7 stations every 10 mm. The digest
    ignores the file's path and the batching, not the seed or a point."""
    import dataclasses

    from suspopt.study.sweep.points import make_plan
    plan = make_plan(minicar, sweep())
    assert plan.travel().shape == (0,) and plan.curves == ()
    curved = make_plan(minicar, sweep(travel_mm=[-30.0, 30.0], stations=7))
    assert curved.travel().tolist() == [-30, -20, -10, 0, 10, 20, 30]
    d = plan.digest()
    assert dataclasses.replace(plan, study_file="elsewhere.toml", batch=7).digest() == d
    assert dataclasses.replace(plan, seed=1).digest() != d
    assert dataclasses.replace(plan, mode="optimise").digest() != d
    pts = plan.points.copy()
    pts[1, 0] = 261.0
    assert dataclasses.replace(plan, points=pts).digest() != d
    assert curved.digest() != d


def test_default_columns_are_the_studys_quantities_less_the_time_domain_ones():
    """The full vehicle's defaults: state-dependent quantities (the roll gradient at the
    unladen design state, braking, ride rates) and the weighted RMS; not the ride
    frequencies (analysis outputs); the kinematics-only minicar has no braking column."""
    from suspopt.study.loader import load_study
    from suspopt.study.sweep.points import make_plan
    fv = load_study(STUDIES / "full_vehicle.toml")
    cols = make_plan(fv, sweep(parameters=[dict(path="vehicle.wheelbase_mm",
                                                values=[2500.0])])).quantities
    for name in ("roll_gradient_deg_per_g", "braking.distance_m", "front.ride_rate_N_per_mm",
                 "rear.rc_height_mm", "ride.weighted_rms_m_s2"):
        assert name in cols, name
    for name in ("ride.heave_frequency_hz", "ride.pitch_frequency_hz",
                 "ride.roll_frequency_hz", "ride.bump_peak_accel_m_s2"):
        assert name not in cols, name


def test_explicit_columns_and_curves_are_checked(minicar):
    from suspopt.study.sweep.points import make_plan
    cols = make_plan(minicar, sweep(quantities=["front.kpi_deg", "front.rc_height_mm"]))
    assert cols.quantities == ("front.kpi_deg", "front.rc_height_mm")
    assert all(not c.startswith("braking.") for c in make_plan(minicar, sweep()).quantities)
    assert "front.rc_height_mm" in make_plan(minicar, sweep()).quantities
    cases = [
        (dict(quantities=["front.kpi_deg", "braking.distance_m"]), "sweep.quantities[1]",
         "'braking.distance_m' needs "),
        (dict(quantities=["front.kpi_dg"]), "sweep.quantities[0]", "unknown quantity"),
        (dict(curves=["front.camber_deg"]), "sweep.curves", "curves need travel_mm = [a, b]"),
        (dict(travel_mm=[-10.0, 10.0], curves=["front.camber_deg", "rear.camber_deg"]),
         "sweep.curves[1]", "'rear.camber_deg' is not <axle>.<kinematic metric> of this "
         "study"),
        (dict(travel_mm=[-10.0, 10.0], curves=["front.camber"]), "sweep.curves[0]",
         "'front.camber' is not"),
    ]
    for kw, key, reason in cases:
        with pytest.raises(InputError) as e:
            make_plan(minicar, sweep(**kw))
        assert (e.value.file, e.value.key) == (minicar.file, key), kw
        assert e.value.reason.startswith(reason), e.value.reason
    plan = make_plan(minicar, sweep(travel_mm=[-10.0, 10.0]))
    assert plan.curves == ("front.camber_deg", "front.toe_deg", "front.rc_height_mm")
    plan = make_plan(minicar, sweep(travel_mm=[-10.0, 10.0], curves=["front.kpi_deg"]))
    assert plan.curves == ("front.kpi_deg",)


def test_a_time_domain_output_is_no_sweep_column():
    from suspopt.study.loader import load_study
    from suspopt.study.sweep.points import make_plan
    fv = load_study(STUDIES / "full_vehicle.toml")
    with pytest.raises(InputError) as e:
        make_plan(fv, sweep(parameters=[dict(path="vehicle.wheelbase_mm", values=[2500.0])],
                            quantities=["braking.distance_m", "ride.heave_frequency_hz"]))
    assert (e.value.file, e.value.key) == (fv.file, "sweep.quantities[1]")
    assert e.value.reason == "'ride.heave_frequency_hz' is a time-domain analysis output, " \
        "not kept by a sweep"


def test_a_point_study_keeps_units_and_descriptions_and_drops_the_alternatives(minicar):
    from suspopt.study.sweep.points import point_study
    s = point_study(minicar, ("axle.front.loaded_radius_mm",), [255.0])
    new, old = s.inputs.get("axle.front.loaded_radius_mm"), \
        minicar.inputs.get("axle.front.loaded_radius_mm")
    assert new.value == 255.0 and old.value != 255.0
    assert (new.unit, new.description) == (old.unit, old.description) == \
        ("mm", old.description) and old.description
    assert s.choices == []


# -- quantities ----------------------------------------------------------------------------
def test_a_pattern_registered_twice_is_refused():
    q = Quantity("test.mutation_probe_mm", "mm", "", lambda ctx, a, s, z: 0.0)
    try:
        assert register(q) is q and QUANTITIES["test.mutation_probe_mm"] is q
        with pytest.raises(ValueError, match="'test.mutation_probe_mm' registered twice"):
            register(Quantity("test.mutation_probe_mm", "mm", "", lambda c, a, s, z: 1.0))
        assert QUANTITIES["test.mutation_probe_mm"] is q
    finally:
        QUANTITIES.pop("test.mutation_probe_mm", None)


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


def test_parts_report_their_largest_or_smallest_and_the_nlp_sees_them_all():
    """A quantity of parts: fn gives per part (rows) and station (columns), here
    [[1, 5], [3, 4]] + state offset; the reported largest is [3, 5], smallest [1, 4]."""
    def fn(ctx, axle, state, z, *case):
        base = np.array([[1.0, 5.0], [3.0, 4.0]]) + (10.0 if state == "laden" else 0.0)
        return base + (100.0 if case else 0.0) + 1000.0 * np.max(np.abs(z))
    z = np.array([0.0, 0.0])
    big = QuantityRef("x", Quantity("x", "N", "", fn, parts="largest"), "front", "laden")
    small = QuantityRef("x", Quantity("x", "N", "", fn, parts="smallest"), None, "")
    case = QuantityRef("x", Quantity("x.{case}", "N", "", fn, parts="largest"), None, "",
                       "cornering")
    assert big.condensed(None, z).tolist() == [13.0, 15.0]
    assert big.verify(None, z).tolist() == [13.0, 15.0]
    assert big.evaluate(None, z).tolist() == [[11.0, 15.0], [13.0, 14.0]]
    assert small.condensed(None, z).tolist() == [1.0, 4.0]
    assert small.verify(None).tolist() == [1.0, 4.0]                  # z = 0 by default
    assert small.condensed(None).tolist() == [1.0, 4.0]
    assert case.condensed(None, z).tolist() == [103.0, 105.0]
    assert case.verify(None, z).tolist() == [103.0, 105.0]
    plain = QuantityRef("y", Quantity("y", "N", "", lambda c, a, s, z: 7.0 + z), None, "")
    assert plain.condensed(None) == 7.0 and plain.verify(None) == 7.0


def test_which_targets_a_quantity_of_parts_can_hold():
    """The largest part can be minimised or capped, the smallest maximised or floored."""
    f = lambda c, a, s, z: 0.0                       # noqa: E731
    big = Quantity("a", "N", "", f, parts="largest")
    small = Quantity("b", "N", "", f, parts="smallest")
    plain = Quantity("c", "N", "", f)
    def holds(q, kind, lower, upper):
        return target_kind(kind).holds(q.parts, lower, upper)
    assert holds(big, "minimise", None, None) and holds(big, "bounds", None, 5.0)
    assert not holds(big, "bounds", 1.0, None) and not holds(big, "maximise", None, None)
    assert not holds(big, "bounds", 1.0, 5.0) and not holds(big, "equal", None, None)
    assert small.parts == "smallest" and holds(small, "maximise", None, None)
    assert holds(small, "bounds", 1.0, None)
    assert not holds(small, "bounds", None, 5.0) and not holds(small, "minimise", None, None)
    assert all(holds(plain, k, 1.0, 5.0) for k in KINDS)
    assert (big.scale, plain.per_axle) == (100.0, False)
    assert Quantity("{axle}.d", "deg", "", f).scale == 1.0
    assert Quantity("e", "furlong", "", f).scale == 1.0            # not in the table


def test_unit_scales_are_the_documented_nominal_sizes():
    """README/DESIGN: a target is scaled by its unit's nominal size; the agreement window
    (1 %) and the bound slack follow from it, so each is checked as written there."""
    from suspopt.optimise.quantities import UNIT_SCALE
    assert UNIT_SCALE == {
        "mm": 10.0, "deg": 1.0, "deg/mm": 0.01, "deg/deg": 0.1, "%": 10.0, "-": 0.1,
        "1/mm": 1e-4, "N/mm": 10.0, "N": 100.0, "m": 1.0, "Hz": 0.1, "s": 0.1,
        "deg/g": 0.5, "N m/deg": 100.0, "A": 1.0, "W": 10.0, "J": 10.0, "m/s2": 0.1,
        "N m": 1.0, "mm/s": 1.0}


def test_resolve_names_axles_states_and_cases():
    from suspopt.optimise.quantities import names
    axles, states = ("front", "rear"), ("unladen", "laden")
    r = resolve("rear.rc_height_mm@laden", axles, states)
    assert (r.axle, r.state, r.case, r.quantity.pattern) == \
        ("rear", "laden", None, "{axle}.rc_height_mm")
    r = resolve("roll_gradient_deg_per_g", axles, states)
    assert (r.axle, r.state, r.quantity.pattern) == (None, "", "roll_gradient_deg_per_g")
    r = resolve("front.strut_side_load_N.cornering.outer@laden", axles, states)
    assert (r.axle, r.state, r.case, r.quantity.pattern) == \
        ("front", "laden", "cornering.outer", "{axle}.strut_side_load_N.{case}")
    r = resolve("front.strut_side_load_N", axles, states)             # not a case
    assert (r.case, r.quantity.pattern) == (None, "{axle}.strut_side_load_N")
    refused = [
        ("front.rc_height_mm@track", r"unknown load state 'track' in "
         r"'front.rc_height_mm@track' \(the study has unladen, laden\)"),
        ("middle.rc_height_mm", r"unknown quantity 'middle.rc_height_mm'"),
        ("front.strut_side_load_N.", r"unknown quantity"),
        ("front.rc_heigth_mm", r"did you mean 'front.rc_height_mm'\?"),
        ("qqqqqqqq", r"see `suspopt check --quantities`"),
    ]
    for name, pattern in refused:
        with pytest.raises(InputError, match=pattern) as e:
            resolve(name, axles, states, file="s.toml", key="targets[0].quantity")
        assert (e.value.file, e.value.key) == ("s.toml", "targets[0].quantity")
    for name in ("rear.rc_height_mm", "rear.strut_side_load_N.cornering"):
        with pytest.raises(InputError, match="names the rear axle, which the study does "
                           "not have") as e:
            resolve(name, ("front",), states, file="s.toml", key="k")
        assert e.value.key == "k"
    with pytest.raises(InputError, match=r"\(the study has no load states\)"):
        resolve("front.rc_height_mm@x", axles, ())
    listed = names(("front",))
    assert "front.rc_height_mm" in listed and "rear.rc_height_mm" not in listed
    assert "roll_gradient_deg_per_g" in listed and "front.strut_side_load_N.<case>" in listed


def test_needs_and_cases_follow_the_given_inputs():
    """A quantity needing inputs is listed only when they are given and finite; a
    pattern needs one finite match; each load case (and the inner and outer wheel of one
    with ay != 0) fills {case}."""
    from suspopt.optimise.quantities import _given, names
    vals = {"load_cases.a.ax_g": math.nan, "load_cases.b.ax_g": 0.3, "x": 1.0, "y": math.nan}
    assert _given("load_cases.*.ax_g", vals) and _given("x", vals)
    assert not _given("y", vals) and not _given("z", vals)
    assert not _given("load_cases.*.ay_g", vals)
    assert not _given("load_cases.*.ax_g", {"load_cases.a.ax_g": math.nan})
    q = Quantity("n", "N", "", lambda c, a, s, z: 0.0, needs=lambda axle, state: [
        f"load_states.{state}.mass_kg", "x"])
    ref = QuantityRef("n", q, None, "")
    assert ref.missing({"x": 1.0}, ("unladen",)) == ["load_states.unladen.mass_kg"]
    assert ref.missing({"x": 1.0, "load_states.unladen.mass_kg": 900.0}, ("unladen",)) == []
    at = QuantityRef("n@laden", q, None, "laden")
    assert at.missing({"x": 1.0, "load_states.unladen.mass_kg": 900.0},
                      ("unladen", "laden")) == ["load_states.laden.mass_kg"]
    assert QuantityRef("p", Quantity("p", "N", "", q.fn), None, "").missing({}, ("",)) == []
    from suspopt.study.loader import load_study
    fv = load_study(STUDIES / "full_vehicle.toml")
    p = fv.problem()
    given = {i.path: i.value for i in p.inputs}
    cases = [n for n in names(("front",), given, p.states)
             if n.startswith("front.strut_side_load_N.")]
    want = []
    for c in ("static", "braking", "cornering", "brake_in_turn", "bump"):
        want.append(c)
        if given[f"load_cases.{c}.ay_g"] != 0.0:
            want += [f"{c}.inner", f"{c}.outer"]
    assert cases == [f"front.strut_side_load_N.{c}" for c in want]
    assert len(want) > 5                                  # some case turns


def test_a_plans_refusals_name_the_file_and_the_key(minicar):
    from suspopt.study.sweep.points import goal_target, make_plan, point_study
    # the first target's goal can be swept (index 0 is a target, not "none found")
    g = "targets.front.camber_gain_deg_per_mm.equal"
    assert goal_target(minicar, g) == (0, "equal")
    assert goal_target(minicar, "targets.roll-centre migration.max") == (2, "max")
    assert goal_target(minicar, "targets.nope.min") == (-1, "min")
    assert goal_target(minicar, "targets.front.kpi_deg.tolerance") is None
    plan = make_plan(minicar, sweep(mode="optimise", parameters=[dict(path=g, values=[
        -0.06, -0.04])]))
    assert plan.paths == (g,) and plan.units == {g: "deg/mm"}
    s = point_study(minicar, plan.paths, [-0.06])
    assert s.spec.targets[0].equal == -0.06 and minicar.spec.targets[0].equal == -0.05
    rr = "axle.front.loaded_radius_mm"
    cases = [
        (dict(parameters=[]), "sweep.parameters",
         "nothing to sweep: give [[sweep.parameters]] or --param"),
        (dict(parameters=[dict(path=rr, values=[1.0]), dict(path=rr, values=[2.0])]),
         "sweep.parameters[1].path", f"{rr!r} is swept twice"),
        (dict(mode="optimise", parameters=[dict(path="targets.nope.min", values=[1.0])]),
         "sweep.parameters[0].path", "no target named 'nope' (the study's targets: "
         "'front.camber_gain_deg_per_mm', 'front.rc_height_mm', 'roll-centre migration'"),
        (dict(parameters=[dict(path=g, values=[1.0])]), "sweep.parameters[0].path",
         'a target\'s goal is swept in mode = "optimise" only (an analysis has no targets '
         'to meet)'),
        (dict(mode="optimise", parameters=[dict(path="targets.front.kpi_deg.min",
                                                values=[1.0])]),
         "sweep.parameters[0].path", "target 'front.kpi_deg' has no min to sweep"),
        (dict(mode="optimise", parameters=[dict(path="axle.front.hardpoints.lca_front.z",
                                                values=[1.0])]),
         "sweep.parameters[0].path", "'axle.front.hardpoints.lca_front.z' is a decision "
         "variable of the study: the optimiser moves it"),
        (dict(pareto=["front.kpi_deg", "-solver.objective"]), "sweep.pareto[1]",
         "'solver.objective' is not one of the sweep's columns"),
        (dict(mode="optimise", travel_mm=[-10.0, 10.0]), "sweep.travel_mm",
         'travel_mm (the curves) is for mode = "analyse"'),
    ]
    for kw, key, reason in cases:
        with pytest.raises(InputError) as e:
            make_plan(minicar, sweep(**kw))
        assert (e.value.file, e.value.key) == (minicar.file, key), kw
        assert e.value.reason.startswith(reason), e.value.reason
    ok = make_plan(minicar, sweep(mode="optimise", pareto=["front.kpi_deg",
                                                           "-solver.objective"]))
    assert ok.pareto == ("front.kpi_deg", "-solver.objective")


def test_a_point_of_a_study_with_alternatives_is_one_study():
    """A sweep point is the study at those values: not its [[choose]] alternatives."""
    from suspopt.study.loader import load_study
    from suspopt.study.sweep.points import point_study
    s = load_study(STUDIES / "height_adjuster.toml")
    assert len(s.choices) > 1
    p = point_study(s, ("axle.front.hardpoints.lca_front.x",), [1.0])
    assert p.choices == [] and p.inputs.get("axle.front.hardpoints.lca_front.x").value == 1.0


def test_a_column_missing_its_inputs_lists_them(minicar):
    import re

    from suspopt.study.sweep.points import make_plan
    with pytest.raises(InputError) as e:
        make_plan(minicar, sweep(quantities=["braking.distance_m"]))
    assert re.fullmatch(r"'braking\.distance_m' needs [\w.*]+(, [\w.*]+)+", e.value.reason)


def test_a_restated_verification_still_reports_its_value_and_range():
    fn = lambda ctx, axle, state, z: ctx.metric(None, "", z, state)    # noqa: E731
    q = Quantity("r_mm", "mm", "", fn)
    z = np.array([-5.0, 5.0])
    t = Bounds("r", QuantityRef("r", q, None, ""), z, z, lower=0.0, upper=9.0)
    r = _verify_target(t, Ctx([2.0, 4.0]), 2.0)
    assert (r.value, r.range, r.passed, r.agrees) == (2.0, (2.0, 4.0), True, None)
    assert r.message == "not independently verified: the verification evaluates the NLP's " \
        "own expression on the written file"
