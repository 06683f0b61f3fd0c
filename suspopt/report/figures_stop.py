"""The simulated stop's figure (:mod:`.figures`' style: baseline grey dashed, optimised
blue solid): speed, deceleration, distance, body pitch and each axle's wheel slip over
time, the ABS's slip band drawn where it is on."""

from __future__ import annotations

from typing import TYPE_CHECKING

from .figures import _fig, _finish, _keys, _layout, _legend_below, _legend_in, _plot
from .style import BAND

if TYPE_CHECKING:
    from matplotlib.figure import Figure

PANELS = (("speed_kmh", "speed [km/h]"), ("decel_g", "deceleration [g]"),
          ("distance_m", "distance [m]"), ("pitch_deg", "body pitch [deg]"),
          ("slip_front", "front wheel slip [-]\n(+ braking)"),
          ("slip_rear", "rear wheel slip [-]\n(+ braking)"))


def braking_stop(b) -> Figure:
    """``b``: the braking section (:class:`~suspopt.documents.report_data.Braking`)."""
    panels = [(k, lab) for k, lab in PANELS
              if any(getattr(b.stop[d], k) for d in b.stop)]
    nrow = (len(panels) + 1) // 2
    key = _legend_in(3, 3)
    fig = _fig(2.0 * nrow + 0.2 + key)
    axes = fig.subplots(nrow, 2, squeeze=False)
    _layout(fig, nrow, 2, left=0.75, bottom=key)
    for ax, (k, lab) in zip(axes.flat, panels):
        for d in ("baseline", "optimised"):
            if d in b.stop:
                _plot(ax, b.stop[d].t_s, getattr(b.stop[d], k), d)
        if k.startswith("slip_") and b.abs and b.abs_slip_high is not None:
            ax.axhspan(b.abs_slip_low, b.abs_slip_high, color=BAND, alpha=0.15, lw=0,
                       label="ABS slip band")
        _finish(ax, "time [s]", lab)
    for ax in list(axes.flat)[len(panels):]:
        ax.set_visible(False)
    _legend_below(fig, *_keys(axes.flat), ncol=3)       # below the panels, off the data
    return fig
