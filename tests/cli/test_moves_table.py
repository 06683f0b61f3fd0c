"""The console's moves table says what its rows are (issue 22: it titled spring rates
and screw pitches "hardpoints in ISO 8855 mm")."""

from types import SimpleNamespace

from suspopt.cli.study import _moves_title


def _vars(*names):
    return [SimpleNamespace(name=n) for n in names]


def test_the_title_follows_the_rows():
    hp = "axle.front.hardpoints.lca_front.z"
    rate = "axle.front.spring_rate_N_per_mm"
    assert _moves_title(_vars(rate)) == "moves (in their units)"
    assert _moves_title(_vars(hp)) == "moves (hardpoints in ISO 8855 mm: x forward, y left, z up)"
    assert _moves_title(_vars(hp, rate)).endswith("; the rest in their units)")
