"""A sweep's plots, saved as SVG, PDF and PNG in its output folder, with an index for
reports.

- ``curves_<axle>_<metric>``: the metric over wheel travel, one line per point, coloured
  by the first swept parameter (the overlay engineers ask for: "change the springs
  from X to Y and overlay the results");
- ``vs_<parameter>``: the main quantities against each swept parameter, coloured by
  another;
- ``tornado``: each parameter's effect on each main quantity over the swept ranges (the
  change of a linear least-squares fit from the parameter's low to its high end, the
  others at their means: a global sensitivity, valid for grids and Latin hypercubes);
- ``pareto``: the two ``[sweep] pareto`` quantities, the non-dominated points joined.

The main quantities: the pareto pair, then the quantities with the largest relative
spread over the sweep (at most four in all). Only points with status "ok" are plotted.
"""

from __future__ import annotations

import re

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

DPI = {"png": 110, "svg": 150, "pdf": 150}   # in SVG and PDF: the rasterised point clouds
PAD_INCHES = 0.1           # around the tight frame (matplotlib's default)
MAX_LINES = 200            # curve overlays: at most this many points (evenly chosen)
MAIN = 4
LEVELS = 8                 # at most this many colour bands in a coloured point cloud


def _dots(ax, x, y, c=None, size=2.5, alpha=1.0):
    """A point cloud, coloured by ``c`` in bands of round edges (:func:`band_edges`):
    one marker line per band, several times faster than a scatter of thousands of
    individually coloured points, and rasterised in SVG and PDF (thousands of vector
    markers are slow to write and to display; the axes and text stay vector). Returns
    the bands' colour map for a colour bar (None without ``c``)."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    if c is None:
        ax.plot(x, y, "o", ms=size, ls="none", color="#3465a4", alpha=alpha,
                rasterized=True)
        return None
    c = np.asarray(c, float)
    edges = band_edges(float(np.nanmin(c)), float(np.nanmax(c)))
    levels = len(edges) - 1
    band = np.clip(np.searchsorted(edges, c, side="right") - 1, 0, levels - 1)
    cmap = plt.get_cmap("viridis", levels)
    for k in range(levels):
        m = band == k
        if m.any():
            ax.plot(x[m], y[m], "o", ms=size, ls="none", color=cmap(k), alpha=alpha,
                    rasterized=True)
    return plt.cm.ScalarMappable(norm=matplotlib.colors.BoundaryNorm(edges, levels),
                                 cmap=cmap)


def band_edges(lo: float, hi: float, levels: int = LEVELS) -> np.ndarray:
    """At most ``levels`` colour bands covering [lo, hi] whose edges are round numbers
    (steps of 1, 2, 2.5 or 5 times a power of ten): the colour bar's ticks read "20,
    25, 30", not the range cut in eight ("23.12, 26.25")."""
    from matplotlib.ticker import MaxNLocator

    hi = hi if hi > lo else lo + 1.0
    edges = MaxNLocator(nbins=levels, steps=[1, 2, 2.5, 5, 10]).tick_values(lo, hi)
    first = np.nonzero(edges <= lo)[0][-1]            # the locator may add edges beyond
    last = np.nonzero(edges >= hi)[0][0]
    return edges[first:last + 1]


def _colorbar(fig, mappable, ax, label):
    """A colour bar whose ticks are at most a handful of round numbers, formatted
    without an offset (the values read as they are)."""
    from matplotlib.ticker import MaxNLocator, ScalarFormatter

    bar = fig.colorbar(mappable, ax=ax, label=label)
    norm = mappable.norm
    if isinstance(norm, matplotlib.colors.BoundaryNorm):
        edges = norm.boundaries
        step = max(1, int(np.ceil((len(edges) - 1) / LEVELS)))
        bar.set_ticks(edges[::step])
    else:
        bar.locator = MaxNLocator(nbins=6, steps=[1, 2, 2.5, 5, 10])
    bar.formatter = ScalarFormatter(useOffset=False)
    bar.update_ticks()
    return bar


def axis_label(name: str, unit: str) -> str:
    """A column's name as an axis reads it: the words of its name without the unit
    suffix the naming rule gives it, the load state in parentheses, the unit in
    brackets ("roll_gradient_deg_per_g@laden", "deg/g" -> "roll gradient (laden)
    [deg/g]"; "axle.front.spring_rate_N_per_mm" -> "front spring rate [N/mm]")."""
    if name.startswith("targets."):             # a target's goal: "targets.<name>.<field>"
        target, _, goal = name[len("targets."):].rpartition(".")
        unitless = axis_label(target, unit).removesuffix(f" [{unit}]" if unit else "")
        return f"{unitless}, target {goal}" + (f" [{unit}]" if unit else "")
    base, _, state = name.partition("@")
    base = base.removeprefix("axle.")
    if unit and unit != "-":
        s = unit.replace("km/h", "kmh").replace("%", "pct").replace("Hz", "hz")
        s = "_" + re.sub(r"^1/", "per_", s).replace("/", "_per_").replace(" ", "_")
        for suffix in (s, s.replace("_per_s2", "_s2")):
            if base.endswith(suffix) and len(base) > len(suffix):
                base = base[:-len(suffix)]
                break
    words = base.replace(".", " ").replace("_", " ")
    return words + (f" ({state})" if state else "") + (f" [{unit}]" if unit else "")


def _safe(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", name).strip("_")[:80]


def main_quantities(df, plan) -> list[str]:
    ok = df[df["status"] == "ok"]
    chosen = [q.lstrip("-") for q in (plan.pareto or ())]
    spread = []
    for q in plan.quantities:
        v = ok[q].to_numpy(float)
        v = v[np.isfinite(v)]
        if q in chosen or len(v) < 2:
            continue
        s = np.ptp(v) / max(np.abs(v).mean(), 1e-12)
        if s > 1e-9:
            spread.append((s, q))
    chosen += [q for _, q in sorted(spread, reverse=True)]
    return chosen[:MAIN]


def pareto_mask(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Points no other point beats in both a and b (both minimised)."""
    order = np.lexsort((b, a))
    keep = np.zeros(len(a), bool)
    best = np.inf
    for k in order:
        if b[k] < best:
            keep[k] = True
            best = b[k]
    return keep


def make_plots(df, curves, plan, tx, outs, folder) -> list[dict]:
    """Write every plot (SVG, PDF and PNG) in the transaction; return the index entries
    (the design report embeds the SVG in HTML and the PDF in its PDF)."""
    ok = df[df["status"] == "ok"]
    index = []

    def label(name):
        return axis_label(name, plan.units.get(name, ""))

    def save(fig, stem, kind, title, **extra):
        files = {}
        # the tight frame found once (a layout pass without drawing), not once per format
        fig.draw_without_rendering()
        bbox = fig.get_tightbbox().padded(PAD_INCHES)
        for ext in ("svg", "pdf", "png"):
            path = outs.add(folder / f"{stem}.{ext}", key="out")
            with tx.temp_path(path) as tmp:
                fig.savefig(tmp, format=ext, dpi=DPI[ext], bbox_inches=bbox)
            files[ext] = path.name
        plt.close(fig)
        index.append({"kind": kind, "title": title, "files": files, **extra})

    if ok.empty:
        return index
    first = plan.paths[0]
    colour = ok[first].to_numpy(float)
    norm = plt.Normalize(colour.min(), colour.max() if np.ptp(colour) else colour.min() + 1)
    if curves is not None and len(curves):
        ids = ok["point_id"].to_numpy()
        if len(ids) > MAX_LINES:
            ids = ids[np.linspace(0, len(ids) - 1, MAX_LINES).astype(int)]
        sel = curves[curves["point_id"].isin(ids)]
        cval = dict(zip(ok["point_id"], colour))
        for name in plan.curves:
            part = sel[sel["curve"] == name]
            fig, ax = plt.subplots(figsize=(6.4, 4.2))
            for pid, g in part.groupby("point_id"):
                ax.plot(g["travel_mm"], g["value"], lw=0.8, alpha=0.7,
                        color=plt.cm.viridis(norm(cval[pid])))
            ax.set_xlabel("wheel travel [mm] (+ bump)")
            ax.set_ylabel(label(name))
            ax.grid(alpha=0.3)
            _colorbar(fig, plt.cm.ScalarMappable(norm=norm, cmap="viridis"), ax,
                      label(first))
            ax.set_title(f"{label(name)} over travel, {len(ids)} points")
            save(fig, f"curves_{_safe(name)}", "overlay", f"{name} over wheel travel",
                 x="travel_mm", y=name, colour=first)
    mains = main_quantities(df, plan)
    if mains:
        for path in plan.paths:
            fig, axes = plt.subplots(len(mains), 1, figsize=(6.4, 2.2 * len(mains)),
                                     sharex=True, squeeze=False)
            x = ok[path].to_numpy(float)
            other = [p for p in plan.paths if p != path]
            c = ok[other[0]].to_numpy(float) if other else None
            for ax, q in zip(axes[:, 0], mains):
                bands = _dots(ax, x, ok[q], c)
                ax.set_ylabel(label(q), fontsize=8)
                ax.grid(alpha=0.3)
            axes[-1, 0].set_xlabel(label(path))
            axes[0, 0].set_title(f"against {label(path)}")
            if bands is not None:
                _colorbar(fig, bands, list(axes[:, 0]), label(other[0]))
            save(fig, f"vs_{_safe(path)}", "metric_vs_parameter", f"quantities against {path}",
                 x=path, y=mains)
        effects = sensitivity(ok, plan.paths, mains)
        if effects is not None:
            fig, axes = plt.subplots(len(mains), 1, figsize=(7.0, len(mains) * (
                0.7 + 0.35 * len(plan.paths))), squeeze=False)
            for ax, q in zip(axes[:, 0], mains):
                e = effects[q]
                order = np.argsort(np.abs(e))
                ax.barh([plan.paths[k] for k in order], e[order],
                        color=["#c44" if v < 0 else "#48c" for v in e[order]])
                ax.axvline(0, color="k", lw=0.6)
                ax.set_title(label(q), fontsize=8, loc="left")
                ax.tick_params(axis="y", labelsize=7)
            axes[-1, 0].set_xlabel("change over each parameter's swept range (linear fit), "
                                   "in the quantity's unit", fontsize=8)
            fig.tight_layout()
            save(fig, "tornado", "tornado", "sensitivity of the main quantities",
                 y=mains, effects={q: dict(zip(plan.paths, map(float, effects[q])))
                                   for q in mains})
    if plan.pareto:
        (qa, sa), (qb, sb) = [(q.lstrip("-"), -1.0 if q.startswith("-") else 1.0)
                              for q in plan.pareto]
        a, b = ok[qa].to_numpy(float), ok[qb].to_numpy(float)
        fin = np.isfinite(a) & np.isfinite(b)
        keep = np.zeros(len(a), bool)
        keep[fin] = pareto_mask(sa * a[fin], sb * b[fin])
        fig, ax = plt.subplots(figsize=(6.4, 4.6))
        bands = _dots(ax, a, b, colour, size=3.0, alpha=0.6)
        front = np.nonzero(keep)[0]
        front = front[np.argsort(a[front])]
        ax.plot(a[front], b[front], "r.-", lw=1.2, label=f"Pareto front ({len(front)})")
        ax.set_xlabel(label(qa) + (" (maximised)" if sa < 0 else ""))
        ax.set_ylabel(label(qb) + (" (maximised)" if sb < 0 else ""))
        ax.grid(alpha=0.3)
        ax.legend()
        _colorbar(fig, bands, ax, label(first))
        save(fig, "pareto", "pareto", f"{qa} against {qb}", x=qa, y=qb,
             front=[int(i) for i in ok["point_id"].to_numpy()[front]])
    return index


def sensitivity(ok, paths, quantities):
    """Per quantity: each parameter's effect over its range (a linear least-squares
    fit's slope times the parameter's swept range), or None if too few points."""
    X = ok[list(paths)].to_numpy(float)
    if len(X) < len(paths) + 2:
        return None
    span = np.ptp(X, axis=0)
    span[span == 0] = 1.0
    Z = (X - X.mean(axis=0)) / span
    A = np.hstack([Z, np.ones((len(Z), 1))])
    out = {}
    for q in quantities:
        y = ok[q].to_numpy(float)
        good = np.isfinite(y)
        if good.sum() < len(paths) + 2:
            out[q] = np.zeros(len(paths))
            continue
        coef, *_ = np.linalg.lstsq(A[good], y[good], rcond=None)
        out[q] = coef[:-1]
    return out
