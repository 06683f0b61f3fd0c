"""The quantity registry (optimise/quantities): a pattern registered once, parts and their
reductions, which targets a quantity can hold, the documented unit scales, names resolved
over axles, states and cases, what each quantity needs."""

import math

import numpy as np
import pytest

from conftest import ROOT
from suspopt.errors import InputError
from suspopt.optimise.quantities import (QUANTITIES, Quantity, QuantityRef, register,
                                         resolve)
from suspopt.optimise.targets import KINDS, target_kind

STUDIES = ROOT / "studies"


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
        "N m": 1.0, "mm/s": 1.0, "deg/kN": 0.1, "mm/kN": 1.0, "deg/kN m": 1.0}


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
