"""Extending suspopt: a new quantity is one registration (docs/extending.md).

A throw-away quantity, the tyre's static deflection of a corner, is registered here
and nowhere else; a study names it as a target, IPOPT moves the tyre rate to meet it,
and the optimum is checked against the closed form W / k_t worked out by hand.
"""

import json

import pytest

from conftest import ROOT
from suspopt.cli.main import main
from suspopt.optimise.quantities import QUANTITIES, Quantity, register

G = 9.80665
MASS, FRONT, GOAL = 625.0, 0.5, 12.0          # kg, -, mm


@pytest.fixture
def tyre_deflection():
    def deflection(ctx, axle, state, z):
        state = ctx.problem.state(state)          # "" is the study's design state
        share = ctx.input(f"load_states.{state}.front_fraction")
        share = share if axle == "front" else 1 - share
        load_N = ctx.input(f"load_states.{state}.mass_kg") * G * share / 2
        return load_N / ctx.input(f"axle.{axle}.tyre_rate_N_per_mm")

    q = register(Quantity("{axle}.tyre_static_deflection_mm", "mm",
                          "corner weight / tyre rate (a throw-away test quantity)",
                          deflection))
    yield q
    del QUANTITIES[q.pattern]


STUDY = f"""[study]
name = "tyre_deflection"
[load_states.unladen]
mass_kg = {MASS}
front_fraction = {FRONT}
cg_height_mm = 350.0
[axle.front]
hardpoints = "{ROOT / 'hardpoints' / 'minicar_front.toml'}"
unsprung_mass_kg = 18.0
tyre_rate_N_per_mm = 200.0
[[variables]]
path = "axle.front.tyre_rate_N_per_mm"
lower = 100.0
upper = 400.0
[[targets]]
quantity = "front.tyre_static_deflection_mm"
equal = {GOAL}
tolerance = 0.01
"""


def test_a_new_quantity_is_one_registration(tmp_path, capsys, tyre_deflection):
    f = tmp_path / "study.toml"
    f.write_text(STUDY)
    assert main(["check", str(f), "--quantities"]) == 0
    assert "front.tyre_static_deflection_mm" in capsys.readouterr().out
    out = tmp_path / "out"
    assert main(["run", str(f), "--out", str(out), "--quiet"]) == 0, capsys.readouterr().err
    doc = json.loads((out / "results.json").read_text())
    (target,) = doc["targets"]
    assert target["quantity"] == "front.tyre_static_deflection_mm" and target["pass"]
    assert target["unit"] == "mm"
    rate = {v["name"]: v["optimised"] for v in doc["variables"]}["axle.front.tyre_rate_N_per_mm"]
    # by hand: W = 625 kg * 9.80665 m/s^2 * 0.5 / 2 = 1532.3 N; 1532.3 N / 12 mm = 127.7
    # N/mm, inside the variable's range
    assert rate == pytest.approx(MASS * G * FRONT / 2 / GOAL, rel=1e-3)
