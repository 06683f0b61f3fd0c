"""The report's figures, drawn with matplotlib from the stored report data (its typed
parts, :mod:`suspopt.documents.report_data`).

Every function returns a :class:`matplotlib.figure.Figure` (no pyplot state); the
document saves it as SVG for the HTML and as PDF for the PDF, both vector. Baseline
grey dashed, optimised blue solid (:mod:`.style`), target bands shaded green. A
figure's legend sits below its panels, in a band its layout keeps for it
(:func:`_legend_below`), so it never covers a curve.
"""

from __future__ import annotations

import math
from itertools import cycle
from typing import TYPE_CHECKING

import numpy as np

from .style import BAND, CASE_COLOURS, DESIGNS_STYLE

if TYPE_CHECKING:
    from matplotlib.figure import Figure

WIDTH_IN = 7.0

LABELS = {
    "camber_deg": "camber [deg] (+ top out)", "toe_deg": "toe [deg] (+ in)",
    "track_change_mm": "track change [mm]", "rc_height_mm": "roll-centre height [mm]",
    "axle_rc_height_mm": "axle roll-centre height [mm]", "spring_mr": "spring motion ratio [-]",
    "anti_dive_pct": "anti-dive [%]", "anti_lift_pct": "anti-lift [%]",
    "anti_squat_pct": "anti-squat [%]", "caster_deg": "caster [deg]", "kpi_deg": "KPI [deg]",
    "scrub_radius_mm": "scrub radius [mm]", "mechanical_trail_mm": "mechanical trail [mm]",
    "road_wheel_angle_deg": "road-wheel angle [deg]",
}
PANELS = {
    "travel": ("camber_deg", "toe_deg", "track_change_mm", "rc_height_mm", "spring_mr",
               "anti_dive_pct", "anti_lift_pct", "anti_squat_pct", "caster_deg", "kpi_deg",
               "scrub_radius_mm", "mechanical_trail_mm"),
    "roll": ("camber_deg", "toe_deg", "axle_rc_height_mm", "spring_mr"),
    "rack": ("road_wheel_angle_deg", "camber_deg", "toe_deg", "caster_deg", "kpi_deg",
             "scrub_radius_mm", "mechanical_trail_mm"),
}
ZERO = 1e-12             # |value| below which a panel is zero throughout
XLABEL = {"travel": "wheel travel [mm] (+ bump)", "roll": "body roll [deg] (+ left up)",
          "rack": "rack travel [mm] (+ left)"}


def _fig(h_in: float, w_in: float = WIDTH_IN) -> Figure:
    # matplotlib on first use: the process that only lays the report out never loads it
    from matplotlib.figure import Figure
    from mpl_toolkits.mplot3d import Axes3D  # noqa: F401  (registers the 3d projection)

    return Figure(figsize=(w_in, h_in))


def _layout(fig: Figure, nrow: int, ncol: int, *, bottom: float = 0.0, titles: bool = False,
            left: float = 0.62, gap_x: float = 0.68, gap_y: float = 0.52) -> None:
    """Fixed margins in inches (a constrained layout costs more than the drawing)."""
    W, H = fig.get_size_inches()
    top = 0.12 + (0.2 if titles else 0.0)
    bot = 0.45 + bottom
    aw = (W - left - 0.12 - (ncol - 1) * gap_x) / ncol
    ah = (H - top - bot - (nrow - 1) * (gap_y + (0.2 if titles else 0))) / nrow
    fig.subplots_adjust(left=left / W, right=1 - 0.12 / W, bottom=bot / H, top=1 - top / H,
                        wspace=gap_x / aw, hspace=(gap_y + (0.2 if titles else 0)) / ah)


def _plot(ax, x, y, design, **kw):
    st = dict(DESIGNS_STYLE[design])
    st.update(kw)
    ax.plot(np.asarray(x, float), np.array([np.nan if v is None else v for v in y], float),
            **st)


def _finish(ax, xlabel, ylabel):
    ax.set_xlabel(xlabel, fontsize=8)
    ax.set_ylabel(ylabel, fontsize=8)
    ax.tick_params(labelsize=7)
    ax.grid(True, alpha=0.3)


LEGEND_ROW_IN = 0.19      # one row of a 7-pt legend below the panels
NOTE_IN = 0.16            # one line of 6-pt note text below that


def _legend_in(n: int, ncol: int) -> float:
    """The height a legend of ``n`` entries in ``ncol`` columns takes below the panels."""
    return LEGEND_ROW_IN * math.ceil(n / ncol) + 0.04


def _keys(axes) -> tuple[list, list]:
    """Every labelled artist of ``axes``, each label once."""
    handles, labels = [], []
    for ax in axes:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            if lab not in labels:
                handles.append(h)
                labels.append(lab)
    return handles, labels


def _legend_below(fig: Figure, handles, labels, ncol: int, y_in: float = 0.0) -> None:
    """The figure's legend in the band its layout keeps below the panels (``y_in``
    above the figure's bottom edge): outside every axes, so it covers no data."""
    if not handles:
        return
    fig.legend(handles, labels, loc="lower center", ncol=ncol, fontsize=7, frameon=False,
               bbox_to_anchor=(0.5, y_in / fig.get_size_inches()[1]), borderaxespad=0.1)


def _band(ax, x0, x1, lo, hi, width) -> None:
    """A target's band shaded between its bounds over the travel it applies to (a strip
    ``width`` wide at a design-position target's station); an open side reaches the
    axes' edge."""
    from matplotlib.colors import to_rgba

    if x0 == x1:
        x0, x1 = x0 - 0.5 * width, x1 + 0.5 * width
    ylim = ax.get_ylim()
    ax.fill_between([x0, x1], [-1e9 if lo is None else lo] * 2, [1e9 if hi is None else hi] * 2,
                    facecolor=to_rgba(BAND, 0.22), edgecolor=BAND, lw=0.9, label="target band")
    ax.set_ylim(min(ylim[0], lo if lo is not None else ylim[0]),
                max(ylim[1], hi if hi is not None else ylim[1]))


def kinematics(curves: dict, kind: str, bands: dict, goals: dict | None = None
               ) -> Figure | None:
    """Panels of metrics over one sweep; ``bands``: column -> [(x0, x1, lo, hi)] (x0 = x1:
    at that station only), ``goals``: column -> [(travel, value)] of curve targets."""
    goals = goals or {}
    cols = [c for c in PANELS[kind] if all(c in curves[d] and any(
        v is not None for v in curves[d][c]) for d in curves)]
    # a panel zero over the whole sweep in both designs says nothing (an undriven axle's
    # anti-lift, a rigid corner's compliance): left out, and named below the figure
    zero = [c for c in cols if not bands.get(c) and not goals.get(c) and all(
        v is None or abs(v) < ZERO for d in curves for v in curves[d][c])]
    cols = [c for c in cols if c not in zero]
    if not cols:
        return None
    ncol = 3
    nrow = math.ceil(len(cols) / ncol)
    note = NOTE_IN if zero else 0.0
    fig = _fig(1.9 * nrow + 0.45 + note)
    axes = fig.subplots(nrow, ncol, squeeze=False)
    _layout(fig, nrow, ncol, bottom=0.3 + note)
    x = np.asarray(curves["optimised"]["x"], float)
    for ax, col in zip(axes.flat, cols):
        for d in ("baseline", "optimised"):
            _plot(ax, curves[d]["x"], curves[d][col], d)
        for x0, x1, lo, hi in bands.get(col, ()):
            _band(ax, x0, x1, lo, hi, 0.05 * np.ptp(x))
        for z, v in goals.get(col, ()):
            ax.plot(z, v, color=BAND, lw=1.6, ls=":", marker=".", ms=4, zorder=3,
                    label="target curve")
        lo, hi = ax.get_ylim()
        if hi - lo < 1e-6:
            ax.set_ylim(lo - 1, hi + 1)
        ax.axvline(0, color="0.6", lw=0.6)
        _finish(ax, XLABEL[kind], LABELS[col])
    for ax in list(axes.flat)[len(cols):]:
        ax.set_visible(False)
    _legend_below(fig, *_keys(axes.flat), ncol=4, y_in=note)
    if zero:
        fig.text(0.01, 0.02 / fig.get_size_inches()[1], "left out, zero over the whole "
                 "sweep in both designs: " + ", ".join(LABELS.get(c, c) for c in zero),
                 fontsize=6, color="0.35", va="bottom")
    return fig


def ride_frf(ride) -> Figure:
    key = _legend_in(2, 2)
    fig = _fig(4.6 + key)
    axes = fig.subplots(2, 2)
    _layout(fig, 2, 2, left=0.75, gap_x=0.85, bottom=key)
    f = ride.f_hz
    panels = (("driver_acceleration", "driver acceleration\n[(m/s²)/m]"),
              ("heave_acceleration", "body heave acceleration\n[(m/s²)/m]"),
              ("travel_fl", "front-left travel [m/m]"),
              ("tyre_load_fl", "front-left tyre load [N/m]"))
    for ax, (k, lab) in zip(axes.flat, panels):
        for d in ("baseline", "optimised"):
            if k in ride.frf.get(d, {}):
                _plot(ax, f, ride.frf[d][k], d)
        _log_axes(ax)
        _finish(ax, "frequency [Hz]", lab)
    _legend_below(fig, *_keys(axes.flat), ncol=2)
    return fig


def _three_panels(runs: dict, x: str, xlabel: str, panels) -> Figure:
    """Three traces side by side, baseline and optimised overlaid: ``runs`` maps each
    design to its traces (a model), ``panels`` is ((field, axis label), ...)."""
    key = _legend_in(2, 2)
    fig = _fig(2.8 + key)
    axes = fig.subplots(1, 3)
    _layout(fig, 1, 3, bottom=key)
    for ax, (k, lab) in zip(axes, panels):
        for d in ("baseline", "optimised"):
            if d in runs:
                _plot(ax, getattr(runs[d], x), getattr(runs[d], k), d)
        _finish(ax, xlabel, lab)
    _legend_below(fig, *_keys(axes), ncol=2)
    return fig


def ride_bump(bump: dict) -> Figure:
    return _three_panels(bump, "t_s", "time [s]", (
        ("driver_acc_m_s2", "driver acceleration [m/s²]"),
        ("travel_fl_mm", "front-left travel [mm] (+ bump)"),
        ("tyre_load_fl_N", "front-left tyre load [N] (dynamic)")))


def roll_ramp(roll) -> Figure:
    return _three_panels(roll.ramp, "ay_g", "lateral acceleration [g]", (
        ("roll_deg", "body roll [deg]"),
        ("camber_front_deg", "front outer camber to ground [deg]"),
        ("camber_rear_deg", "rear outer camber to ground [deg]")))


def braking_parabola(b) -> Figure:
    key = _legend_in(3 + 2 * len(b.lock_lines), 3)
    fig = _fig(4.4 + key, 6.0)
    ax = fig.subplots()
    _layout(fig, 1, 1, left=0.75, bottom=key)
    p = b.parabola
    ax.plot(p.fx_front_N, p.fx_rear_N, color="k", lw=1.6, label="ideal braking")
    fmax = max(p.fx_front_N)
    for (mu, ln), c in zip(b.lock_lines.items(), CASE_COLOURS[2:]):
        ax.plot(ln.fx_front_N, ln.front_lock_N, color=c, lw=0.9, ls="-.",
                label=f"front lock, μ = {mu}")
        ax.plot(ln.fx_front_N, ln.rear_lock_N, color=c, lw=0.9, ls=":",
                label=f"rear lock, μ = {mu}")
    x = np.linspace(0, fmax, 10)
    for d in ("baseline", "optimised"):
        s = b.share[d]
        _plot(ax, x, x * (1 - s) / s, d, label=f"{d} bias line ({100 * s:.1f} % front)")
    ax.set_xlim(0, 1.05 * fmax)
    ax.set_ylim(0, 1.7 * max(p.fx_rear_N))
    _finish(ax, "front braking force F_x1 [N]", "rear braking force F_x2 [N]")
    _legend_below(fig, *_keys([ax]), ncol=3)
    return fig


def strut_travel(s) -> Figure:
    from matplotlib.lines import Line2D

    key = _legend_in(len(s.cases) + 2, 4)
    fig = _fig(3.4 + key)
    ax = fig.subplots()
    _layout(fig, 1, 1, left=0.75, bottom=key)
    handles = [Line2D([], [], color="0.3", ls=st["ls"], lw=st["lw"])
               for st in DESIGNS_STYLE.values()]
    for c, col in zip(s.cases, cycle(CASE_COLOURS)):     # a colour per case, a line per design
        for d in ("baseline", "optimised"):
            st = DESIGNS_STYLE[d]
            ax.plot(s.travel_mm, s.side_load_N[d][c], color=col, ls=st["ls"], lw=st["lw"])
        handles.append(Line2D([], [], color=col, lw=1.8))
    _finish(ax, "wheel travel [mm] (+ bump)", "top-mount side load [N]")
    _legend_below(fig, handles, [*DESIGNS_STYLE, *s.cases], ncol=4)
    return fig


def strut_inclination(s) -> Figure:
    key = _legend_in(len(s.cases) + 1, 4)
    fig = _fig(3.0 + key)
    ax = fig.subplots()
    _layout(fig, 1, 1, left=0.75, bottom=key)
    inc = s.inclination
    for c, col in zip(s.cases, cycle(CASE_COLOURS)):
        ax.plot(inc.deg, inc.side_load_N[c], color=col, lw=1.4, label=c)
    if inc.design_deg is not None:
        ax.axvline(inc.design_deg, color=DESIGNS_STYLE["optimised"]["color"], lw=0.9,
                   ls="--", label="optimised inclination")
    _finish(ax, "spring-axis inclination [deg] (+ lower seat outboard)",
            "side load at design [N]")
    _legend_below(fig, *_keys([ax]), ncol=4)
    return fig


def adjuster_lift(a) -> Figure:
    key = _legend_in(2, 2)
    fig = _fig(4.6 + key)
    axes = fig.subplots(2, 2).ravel()
    _layout(fig, 2, 2, left=0.75, gap_x=0.95, bottom=key)
    for ax, (k, lab) in zip(axes, (("lift_mm", "lift [mm]"), ("current_A", "motor current [A]"),
                                   ("speed_rad_s", "motor speed [rad/s]"),
                                   ("load_N", "screw load [N]"))):
        for d in ("baseline", "optimised"):
            if k in a.sim.get(d, {}):
                _plot(ax, a.sim[d]["t"], a.sim[d][k], d)
        _finish(ax, "time [s]", lab)
    _legend_below(fig, *_keys(axes), ncol=2)
    return fig


SUPERSCRIPT = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")


def _decade(v, _pos=None) -> str:
    """A log axis' tick label: 10ⁿ at a decade, else the number."""
    if v <= 0:
        return ""
    n = round(math.log10(v))
    return f"10{str(n).translate(SUPERSCRIPT)}" if abs(math.log10(v) - n) < 1e-9 else f"{v:g}"


def _log_axes(ax, x: bool = True, y: bool = True) -> None:
    """Log scales without mathtext, whose parser took most of a log figure's drawing
    time (matplotlib's default labels): x at 1, 3, 10, 30 ... as numbers (frequencies),
    y at decades as 10⁻⁸; no minor ticks."""
    from matplotlib.ticker import FuncFormatter, LogLocator, NullLocator

    if x:
        ax.set_xscale("log")
        ax.xaxis.set_major_locator(LogLocator(subs=(1.0, 3.0), numticks=8))
        ax.xaxis.set_minor_locator(NullLocator())
        ax.xaxis.set_major_formatter(FuncFormatter(lambda v, _pos: f"{v:g}"))
    if y:
        ax.set_yscale("log")
        ax.yaxis.set_major_locator(LogLocator(numticks=8))
        ax.yaxis.set_minor_locator(NullLocator())
        ax.yaxis.set_major_formatter(FuncFormatter(_decade))


def solver_history(history) -> Figure | None:
    if not history:
        return None
    key = _legend_in(2, 2)
    fig = _fig(2.6 + key)
    ax1, ax2 = fig.subplots(1, 2)
    _layout(fig, 1, 2, left=0.75, gap_x=0.85, bottom=key)
    k = [h.iteration for h in history]
    obj = np.array([np.nan if h.objective is None else h.objective for h in history])
    ax1.plot(k, obj, color=DESIGNS_STYLE["optimised"]["color"], marker=".", ms=3)
    _finish(ax1, "IPOPT iteration", "objective [-]")
    for key, lab, c in (("inf_pr", "primal infeasibility", "#d62728"),
                        ("inf_du", "dual infeasibility", "#9467bd")):
        v = np.array([np.nan if getattr(h, key) is None else max(getattr(h, key), 1e-16)
                      for h in history])
        ax2.plot(k, v, color=c, marker=".", ms=3, label=lab)
    _finish(ax2, "IPOPT iteration", "infeasibility [-]")
    _log_axes(ax2, x=False)
    _legend_below(fig, *_keys([ax2]), ncol=2)
    return fig
