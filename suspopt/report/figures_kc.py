"""The K&C section's figures (:mod:`.figures`' style: baseline grey dashed, optimised
blue solid): the rig's force sweeps and the linear compliance over wheel travel."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from .figures import _finish, _fig, _layout, _plot
from .style import unit_text

if TYPE_CHECKING:
    from matplotlib.figure import Figure

TESTS = {                     # where each acts: the section's text
    "lateral": "lateral force [kN] (+ inward)",
    "braking": "braking force [kN] (+ rearward)",
    "traction": "traction force [kN] (+ forward)",
    "aligning": "aligning moment [kN m] (+ about +z)",
}
WC = {"lateral": "wheel centre toward\nthe centre [mm]", "braking": "wheel centre\nrearward [mm]",
      "traction": "wheel centre\nforward [mm]"}
#: the K&C quantities over travel: key -> short label
OVER_TRAVEL = {
    "lateral_toe_deg_per_kN": "lateral: toe", "lateral_camber_deg_per_kN": "lateral: camber",
    "lateral_compliance_mm_per_kN": "lateral: wheel centre",
    "braking_toe_deg_per_kN": "braking: toe",
    "braking_compliance_mm_per_kN": "braking: wheel centre",
    "traction_toe_deg_per_kN": "traction: toe", "aligning_toe_deg_per_kN_m": "aligning: toe",
    "aligning_camber_deg_per_kN_m": "aligning: camber",
}


def kc_tests(axle) -> Figure:
    """One row per rig test: toe, camber and the wheel centre's displacement against
    the load, both designs (the nonlinear rig)."""
    tests = [t for t in TESTS if t in axle.tests.get("optimised", {})]
    fig = _fig(1.75 * len(tests) + 0.75)
    axes = fig.subplots(len(tests), 3, squeeze=False)
    _layout(fig, len(tests), 3, left=0.75, gap_x=0.8, gap_y=0.6, bottom=0.25)
    for row, t in zip(axes, tests):
        panels = (("toe_deg", "toe change [deg]\n(+ in)"),
                  ("camber_deg", "camber change [deg]\n(+ top out)"),
                  ("wc_mm", WC.get(t)))
        for ax, (k, lab) in zip(row, panels):
            if lab is None:
                ax.set_visible(False)
                continue
            for d in ("baseline", "optimised"):
                run = axle.tests.get(d, {}).get(t)
                if run is not None and getattr(run, k):
                    _plot(ax, run.load, getattr(run, k), d)
            ax.axvline(0, color="0.6", lw=0.6)
            ax.axhline(0, color="0.6", lw=0.6)
            _finish(ax, TESTS[t], lab)
            ax.yaxis.label.set_fontsize(7)
    fig.legend(*axes[0, 0].get_legend_handles_labels(), loc="lower center", ncol=2,
               fontsize=7, frameon=False)
    return fig


def kc_travel(axle, units: dict[str, str], name: str) -> Figure | None:
    """The linear compliance (the NLP's) of each K&C quantity over wheel travel;
    ``name`` the axle (the quantities' prefix, for their units)."""
    keys = [k for k in OVER_TRAVEL if any(
        v is not None for d in axle.over_travel.values() for v in d.get(k, ()))]
    if not keys or not axle.travel_mm:
        return None
    ncol = 3
    nrow = math.ceil(len(keys) / ncol)
    fig = _fig(1.9 * nrow + 0.45)
    axes = fig.subplots(nrow, ncol, squeeze=False)
    _layout(fig, nrow, ncol, left=0.7, gap_x=0.75, bottom=0.3)
    for ax, k in zip(axes.flat, keys):
        for d in ("baseline", "optimised"):
            if k in axle.over_travel.get(d, {}):
                _plot(ax, axle.travel_mm, axle.over_travel[d][k], d)
        lo, hi = ax.get_ylim()
        if hi - lo < 1e-6:
            ax.set_ylim(lo - 1e-3, hi + 1e-3)
        ax.axvline(0, color="0.6", lw=0.6)
        unit = unit_text(units.get(f"{name}.kc.{k}", ""))
        _finish(ax, "wheel travel [mm] (+ bump)", f"{OVER_TRAVEL[k]} [{unit}]")
    for ax in list(axes.flat)[len(keys):]:
        ax.set_visible(False)
    fig.legend(*axes[0, 0].get_legend_handles_labels(), loc="lower center", ncol=2,
               fontsize=7, frameon=False)
    return fig
