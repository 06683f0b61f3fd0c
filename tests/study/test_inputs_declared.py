"""Issue 19, "each input declared once": a study input is one field of the schema
(suspopt/study/schema/), and the registry, the plausibility check, the variable bounds,
the corner model's parameter sources and the path builder follow from it."""

from __future__ import annotations

import ast
import textwrap
from pathlib import Path
from typing import Annotated, Literal

import numpy as np
import pytest
from pydantic import Field

from conftest import DATA, ROOT
from suspopt.errors import InputError
from suspopt.optimise.paths import paths
from suspopt.validation import InputMeta



def test_a_new_input_kind_is_one_field(tmp_path, monkeypatch):
    """A throw-away bushing rate, declared as one field of a subclassed [axle] table:
    it is an input with its unit and description, its plausible range refuses a typo
    and bounds a variable, and a variable can name it."""
    from suspopt.study import loader, registry
    from suspopt.study.limits import input_domain
    from suspopt.study.schema.axle import AxleData
    from suspopt.study.schema.study import StudyFile

    class BushedAxle(AxleData):
        bushing_radial_N_per_mm: Annotated[float | None, InputMeta(
            "N/mm", "lower arm front bushing radial rate",
            plausible=(50.0, 50000.0, "a bushing radial rate (N/mm)"))] = Field(None)

    class BushedStudy(StudyFile):
        axle: dict[Literal["front", "rear"], BushedAxle] = Field(default_factory=dict)

    monkeypatch.setattr(loader, "StudyFile", BushedStudy)
    monkeypatch.setattr(registry, "StudyFile", BushedStudy)
    registry.patterns.cache_clear()
    try:
        path = paths.axle("front").bushing_radial_N_per_mm
        assert path == "axle.front.bushing_radial_N_per_mm"
        assert input_domain(path, "N/mm")[:2] == (50.0, 50000.0)
        study = tmp_path / "s.toml"

        def write(rate, variable=True):
            study.write_text(textwrap.dedent(f"""\
                [study]
                name = "bushed"
                [axle.front]
                hardpoints = "{ROOT / 'hardpoints' / 'minicar_front.toml'}"
                bushing_radial_N_per_mm = {rate}
                """) + (textwrap.dedent(f"""\
                [[variables]]
                path = "{path}"
                range = [-100.0, 100.0]
                """) if variable else ""))
            return loader.load_study(study)

        s = write(1200.0)
        inp = s.inputs.get(path)
        assert (inp.value, inp.unit, inp.description) == \
            (1200.0, "N/mm", "lower arm front bushing radial rate")
        var, = s.problem().variables
        assert (var.path, var.lower, var.upper, var.unit) == (path, 1100.0, 1300.0, "N/mm")
        with pytest.raises(InputError) as e:          # N/m for N/mm: the range says so
            write(1.2e6, variable=False)
        assert e.value.key == "axle.front.bushing_radial_N_per_mm"
        assert "not plausible for a bushing radial rate" in e.value.reason
        with pytest.raises(InputError) as e:          # the variable would leave the range
            s2 = write(100.0)
            s2.problem()
        assert "outside [50, 50000]" in e.value.reason
    finally:
        registry.patterns.cache_clear()


def _old_listing(name: str) -> set[str]:
    """``suspopt check --inputs`` of a study as the hand-written catalogue made it
    (loader._inputs before issue 19), one line per input."""
    return set((DATA / "inputs" / f"{name}.tsv").read_text().splitlines())


@pytest.mark.parametrize("name", ["full_vehicle", "height_adjuster", "minicar_brakes",
                                  "sedan_macpherson_sideload"])
def test_generated_inputs_are_the_hand_written_catalogues(name, capsys):
    """Path, value, unit and description of every input, as the 170-line catalogue
    that the declarations replace listed them (order aside)."""
    from suspopt.cli.main import main

    assert main(["check", str(ROOT / "studies" / f"{name}.toml"), "--inputs"]) == 0
    assert set(capsys.readouterr().out.splitlines()) == _old_listing(name)


def _built_paths():
    """Every path the package builds with ``paths`` from names alone (attribute
    chains; a computed key ``[k]`` is checked where it is used), as a pattern."""
    out = []
    for file in (ROOT / "suspopt").rglob("*.py"):
        tree = ast.parse(file.read_text())
        parents = {c: p for p in ast.walk(tree) for c in ast.iter_child_nodes(p)}
        for node in ast.walk(tree):
            if not (isinstance(node, ast.Name) and node.id == "paths"):
                continue
            parts, cur = ["paths"], node
            while isinstance(parents.get(cur), (ast.Attribute, ast.Call)):
                up = parents[cur]
                if isinstance(up, ast.Attribute):
                    parts.append(up.attr)
                elif up.func is cur:
                    parts.append("()")
                else:
                    break
                cur = up
            if len(parts) > 1 and not isinstance(parents.get(cur), ast.Subscript):
                out.append((file.relative_to(ROOT), node.lineno, parts[1:]))
    return out


TABLES = ("strut", "his", "bar", "bump", "seat", "screw", "motor", "limits", "tyre")


def test_every_path_the_package_builds_is_declared():
    from suspopt.study.registry import patterns

    keyed = {"axle": "axle.*", "load_state": "load_states.*", "load_case": "load_cases.*"}
    declared = {p for p, _, _ in patterns()}
    checked = 0
    for file, line, parts in _built_paths():
        if parts[-1] in TABLES or "hardpoint" in parts or parts[-1] == "()":
            continue                     # a table itself, or a point (checked below)
        head, rest = parts[0], [p for p in parts[1:] if p != "()"]
        pattern = ".".join([keyed.get(head, head)] + rest)
        if head == "axle" and rest == ["hardpoints"]:
            continue                     # the corner file's key, not a number
        assert pattern in declared, f"{file}:{line}: {pattern} is not a declared input"
        checked += 1
    assert checked > 100
    assert paths.axle("rear").hardpoint("uca_front").z == "axle.rear.hardpoints.uca_front.z"
    with pytest.raises(ValueError):
        paths.axle("rear").hardpoint("uca_front").axis("w")


def test_corner_model_parameters_come_from_their_declarations():
    """Each corner-model parameter is fed by the input declared with its corner-file
    field: the mapping the hand-written param_source held."""
    from suspopt.kinematics.metrics import SCALAR_PARAMS
    from suspopt.study.registry import param_source

    assert {p: param_source("rear", p, "laden") for p in SCALAR_PARAMS} == {
        "loaded_radius_mm": "axle.rear.loaded_radius_mm",
        "spring_rate_N_per_mm": "axle.rear.spring_rate_N_per_mm",
        "spring_free_length_mm": "axle.rear.spring_free_length_mm",
        "wheelbase_mm": "vehicle.wheelbase_mm",
        "c_factor_mm_per_rev": "vehicle.c_factor_mm_per_rev",
        "drive_front_fraction": "vehicle.drive_front_share",
        "brake_front_fraction": "brakes.front_share",
        "cg_height_mm": "load_states.laden.cg_height_mm"}
    assert list(SCALAR_PARAMS) == [                # the parameter vector's order
        "loaded_radius_mm", "wheelbase_mm", "cg_height_mm", "brake_front_fraction",
        "drive_front_fraction", "c_factor_mm_per_rev", "spring_rate_N_per_mm",
        "spring_free_length_mm"]
    assert param_source("front", "uca_front.z", "x") == "axle.front.hardpoints.uca_front.z"


# -- vehicle data lives in the study -------------------------------------------------------
def test_vehicle_data_lives_in_the_study_and_old_corner_files_are_read(tmp_path):
    """A study gives the vehicle data (a study without load states its CG height too)
    to a corner file without any; a corner file's [vehicle] table still gives what the
    study leaves out, and a study's [vehicle] wins over it."""
    from conftest import VEHICLE, bare_corner_text, corner, old_corner_text
    from suspopt.kinematics.solver import CornerSolver
    from suspopt.study.loader import load_study

    (tmp_path / "old.toml").write_text(old_corner_text("minicar_front.toml"))
    shipped = tmp_path / "bare.toml"
    shipped.write_text(bare_corner_text("minicar_front.toml"))
    assert "[vehicle]" not in shipped.read_text()

    def load(vehicle: str, hp: Path):
        study = tmp_path / "s.toml"
        study.write_text(f'[study]\nname = "v"\n{vehicle}\n[axle.front]\nhardpoints = "{hp}"\n')
        s = load_study(study)
        return s, {i.path: i.value for i in s.inputs}

    old, v_old = load("", tmp_path / "old.toml")
    given = "[vehicle]\nwheelbase_mm = 2350.0\ncg_height_mm = 350.0\n" \
            "c_factor_mm_per_rev = 53.0\ndrive_front_share = 0.0\n[brakes]\nfront_share = 0.65\n"
    new, v_new = load(given, shipped)
    want = {"vehicle.wheelbase_mm": 2350.0, "vehicle.c_factor_mm_per_rev": 53.0,
            "vehicle.drive_front_share": 0.0, "brakes.front_share": 0.65,
            "load_states.design.cg_height_mm": 350.0}
    assert {k: v_old[k] for k in want} == want == {k: v_new[k] for k in want}
    assert VEHICLE["minicar_front.toml"]["wheelbase_mm"] == 2350.0
    # the corner the model reads holds the study's data: anti-dive and steering as the
    # old file's own, and as the shipped file given that data directly
    designs = [CornerSolver(s.problem().axles["front"].hardpoints).design() for s in (old, new)]
    designs.append(CornerSolver(corner("minicar_front.toml")).design())
    for metric in ("anti_dive_pct", "steering_ratio"):
        values = [d[metric] for d in designs]
        assert np.isfinite(values[0]) and values == pytest.approx([values[0]] * 3, rel=1e-12)
    _, v = load("[vehicle]\nwheelbase_mm = 2400.0\n", tmp_path / "old.toml")
    assert v["vehicle.wheelbase_mm"] == 2400.0                 # the study's wins
    _, v = load("", shipped)                                    # no vehicle data at all
    assert np.isnan(v["vehicle.wheelbase_mm"]) and np.isnan(v["load_states.design.cg_height_mm"])


def test_a_cg_height_with_load_states_is_refused(tmp_path, capsys):
    from conftest import study_refused
    text = (ROOT / "studies" / "minicar_rates.toml").read_text().replace(
        "[vehicle]\n", "[vehicle]\ncg_height_mm = 350.0\n", 1)
    study_refused(capsys, tmp_path, text, r"vehicle\.cg_height_mm: with \[load_states\], each load "
            "state gives its own", command="check")
