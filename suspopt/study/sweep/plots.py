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

This module chooses what each figure shows (numbers only, no matplotlib); the figures
are drawn by :mod:`.drawing`, in the sweep's worker processes when it has them (each
figure a task: matplotlib spends most of a figure's time laying out and writing text,
once per format).
"""

from __future__ import annotations

import contextlib
import re
from concurrent.futures import BrokenExecutor

import numpy as np

MAX_LINES = 200            # curve overlays: at most this many points (evenly chosen)
MAIN = 4
FORMATS = ("svg", "pdf", "png")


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


def make_plots(df, curves, plan, tx, outs, folder, pool=None) -> list[dict]:
    """Write every plot (SVG, PDF and PNG) in the transaction; return the index entries
    (the design report embeds the SVG in HTML and the PDF in its PDF). ``pool``: an
    executor (``submit``) whose processes draw the figures, else they are drawn here."""
    from .drawing import draw

    jobs = plot_jobs(df, curves, plan)
    index = []
    with contextlib.ExitStack() as stack:
        for job in jobs:
            files = {}
            for ext in FORMATS:
                path = outs.add(folder / f"{job['stem']}.{ext}", key="out")
                files[ext] = stack.enter_context(tx.temp_path(path))
            job["paths"] = files
            index.append({"kind": job["kind"], "title": job["title"],
                          "files": {ext: f"{job['stem']}.{ext}" for ext in FORMATS},
                          **job.pop("extra")})
        if pool is not None and len(jobs) > 1:
            for job, f in [(job, pool.submit(draw, job)) for job in jobs]:
                try:
                    f.result()
                except BrokenExecutor:           # a worker process lost: drawn here
                    draw(job)
        else:
            for job in jobs:
                draw(job)
    return index


def plot_jobs(df, curves, plan) -> list[dict]:
    """The figures to draw, each as plain data (a task for a worker process): its file
    stem, index entry and what :func:`.drawing.draw` needs."""
    ok = df[df["status"] == "ok"]
    jobs = []

    def label(name):
        return axis_label(name, plan.units.get(name, ""))

    def job(stem, kind, title, extra, **data):
        jobs.append({"stem": stem, "kind": kind, "title": title, "extra": extra, **data})

    if ok.empty:
        return jobs
    first = plan.paths[0]
    colour = ok[first].to_numpy(float)
    if curves is not None and len(curves):
        ids = ok["point_id"].to_numpy()
        if len(ids) > MAX_LINES:
            ids = ids[np.linspace(0, len(ids) - 1, MAX_LINES).astype(int)]
        sel = curves[curves["point_id"].isin(ids)]
        cval = dict(zip(ok["point_id"], colour))
        for name in plan.curves:
            part = sel[sel["curve"] == name]
            lines = [(g["travel_mm"].to_numpy(float), g["value"].to_numpy(float), cval[pid])
                     for pid, g in part.groupby("point_id")]
            job(f"curves_{_safe(name)}", "overlay", f"{name} over wheel travel",
                dict(x="travel_mm", y=name, colour=first), draw="curves", lines=lines,
                colour_range=(float(colour.min()), float(colour.max())),
                ylabel=label(name), clabel=label(first),
                title_text=f"{label(name)} over travel, {len(ids)} points")
    mains = main_quantities(df, plan)
    if mains:
        for path in plan.paths:
            other = [p for p in plan.paths if p != path]
            job(f"vs_{_safe(path)}", "metric_vs_parameter", f"quantities against {path}",
                dict(x=path, y=mains), draw="vs", x=ok[path].to_numpy(float),
                ys=[(label(q), ok[q].to_numpy(float)) for q in mains],
                c=ok[other[0]].to_numpy(float) if other else None,
                xlabel=label(path), clabel=label(other[0]) if other else "")
        effects = sensitivity(ok, plan.paths, mains)
        if effects is not None:
            job("tornado", "tornado", "sensitivity of the main quantities",
                dict(y=mains, effects={q: dict(zip(plan.paths, map(float, effects[q])))
                                       for q in mains}),
                draw="tornado", bars=[(label(q), effects[q]) for q in mains],
                names=[label(p) for p in plan.paths])
    if plan.pareto:
        (qa, sa), (qb, sb) = [(q.lstrip("-"), -1.0 if q.startswith("-") else 1.0)
                              for q in plan.pareto]
        a, b = ok[qa].to_numpy(float), ok[qb].to_numpy(float)
        fin = np.isfinite(a) & np.isfinite(b)
        keep = np.zeros(len(a), bool)
        keep[fin] = pareto_mask(sa * a[fin], sb * b[fin])
        front = np.nonzero(keep)[0]
        front = front[np.argsort(a[front])]
        job("pareto", "pareto", f"{qa} against {qb}",
            dict(x=qa, y=qb, front=[int(i) for i in ok["point_id"].to_numpy()[front]]),
            draw="pareto", a=a, b=b, c=colour, front=front,
            xlabel=label(qa) + (" (maximised)" if sa < 0 else ""),
            ylabel=label(qb) + (" (maximised)" if sb < 0 else ""), clabel=label(first))
    return jobs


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
