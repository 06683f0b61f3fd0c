"""The kinematics plot sheet: the curves a chassis engineer reads first."""

from __future__ import annotations

import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

from ..atomic import write_file  # noqa: E402

PANELS = (("camber_deg", "camber [deg]"), ("toe_deg", "toe [deg] (+ in)"),
          ("track_change_mm", "track change [mm]"), ("rc_height_mm", "roll-centre height [mm]"),
          ("spring_mr", "spring motion ratio [-]"), ("caster_deg", "caster [deg]"),
          ("scrub_radius_mm", "scrub radius [mm]"), ("kpi_deg", "KPI [deg]"))
LEGEND_MAX = 8          # curves a legend lists; more of one input: a colour bar
AXES = (("travel_mm", "wheel travel [mm] (+ bump)"), ("rack_mm", "rack travel [mm] (+ left)"),
        ("roll_deg", "body roll [deg] (+ left up)"))


def plot_sheet(df: pd.DataFrame, path: str | os.PathLike, title: str = "", *, tx=None) -> None:
    """Write the sheet (PNG, PDF or SVG by suffix) for a sweep table: on its own
    (atomically), or staged in an output transaction ``tx`` (:mod:`suspopt.atomic`)."""
    x, xlabel = next(((c, lab) for c, lab in AXES if df[c].nunique() > 1), AXES[0])
    panels = list(PANELS)
    if df["roll_deg"].nunique() > 1 and "axle_rc_height_mm" in df:
        # in roll the corner's symmetric construction is not the axle's roll centre
        panels[3] = ("axle_rc_height_mm", "axle roll-centre height [mm]")
    others = [c for c, _ in AXES if c != x and df[c].nunique() > 1]
    fig, axes = plt.subplots(2, 4, figsize=(15, 7.5), constrained_layout=True)
    groups = list(df.groupby(others)) if others else [((), df)]
    # many curves of one other input: coloured by its value, a colour bar for the key
    shade = len(others) == 1 and len(groups) > LEGEND_MAX
    if shade:
        values = [float(k[0] if isinstance(k, tuple) else k) for k, _ in groups]
        norm = matplotlib.colors.Normalize(min(values), max(values))
        cmap = matplotlib.colormaps["viridis"]
    for key, g in groups:
        key = key if isinstance(key, tuple) else (key,)
        label = ", ".join(f"{c} {v:g}" for c, v in zip(others, key)) or None
        g = g.sort_values(x)
        color = cmap(norm(float(key[0]))) if shade else None
        for ax, (col, ylabel) in zip(axes.flat, panels):
            ax.plot(g[x], g[col], marker="." if len(g) < 30 else None, label=label,
                    color=color)
    for ax, (col, ylabel) in zip(axes.flat, panels):
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
        ax.axvline(0, color="0.6", lw=0.8)
        if df[col].isna().all():                # e.g. caster of a non-steered trailing arm
            ax.text(0.5, 0.5, "undefined for this corner\n(the reason: --json \"undefined\")",
                    transform=ax.transAxes, ha="center", va="center", color="0.4")
        lo, hi = ax.get_ylim()
        if hi - lo < 1e-6:                      # a flat curve: show a sensible band
            mid = 0.5 * (hi + lo)
            ax.set_ylim(mid - 1, mid + 1)
    if shade:
        bar = fig.colorbar(matplotlib.cm.ScalarMappable(norm=norm, cmap=cmap),
                           ax=axes, shrink=0.6, pad=0.01)
        bar.set_label(dict(AXES)[others[0]])
    elif others and len(groups) <= LEGEND_MAX:
        axes.flat[0].legend(fontsize=7)
    elif others:                                # several inputs, many curves: below
        fig.legend(*axes.flat[0].get_legend_handles_labels(), loc="outside lower center",
                   ncol=6, fontsize=6)
    fig.suptitle(title or "suspopt kinematics", parse_math=False)   # a name is text, not TeX
    fmt = os.path.splitext(str(path))[1][1:].lower() or "png"
    try:
        with write_file(path, "wb", tx=tx) as f:
            fig.savefig(f, dpi=110, format=fmt)
    finally:
        plt.close(fig)

