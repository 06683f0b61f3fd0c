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
    groups = df.groupby(others) if others else [((), df)]
    for key, g in groups:
        key = key if isinstance(key, tuple) else (key,)
        label = ", ".join(f"{c} {v:g}" for c, v in zip(others, key)) or None
        g = g.sort_values(x)
        for ax, (col, ylabel) in zip(axes.flat, panels):
            ax.plot(g[x], g[col], marker="." if len(g) < 30 else None, label=label)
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
    if others and len(groups) <= 8:
        axes.flat[0].legend(fontsize=7)
    fig.suptitle(title or "suspopt kinematics", parse_math=False)   # a name is text, not TeX
    fmt = os.path.splitext(str(path))[1][1:].lower() or "png"
    try:
        with write_file(path, "wb", tx=tx) as f:
            fig.savefig(f, dpi=110, format=fmt)
    finally:
        plt.close(fig)

