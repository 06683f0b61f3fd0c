"""The study's member-load table (``results.json``'s ``member_loads``, the report's
"Member loads" section): every axle's corner under every ``[[load_cases]]`` entry, in
the design load state, by :func:`suspopt.dynamics.member_loads.member_loads` on a
numeric context's corners (the verification's: the optimised files read back)."""

from __future__ import annotations

from ..dynamics.member_loads import member_loads
from ..optimise.paths import paths
from ..optimise.quantity_sets.strut import load_cases


def case_values(ctx, axle: str) -> dict[str, dict]:
    """Each load case's accelerations with the design state's vehicle (``member_loads``'
    ``cases``)."""
    s0 = ctx.problem.states[0]
    veh = {"mass_kg": ctx.input(paths.load_state(s0).mass_kg),
           "front_fraction": ctx.input(paths.load_state(s0).front_fraction),
           "unsprung_mass_kg": ctx.input(paths.axle(axle).unsprung_mass_kg)}
    return {c: {**{k: ctx.input(paths.load_case(c)[k]) for k in
                   ("ax_g", "ay_g", "vertical_factor")}, **veh}
            for c in load_cases(ctx.values)}


def table(ctx) -> list[dict] | None:
    """The rows of every axle (each with its ``axle``), None without load cases; built
    once per context."""
    if not load_cases(ctx.values):
        return None

    def build():
        s0 = ctx.problem.states[0]
        return [{"axle": a, **r} for a in ctx.problem.axles
                for r in member_loads(ctx.solver(a, s0), case_values(ctx, a))]
    return ctx.memo(("member_loads",), build)
