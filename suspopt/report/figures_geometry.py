"""The corner drawings: front, side and top views with every hardpoint named, and a 3D
view, baseline and optimised overlaid (:func:`geometry`)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .figures import _fig, _finish, _keys, _legend_below
from .style import DESIGNS_STYLE

if TYPE_CHECKING:
    from matplotlib.figure import Figure

TYRE_WIDTH_MM = 205.0        # the drawings' tyre outline (a sketch: upright, no toe)
NAME_PT = 4.8            # the hardpoints' names: font size [pt]


def _names(ax, pts: dict, i: int, j: int) -> None:
    """Each hardpoint named once in a view (call it with the view's limits final):
    points within 5 % of the view's span of each other share one label, set off away
    from the points' centre, further out where it would overlap a label placed before
    (its box estimated from the text's length: no drawing needed)."""
    xy = {k: np.array([p[i], p[j]]) for k, p in pts.items()}
    span = max(np.ptp(np.array(list(xy.values())), axis=0).max(), 1.0)
    groups: list[list[str]] = []
    for k in xy:
        near = [g for g in groups if np.hypot(*(xy[g[0]] - xy[k])) < 0.05 * span]
        near[0].append(k) if near else groups.append([k])
    centre = np.mean(list(xy.values()), axis=0)
    ax.apply_aspect()
    to_pt = ax.transData + ax.figure.dpi_scale_trans.inverted()
    placed: list[tuple] = []
    for g in groups:
        p = np.mean([xy[k] for k in g], axis=0)
        d = p - centre
        u = d / np.hypot(*d) if np.hypot(*d) > 1e-9 else np.array([0.0, 1.0])
        text = ", ".join(g) if len(g) < 3 else ",\n".join(g)
        lines = text.split("\n")
        w, h = 0.55 * NAME_PT * max(map(len, lines)), 1.25 * NAME_PT * len(lines)
        ha = "left" if u[0] > 0.4 else "right" if u[0] < -0.4 else "center"
        va = "bottom" if u[1] > 0.4 else "top" if u[1] < -0.4 else "center"
        fx, fy = {"left": 0.0, "right": -1.0, "center": -0.5}[ha], \
            {"bottom": 0.0, "top": -1.0, "center": -0.5}[va]
        anchor = 72.0 * to_pt.transform(p)
        for r in (5.0, 10.0, 15.0, 20.0):
            x0, y0 = anchor + r * u + (fx * w, fy * h)
            box = (x0, y0, x0 + w, y0 + h)
            if not any(box[0] < q[2] and q[0] < box[2] and box[1] < q[3] and q[1] < box[3]
                       for q in placed):
                break
        placed.append(box)
        ax.annotate(text, p, xytext=tuple(r * u), textcoords="offset points",
                    fontsize=NAME_PT, color="0.2", ha=ha, va=va)


def _segments(p: dict, links) -> np.ndarray:
    """The links as one polyline, NaN between them (one artist per design and view)."""
    gap = np.full(3, np.nan)
    return np.array([q for a, b in links for q in (p[a], p[b], gap)]).reshape(-1, 3)


def _rc_z(axle, d, cp_z) -> float | None:
    """The design's roll-centre height at the design position, as a z coordinate."""
    c = axle.sweeps.get("travel", {}).get(d)
    if not c or "rc_height_mm" not in c:
        return None
    h = np.interp(0.0, c["x"], [np.nan if v is None else v for v in c["rc_height_mm"]])
    return cp_z + float(h) if np.isfinite(h) else None


#: the drawings' markers besides the hardpoints: (label, marker, size)
MARKS = {"wheel_center": ("wheel centre", "P", 6), "contact": ("contact patch", "^", 5),
         "rc": ("roll centre, dotted: its force line", "D", 4.5)}


def _mark(ax, x, y, key, d):
    label, m, ms = MARKS[key]
    ax.plot(x, y, m, ms=ms, color=DESIGNS_STYLE[d]["color"], ls="none",
            mfc="none" if d == "baseline" else DESIGNS_STYLE[d]["color"],
            label=label if d == "optimised" else None)


def geometry(axle) -> Figure:
    """Front (y-z), side (x-z) and top (x-y) views of one corner, each hardpoint named
    once per view, and a larger 3D view; the key below says what each marker is."""
    from matplotlib.lines import Line2D

    H = 8.0
    fig = _fig(H)
    outer = fig.add_gridspec(2, 1, left=0.09, right=0.985, bottom=1.05 / H, top=1 - 0.22 / H,
                             hspace=0.75 / 3.2, height_ratios=[1, 1.3])
    top_row = outer[0].subgridspec(1, 2, wspace=0.25)
    low_row = outer[1].subgridspec(1, 2, wspace=0.05, width_ratios=[1, 1.45])
    views = (("front view (from ahead)", 1, 2, top_row[0]), ("side view (from the left)",
             0, 2, top_row[1]), ("top view", 0, 1, low_row[0]))
    R = axle.loaded_radius_mm or 0.0
    pts = {d: {k: np.array(v) for k, v in getattr(axle.points, d).items()}
           for d in ("baseline", "optimised")}
    for title, i, j, cell in views:
        ax = fig.add_subplot(cell)
        for d in ("baseline", "optimised"):
            p, st = pts[d], DESIGNS_STYLE[d]
            seg = _segments(p, axle.links)
            ax.plot(seg[:, i], seg[:, j], color=st["color"], ls=st["ls"], lw=st["lw"] * 0.8,
                    alpha=0.75 if d == "baseline" else 1)
            xy = np.array(list(p.values()))
            ax.plot(xy[:, i], xy[:, j], "o", ms=3, color=st["color"], ls="none",
                    mfc="none" if d == "baseline" else st["color"])
            wc = p["wheel_center"]
            _mark(ax, wc[i], wc[j], "wheel_center", d)
            if not R:
                continue
            cp = wc - np.array([0.0, 0.0, R])
            _mark(ax, cp[i], cp[j], "contact", d)
            if (i, j) == (0, 2):                 # the tyre's outline (upright, no toe)
                t = np.linspace(0, 2 * np.pi, 60)
                ax.plot(wc[0] + R * np.cos(t), wc[2] + R * np.sin(t), color=st["color"],
                        lw=0.6, ls=st["ls"], alpha=0.5,
                        label="tyre outline" if d == "optimised" else None)
            else:
                half = {0: R, 1: 0.5 * TYRE_WIDTH_MM, 2: R}
                ax.plot(wc[i] + half[i] * np.array([-1, 1, 1, -1, -1]),
                        wc[j] + half[j] * np.array([-1, -1, 1, 1, -1]), color=st["color"],
                        lw=0.6, ls=st["ls"], alpha=0.5)
            rc = _rc_z(axle, d, cp[2]) if (i, j) == (1, 2) else None
            if rc is not None:
                ax.plot([cp[1], 0.0], [cp[2], rc], color=st["color"], lw=0.7, ls=":")
                _mark(ax, 0.0, rc, "rc", d)
        if j == 2 and R:
            ax.axhline(pts["baseline"]["wheel_center"][2] - R, color="0.4", lw=0.8,
                       label="ground")
        ax.margins(0.12)                          # room for the names at the edges
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_title(title, fontsize=8)
        _finish(ax, "xyz"[i] + " [mm]", "xyz"[j] + " [mm]")
        ax.locator_params(nbins=5)
        _names(ax, pts["optimised"], i, j)
    handles, labels = _keys(fig.axes)
    for d, what in (("optimised", "filled markers"), ("baseline", "hollow markers")):
        st = DESIGNS_STYLE[d]
        handles.insert(0, Line2D([], [], color=st["color"], ls=st["ls"], lw=st["lw"],
                                 marker="o", ms=3, mfc="none" if d == "baseline" else None))
        labels.insert(0, f"{d} ({what})")
    ax = fig.add_subplot(low_row[1], projection="3d")
    for d in ("baseline", "optimised"):
        p, st = pts[d], DESIGNS_STYLE[d]
        ax.plot(*_segments(p, axle.links).T, color=st["color"], ls=st["ls"],
                lw=st["lw"] * 0.8, alpha=0.75 if d == "baseline" else 1)
        xyz = np.array(list(p.values()))
        ax.plot(*xyz.T, "o", ms=2.5, color=st["color"], ls="none",
                mfc="none" if d == "baseline" else st["color"])
    ax.set_title("3D view (ISO 8855: x forward, y left, z up)", fontsize=8)
    for setl, n in ((ax.set_xlabel, "x"), (ax.set_ylabel, "y"), (ax.set_zlabel, "z")):
        setl(f"{n} [mm]", fontsize=7, labelpad=2)
    ax.tick_params(labelsize=6, pad=0)
    ax.locator_params(nbins=4)
    xyz = np.array(list(pts["optimised"].values()))
    ax.set_box_aspect(np.ptp(xyz, axis=0) + 1e-6, zoom=0.86)
    _legend_below(fig, handles, labels, ncol=3)
    return fig
