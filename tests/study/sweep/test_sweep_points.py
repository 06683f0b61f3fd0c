"""A sweep's points (study/sweep/points): grids and Latin hypercubes, command-line
parameters, columns and curves, the digest, point studies and a plan's refusals."""


import numpy as np
import pytest

from conftest import ROOT
from suspopt.errors import InputError

STUDIES = ROOT / "studies"


# -- sweep_points: the points, the columns, the curves, the digest ------------------------
@pytest.fixture(scope="module")
def minicar():
    from suspopt.study.loader import load_study
    return load_study(STUDIES / "minicar_front_kinematics.toml")


def sweep(**kw):
    from suspopt.study.schema.sweep import Sweep, SweepParameter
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
    assert plan.paths == (g,) and plan.units[g] == "deg/mm"
    # and each quantity column's unit, for the plots' labels
    assert plan.units["front.bump_steer_deg_per_mm"] == "deg/mm"
    assert plan.units["front.anti_dive_pct"] == "%"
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


def test_axis_labels_read_the_name_without_its_unit_suffix():
    """The sweep plots' labels (issue 22: they showed ride.weighted_rms_m_s2 and
    roll_gradient_deg_per_g@laden): words, the load state, the unit."""
    from suspopt.study.sweep.plots import axis_label
    assert axis_label("roll_gradient_deg_per_g@laden", "deg/g") == "roll gradient (laden) [deg/g]"
    assert axis_label("ride.weighted_rms_m_s2", "m/s2") == "ride weighted rms [m/s2]"
    assert axis_label("axle.front.arb_N_m_per_deg", "N m/deg") == "front arb [N m/deg]"
    assert axis_label("handling.yaw_rate_gain_per_s", "1/s") == "handling yaw rate gain [1/s]"
    assert axis_label("solver.objective", "") == "solver objective"
    assert axis_label("targets.front.rc_height_mm.equal", "mm") == \
        "front rc height, target equal [mm]"
