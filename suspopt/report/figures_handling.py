"""The handling section's figures (:mod:`.figures`' style: baseline grey dashed,
optimised blue solid): the ramp steer's steer against lateral acceleration, the step
steer's time responses and the lane change's path with the cones. A design identical
to the other (an analysis: baseline = optimised) is drawn once."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .figures import _finish, _fig, _layout, _plot
from .style import BASELINE, OPTIMISED

if TYPE_CHECKING:
    from matplotlib.figure import Figure

COLOUR = {"baseline": BASELINE, "optimised": OPTIMISED}
HIT = "#d62728"
Y_STRETCH = 4.0               # the lane change's plan: y drawn this much larger than x
LANE_X = (-8.0, 70.0)         # m: the course (61 m) and a little either side


def designs(runs: dict) -> list[str]:
    """The designs to draw: optimised alone when the baseline is the same run."""
    return ["optimised"] if runs["baseline"] == runs["optimised"] else ["baseline",
                                                                        "optimised"]


def _label(d: str, one: bool) -> str:
    return "design" if one else d


def _arr(x) -> np.ndarray:
    return np.array([np.nan if v is None else v for v in x], float)


def ramp(part) -> Figure | None:
    """Per load state: excess steer δ_f − L·r/U against a_y from the time-domain ramp,
    its line fitted over the fit range, the condensed gradient through the origin and
    the quasi-static ramp steer's steady states (markers)."""
    states = [s for s, r in part.states.items() if any(x.ramp for x in r.values())]
    if not states:
        return None
    n = len(states)
    fig = _fig(3.6, 3.6 * n if n > 1 else 4.4)
    axes = fig.subplots(1, n, squeeze=False)[0]
    _layout(fig, 1, n, bottom=1.0, left=0.7, gap_x=0.8, titles=True)
    for ax, s in zip(axes, states):
        runs = part.states[s]
        ds = designs(runs)
        # the time-domain ramp's reach (the quasi-static one's without it)
        xmax = max((np.nanmax(_arr(runs[d].ramp.ay_g or runs[d].ramp.static_ay_g or [0.0]))
                    for d in ds if runs[d].ramp), default=0.0)
        for d in ds:
            r = runs[d].ramp
            if r is None:
                continue
            lab = _label(d, len(ds) == 1)
            if r.ay_g:
                _plot(ax, r.ay_g, r.excess_steer_deg, d, lw=1.0,
                      label=f"{lab}: time-domain ramp")
            if r.fit_ay_g and None not in (r.gradient_deg_per_g, r.intercept_deg):
                x = np.array(r.fit_ay_g, float)
                ax.plot(x, r.intercept_deg + r.gradient_deg_per_g * x, color=COLOUR[d],
                        lw=5, alpha=0.5, solid_capstyle="butt",
                        label=f"{lab}: fit {r.gradient_deg_per_g:.3f} deg/g")
            if r.static_ay_g:
                keep = _arr(r.static_ay_g) <= 1.15 * xmax
                k = _verified(runs[d].quantities)
                ax.plot(_arr(r.static_ay_g)[keep], _arr(r.static_excess_steer_deg)[keep],
                        ls="none", marker="o", ms=4, mfc="none", color=COLOUR[d],
                        label=f"{lab}: quasi-static ramp" + (
                            f" ({k:.3f} deg/g at a_y → 0)" if k is not None else ""))
        for d in ds:
            r = runs[d].ramp
            if r is not None and r.condensed_deg_per_g is not None:
                x = np.array([0.0, 1.05 * xmax])
                ax.plot(x, r.condensed_deg_per_g * x, color=COLOUR[d], ls=":", lw=1.4,
                        label=f"{_label(d, len(ds) == 1)}: condensed "
                              f"{r.condensed_deg_per_g:.3f} deg/g")
        ax.axhline(0, color="0.6", lw=0.6)
        ax.set_xlim(0, 1.05 * xmax if xmax > 0 else None)
        ax.set_title(s, fontsize=8)
        _finish(ax, "lateral acceleration a_y [g]", "excess steer δ_f − L·r/U [deg]")
        ax.legend(fontsize=6, loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=1,
                  frameon=False)
    return fig


def _verified(quantities: dict):
    """The verified understeer gradient (the quasi-static ramp's) among a state's
    quantities."""
    return next((v for n, v in quantities.items()
                 if n.partition("@")[0] == "handling.understeer_gradient_deg_per_g"), None)


STEP_PANELS = (("steer_sw_deg", "steering wheel [deg]", 0.55),
               ("yaw_rate_deg_s", "yaw rate [deg/s]", 1.0),
               ("ay_g", "lateral acceleration [g]", 1.0),
               ("roll_deg", "roll [deg]\n(+ left side up)", 1.0))


def step(part) -> Figure | None:
    """Per load state (a column): the steering-wheel angle (small), yaw rate, lateral
    acceleration and roll against time."""
    states = [s for s, r in part.states.items() if any(x.step for x in r.values())]
    if not states:
        return None
    n = len(states)
    fig = _fig(6.4)
    axes = fig.subplots(len(STEP_PANELS), n, squeeze=False, sharex="col",
                        gridspec_kw={"height_ratios": [p[2] for p in STEP_PANELS]})
    _layout(fig, len(STEP_PANELS), n, bottom=0.15, left=0.8, gap_x=0.8, gap_y=0.25,
            titles=True)
    for col, s in enumerate(states):
        runs = part.states[s]
        ds = designs(runs)
        for row, (key, lab, _) in enumerate(STEP_PANELS):
            ax = axes[row, col]
            for d in ds:
                r = runs[d].step
                if r is not None:
                    _plot(ax, r.t_s, getattr(r, key), d, label=_label(d, len(ds) == 1))
            ax.axhline(0, color="0.6", lw=0.6)
            _finish(ax, "time [s]" if row == len(STEP_PANELS) - 1 else "", lab)
            ax.yaxis.label.set_fontsize(7)
            if row < len(STEP_PANELS) - 1:
                ax.tick_params(labelbottom=False)
        axes[0, col].set_title(s, fontsize=8)
    fig.legend(*axes[1, 0].get_legend_handles_labels(), loc="lower center", ncol=2,
               fontsize=7, frameon=False)
    return fig


def lane(part, state: str) -> Figure | None:
    """One load state's lane change: the CG's path in plan with the lanes and the
    cones (hit ones red), y drawn Y_STRETCH times the scale of x; below, the
    steering-wheel angle and the yaw rate over the distance."""
    runs = part.states[state]
    ds = [d for d in designs(runs) if runs[d].lane is not None]
    if not ds:
        return None
    ref = runs[ds[-1]].lane
    cones = np.array(ref.cones, float)
    ys = np.concatenate([cones[:, 1]] + [_arr(runs[d].lane.y_m) for d in ds])
    ylo, yhi = np.nanmin(ys) - 0.6, np.nanmax(ys) + 0.6
    # inches: the plan's height follows from the stretch (x and y to scale but for it)
    left, right, top, gap, panel, foot = 0.8, 0.12, 0.12, 0.15, 1.0, 0.95
    W = 7.0
    plan = (yhi - ylo) * (W - left - right) / (LANE_X[1] - LANE_X[0]) * Y_STRETCH
    H = top + plan + 2 * (gap + panel) + foot
    fig = _fig(H, W)

    def box(y_top, h):
        return [left / W, 1 - (y_top + h) / H, (W - left - right) / W, h / H]
    ax = fig.add_axes(box(top, plan))
    axes = [ax, fig.add_axes(box(top + plan + gap, panel), sharex=ax),
            fig.add_axes(box(top + plan + 2 * gap + panel, panel), sharex=ax)]
    for x0, x1, yr, yl in ref.lanes:
        ax.fill_between([x0, x1], [yr] * 2, [yl] * 2, color="0.9", lw=0)
    ax.plot(cones[:, 0], cones[:, 1], ls="none", marker="^", ms=3.5, color="#ff7f0e",
            label="cone")
    for d in ds:
        ln = runs[d].lane
        lab = _label(d, len(ds) == 1)
        hits = f"{ln.cones_hit} cone" + ("" if ln.cones_hit == 1 else "s")
        _plot(ax, ln.x_m, ln.y_m, d, label=f"{lab}: CG path ({hits} hit)")
        hit = np.array(ln.cones, float)[np.array(ln.hit, bool)]
        if hit.size:
            ax.plot(hit[:, 0], hit[:, 1], ls="none", ms=7 if d == "baseline" else 5,
                    marker="o", mfc="none" if d == "baseline" else HIT, mec=HIT,
                    label=f"cone hit ({lab})")
    ax.set_ylim(ylo, yhi)
    ax.set_xlim(*LANE_X)
    _finish(ax, "", "y [m] (+ left)")
    for axis, key, lab in ((axes[1], "steer_sw_deg", "steering wheel [deg]"),
                           (axes[2], "yaw_rate_deg_s", "yaw rate [deg/s]")):
        for d in ds:
            _plot(axis, runs[d].lane.x_m, getattr(runs[d].lane, key), d)
        axis.axhline(0, color="0.6", lw=0.6)
        for x0, x1, *_ in ref.lanes:
            axis.axvspan(x0, x1, color="0.92", lw=0)
        _finish(axis, "distance X [m]" if axis is axes[2] else "", lab)
    for axis in axes[:2]:
        axis.tick_params(labelbottom=False)
    fig.legend(*ax.get_legend_handles_labels(), loc="lower center", ncol=3, fontsize=7,
               frameon=False)
    return fig
