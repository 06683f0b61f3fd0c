"""Where a study input is accepted (study/limits): the study file's own ranges, open ends,
target values against the unit scale, the station count; numbers worked out by hand."""

import math

import pytest

from conftest import ROOT
from suspopt.errors import InputError
from suspopt.optimise.quantities import QUANTITIES, resolve

STUDIES = ROOT / "studies"


# -- limits: where an input is accepted ----------------------------------------------------
@pytest.mark.parametrize("path,unit,domain", [
    # the study file's own ranges (study/schema/), with open ends where it says gt/lt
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
