"""The steering figure (:mod:`.figures`' style: baseline grey dashed, optimised blue
solid): Ackermann, turning circle and steering ratio over rack travel."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .figures import _finish, _fig, _layout, _plot

if TYPE_CHECKING:
    from matplotlib.figure import Figure

XLABEL = "rack travel [mm] (+ left)"
PANELS = (("ackermann_pct", "Ackermann [%]\n(ideal outer angle)"),
          ("turning_circle_m", "turning-circle\ndiameter [m]"),
          ("steering_ratio", "steering ratio [-]\n(left wheel)"))
#: the turning circle's axis ends at this multiple of its smallest value (it grows
#: without bound toward the straight-ahead)
CIRCLE_SPAN = 2.5
#: Ackermann's axis spans its values beyond this share of the rack travel: toward the
#: straight-ahead it is a ratio of small angle differences that static toe dominates
ACKERMANN_FROM = 0.5


def steering(rack: dict) -> Figure | None:
    """Three panels over rack travel, both designs; ``rack``: design -> column -> trace
    (the rack sweep of :class:`~suspopt.documents.report_data.AxleData`)."""
    panels = [(c, lab) for c, lab in PANELS if any(c in rack[d] for d in rack)]
    if not panels:
        return None
    fig = _fig(2.5)
    axes = fig.subplots(1, 3)
    _layout(fig, 1, 3, bottom=0.3, left=0.75, gap_x=0.85)
    for ax in axes[len(panels):]:
        ax.set_visible(False)
    for ax, (col, label) in zip(axes, panels):
        for d in ("baseline", "optimised"):
            if col in rack.get(d, {}):
                _plot(ax, rack[d]["x"], rack[d][col], d)
        if col == "turning_circle_m":
            low = min(v for d in rack for v in rack[d][col] if v is not None and v > 0)
            ax.set_ylim(0.9 * low, CIRCLE_SPAN * low)
        elif col == "ackermann_pct":
            far = [v for d in rack for x, v in zip(rack[d]["x"], rack[d][col])
                   if v is not None and abs(x) >= ACKERMANN_FROM * _reach(rack)]
            if far:
                pad = 0.1 * (max(far) - min(far)) + 1.0
                ax.set_ylim(min(far) - pad, max(far) + pad)
        ax.axvline(0, color="0.6", lw=0.6)
        _finish(ax, XLABEL, label)
    h, lab = axes[0].get_legend_handles_labels()
    fig.legend(h, lab, loc="lower center", ncol=2, fontsize=7, frameon=False)
    return fig


def _reach(rack: dict) -> float:
    return max(abs(x) for c in rack.values() for x in c["x"])


def full_lock(rack: dict) -> dict | None:
    """The values at the sweep's ends in a left turn: the left wheel (the described
    corner) inner at the end where it steers left, the right wheel outer (the left's
    mirror image at the other end): design -> name -> value (None where undefined)."""
    out = {}
    for d, c in rack.items():
        x = np.asarray(c["x"], float)
        rwa = c.get("road_wheel_angle_deg", [])
        ends = (int(np.argmax(x)), int(np.argmin(x)))
        if x[ends[0]] <= 0 or x[ends[1]] >= 0 or len(rwa) != len(x) or None in (
                rwa[ends[0]], rwa[ends[1]]):
            return None
        inner, outer = ends if rwa[ends[0]] > 0 else ends[::-1]

        def at(col, i):
            v = c.get(col, [None] * len(x))[i]
            return None if v is None else float(v)
        out[d] = {"rack_mm": float(x[inner]), "inner_deg": abs(rwa[inner]),
                  "outer_deg": abs(rwa[outer]),
                  "ackermann_pct": at("ackermann_pct", inner),
                  "ackermann_ideal_inner_pct": at("ackermann_ideal_inner_pct", inner),
                  "turning_circle_m": at("turning_circle_m", inner),
                  "ratio_inner": at("steering_ratio", inner),
                  "ratio_outer": at("steering_ratio", outer)}
    return out
