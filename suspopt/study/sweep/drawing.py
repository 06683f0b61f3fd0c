"""Drawing a sweep's figures (matplotlib): one task per figure, given as plain data by
:func:`.plots.plot_jobs` and written to the SVG, PDF and PNG files it names; run in the
sweep's worker processes or in the sweep's own."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import BoundaryNorm, Normalize  # noqa: E402
from matplotlib.ticker import MaxNLocator, ScalarFormatter  # noqa: E402

DPI = {"png": 110, "svg": 150, "pdf": 150}   # in SVG and PDF: the rasterised point clouds
PAD_INCHES = 0.1           # around the tight frame (matplotlib's default)
LEVELS = 8                 # at most this many colour bands in a coloured point cloud
ROUND_STEPS = [1, 2, 2.5, 5, 10]


def draw(job: dict) -> None:
    """Draw ``job`` (a :func:`.plots.plot_jobs` entry) and write its files."""
    fig = _FIGURES[job["draw"]](job)
    try:
        # the tight frame found once (a layout pass without drawing), not once per format
        fig.draw_without_rendering()
        bbox = fig.get_tightbbox().padded(PAD_INCHES)
        for ext, path in job["paths"].items():
            fig.savefig(path, format=ext, dpi=DPI[ext], bbox_inches=bbox)
    finally:
        plt.close(fig)


def _curves(job):
    lo, hi = job["colour_range"]
    norm = Normalize(lo, hi if hi > lo else lo + 1)
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for x, y, c in job["lines"]:
        ax.plot(x, y, lw=0.8, alpha=0.7, color=plt.cm.viridis(norm(c)))
    ax.set_xlabel("wheel travel [mm] (+ bump)")
    ax.set_ylabel(job["ylabel"])
    ax.grid(alpha=0.3)
    _colorbar(fig, plt.cm.ScalarMappable(norm=norm, cmap="viridis"), ax, job["clabel"])
    ax.set_title(job["title_text"])
    return fig


def _vs(job):
    ys = job["ys"]
    fig, axes = plt.subplots(len(ys), 1, figsize=(6.4, 2.2 * len(ys)), sharex=True,
                             squeeze=False)
    for ax, (label, y) in zip(axes[:, 0], ys):
        bands = _dots(ax, job["x"], y, job["c"])
        ax.set_ylabel(label, fontsize=8)
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel(job["xlabel"])
    axes[0, 0].set_title(f"against {job['xlabel']}")
    if bands is not None:
        _colorbar(fig, bands, list(axes[:, 0]), job["clabel"])
    return fig


def _tornado(job):
    bars, names = job["bars"], job["names"]
    fig, axes = plt.subplots(len(bars), 1, figsize=(7.0, len(bars) * (
        0.7 + 0.35 * len(names))), squeeze=False)
    for ax, (label, e) in zip(axes[:, 0], bars):
        e = np.asarray(e, float)
        order = np.argsort(np.abs(e))
        ax.barh([names[k] for k in order], e[order],
                color=["#c44" if v < 0 else "#48c" for v in e[order]])
        ax.axvline(0, color="k", lw=0.6)
        ax.set_title(label, fontsize=8, loc="left")
        ax.tick_params(axis="y", labelsize=7)
    axes[-1, 0].set_xlabel("change over each parameter's swept range (linear fit), "
                           "in the quantity's unit", fontsize=8)
    fig.tight_layout()
    return fig


def _pareto(job):
    a, b, front = job["a"], job["b"], job["front"]
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    bands = _dots(ax, a, b, job["c"], size=3.0, alpha=0.6)
    ax.plot(a[front], b[front], "r.-", lw=1.2, label=f"Pareto front ({len(front)})")
    ax.set_xlabel(job["xlabel"])
    ax.set_ylabel(job["ylabel"])
    ax.grid(alpha=0.3)
    ax.legend()
    _colorbar(fig, bands, ax, job["clabel"])
    return fig


_FIGURES = {"curves": _curves, "vs": _vs, "tornado": _tornado, "pareto": _pareto}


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
    return plt.cm.ScalarMappable(norm=BoundaryNorm(edges, levels), cmap=cmap)


def band_edges(lo: float, hi: float, levels: int = LEVELS) -> np.ndarray:
    """At most ``levels`` colour bands covering [lo, hi] whose edges are round numbers
    (steps of 1, 2, 2.5 or 5 times a power of ten): the colour bar's ticks read "20,
    25, 30", not the range cut in eight ("23.12, 26.25")."""
    hi = hi if hi > lo else lo + 1.0
    edges = MaxNLocator(nbins=levels, steps=ROUND_STEPS).tick_values(lo, hi)
    first = np.nonzero(edges <= lo)[0][-1]            # the locator may add edges beyond
    last = np.nonzero(edges >= hi)[0][0]
    return edges[first:last + 1]


def _colorbar(fig, mappable, ax, label):
    """A colour bar whose ticks are a handful of round numbers, written without an
    offset (the values read as they are)."""
    bar = fig.colorbar(mappable, ax=ax, label=label)
    if isinstance(mappable.norm, BoundaryNorm):
        bar.set_ticks(mappable.norm.boundaries)
    else:
        bar.locator = MaxNLocator(nbins=6, steps=ROUND_STEPS)
    bar.formatter = ScalarFormatter(useOffset=False)
    bar.update_ticks()
    return bar
