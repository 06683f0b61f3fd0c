"""Running a sweep: batches of points on local worker processes or a Dask cluster, each
finished batch committed to the store as it arrives, the exports written at the end.

Workers receive the plan's description (the study file, its digest, the paths and
columns: a few hundred bytes) and their batch of point values; each builds its
evaluator once -- loading the study and building the CasADi functions, whose compiled
libraries come from the checksummed on-disk cache (:mod:`suspopt.kinematics.compiled`)
-- and keeps it for every later batch of the same sweep. No CasADi object is pickled.
Local workers are spawned processes (safe on every platform, no fork of a process
holding CasADi state); with ``dask`` the same task function runs on the cluster's
workers, which must see the study files at the same paths.

Only the parent process writes the store; a batch is committed in one transaction, so
a sweep killed at any moment keeps every committed point once, and ``resume`` computes
only the points not stored yet (the plan's digest must match the store's).
"""

from __future__ import annotations

import math
import os
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..atomic import OutputSet
from ..errors import InputError
from .loader import Study, load_study
from .sweep_eval import evaluator, output_names
from .sweep_points import Plan
from .sweep_store import STORE, Store

CSV, CURVES_CSV, PARQUET, PLOTS_JSON = ("sweep.csv", "sweep_curves.csv", "sweep.parquet",
                                        "plots.json")
MAX_BATCH = {"analyse": 2000, "optimise": 50}

_EVALUATORS: dict[str, object] = {}      # per worker process: plan digest -> evaluator


def _evaluator(spec: dict):
    key = spec["digest"]
    if key not in _EVALUATORS:
        study = load_study(spec["study_file"])
        if study.sha256 != spec["study_sha256"]:
            raise InputError("the study file changed since the sweep started",
                             file=spec["study_file"])
        meta = {k: v for k, v in spec.items() if k not in ("digest", "bounds")}
        for k in ("paths", "quantities", "curves"):
            meta[k] = tuple(meta[k])
        meta["travel_mm"] = tuple(meta["travel_mm"]) if meta["travel_mm"] else None
        meta["pareto"] = tuple(meta["pareto"]) if meta["pareto"] else None
        plan = Plan(points=np.array(spec["bounds"], float), **meta)
        _EVALUATORS.clear()                  # one sweep at a time per worker
        _EVALUATORS[key] = evaluator(study, plan)
    return _EVALUATORS[key]


#: one batch at a time per process: a Dask worker runs tasks on several threads, and
#: CasADi's building of functions, the evaluator's caches and the IPOPT instance an
#: optimise sweep reuses are not thread-safe (parallel work needs worker processes)
_ONE_AT_A_TIME = threading.Lock()


def run_batch(spec: dict, ids, X):
    """The task: evaluate one batch of points (in a worker). Returns (batch, seconds it
    took, the worker's process id); the seconds leave out building the evaluator."""
    with _ONE_AT_A_TIME:
        ev = _evaluator(spec)
        t0 = time.perf_counter()
        b = ev.run(list(ids), np.asarray(X, float))
        return b, time.perf_counter() - t0, os.getpid()


def worker_spec(plan: Plan) -> dict:
    spec = plan.meta()
    spec["digest"] = plan.digest()
    spec["bounds"] = [plan.points.min(axis=0).tolist(), plan.points.max(axis=0).tolist()] \
        if plan.n else []
    return spec


@dataclass
class SweepOutcome:
    folder: Path
    total: int
    computed: int            # points computed by this run (the rest were stored already)
    frame: object = None     # the pandas DataFrame of every point
    files: dict = field(default_factory=dict)
    plots: list = field(default_factory=list)
    seconds: float = 0.0
    busy_s: float = 0.0      # the busiest worker's time evaluating its batches
    warnings: list = field(default_factory=list)     # suspicious, not wrong

    @property
    def failed(self) -> int:
        return int((self.frame["status"] != "ok").sum()) if self.frame is not None else 0


def prepare(study: Study, plan: Plan, out_dir, *, resume: bool = False):
    """The outputs checked and the store opened before any work: (outputs, files, store,
    the point ids still to compute)."""
    outs = OutputSet(inputs=[study.file] + [f for hp in study.hardpoints.values()
                                            for f in hp.sources])
    folder = outs.add_folder(out_dir, key="out")
    files = {k: outs.add(folder / k, key="out") for k in (CSV, PARQUET, PLOTS_JSON)}
    if plan.curves:
        files[CURVES_CSV] = outs.add(folder / CURVES_CSV, key="out")
    path = folder / STORE
    meta = {"digest": plan.digest(), "study_file": study.file, "study": study.name,
            "study_sha256": study.sha256, "mode": plan.mode, "method": plan.method,
            "paths": list(plan.paths), "units": plan.units,
            "outputs": output_names(study, plan), "curves": list(plan.curves),
            "travel": plan.travel().tolist(), "n_points": plan.n,
            "pareto": list(plan.pareto) if plan.pareto else None}
    if path.exists():
        if not resume:
            raise InputError(f"{str(path)!r} holds a sweep already: --resume continues it, "
                             "or choose another --out", key="out")
        store = Store(path)
        if store.meta().get("digest") != meta["digest"]:
            store.close()
            raise InputError(f"{str(path)!r} holds another sweep (other study, points or "
                             "columns): it cannot be resumed with this one", key="resume")
    else:
        folder.mkdir(parents=True, exist_ok=True)
        store = Store(path, create=True)
        if not store.meta():
            store.start(meta)
    done = store.done()
    todo = [i for i in range(plan.n) if i not in done]
    return outs, files, store, todo


def batches(plan: Plan, todo: list[int], workers: int) -> list[list[int]]:
    """Runs of consecutive point ids (neighbours: an optimise batch warm-starts along
    it), about four per worker, at most MAX_BATCH (or the plan's batch) each."""
    if not todo:
        return []
    size = plan.batch or max(1, min(MAX_BATCH[plan.mode],
                                    math.ceil(len(todo) / (4 * max(workers, 1)))))
    out, cur = [], []
    for i in todo:
        if cur and (len(cur) >= size or i != cur[-1] + 1):
            out.append(cur)
            cur = []
        cur.append(i)
    out.append(cur)
    return out


def run_sweep(study: Study, plan: Plan, out_dir, *, workers: int | None = None,
              dask: str | None = None, resume: bool = False, progress=None,
              plots: bool = True) -> SweepOutcome:
    """Run (or resume) the sweep, commit every batch as it finishes, then export
    sweep.csv, sweep.parquet, the curves and the plots. ``progress(done, total)``."""
    t0 = time.perf_counter()
    outs, files, store, todo = prepare(study, plan, out_dir, resume=resume)
    folder = store.path.parent
    try:
        workers = workers or default_workers()
        spec = worker_spec(plan)
        jobs = batches(plan, todo, 1 if dask is None and workers == 1 else workers)
        done = plan.n - len(todo)
        if progress:
            progress(done, plan.n)
        busy: dict = {}
        warnings: list = []
        for ids, (batch, secs, pid) in _execute(spec, plan, jobs, workers, dask, warnings):
            busy[pid] = busy.get(pid, 0.0) + secs
            store.commit(batch, plan.points[ids], secs)
            done += len(ids)
            if progress:
                progress(done, plan.n)
        frame = store.frame()
        curves = store.curves() if plan.curves else None
    finally:
        store.close()
    outcome = SweepOutcome(folder, plan.n, len(todo), frame,
                           busy_s=max(busy.values(), default=0.0), warnings=warnings)
    _export(outcome, plan, outs, files, curves, plots)
    outcome.seconds = time.perf_counter() - t0
    return outcome


def default_workers() -> int:
    return max(1, min(os.cpu_count() or 1, 8))


def _execute(spec, plan: Plan, jobs, workers: int, dask: str | None, warnings: list):
    """(ids, (batch, seconds)) for every job, in the order they finish."""
    if dask is not None:
        yield from _on_dask(spec, plan, jobs, dask, warnings)
    elif workers <= 1:
        for ids in jobs:
            yield ids, run_batch(spec, ids, plan.points[ids])
    else:
        import multiprocessing as mp
        from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait

        with ProcessPoolExecutor(max_workers=workers,
                                 mp_context=mp.get_context("spawn")) as pool:
            pending = {pool.submit(run_batch, spec, ids, plan.points[ids]): ids
                       for ids in jobs}
            while pending:
                finished, _ = wait(pending, return_when=FIRST_COMPLETED)
                for f in finished:
                    yield pending.pop(f), f.result()


def _on_dask(spec, plan: Plan, jobs, address: str, warnings: list):
    try:
        from dask.distributed import Client, as_completed
    except ImportError:
        raise InputError("--dask needs dask.distributed (pip install 'dask[distributed]')",
                         key="dask") from None
    try:
        client = address if not isinstance(address, str) else Client(address, timeout="10s")
    except (OSError, TimeoutError, ValueError) as err:
        raise InputError(f"cannot reach the Dask scheduler {address!r}: {err}",
                         key="dask") from None
    own = isinstance(address, str)
    try:
        threaded = {w: n for w, n in client.nthreads().items() if n > 1}
        if threaded:
            warnings.append(
                f"{len(threaded)} Dask worker(s) have several threads and run one batch "
                "at a time each (CasADi and IPOPT are not shared between threads): start "
                "them with --nthreads 1 --nworkers N to use every core")
        futures = {client.submit(run_batch, spec, ids, plan.points[ids], pure=False): ids
                   for ids in jobs}
        for f in as_completed(futures):
            yield futures[f], f.result()
    finally:
        if own:
            client.close()


def _export(outcome: SweepOutcome, plan: Plan, outs: OutputSet, files, curves, plots):
    import io
    import json

    from .sweep_plots import make_plots
    from ..tables import csv_text
    df = outcome.frame
    with outs.transaction() as tx:
        tx.write_text(files[CSV], csv_text(df.drop(columns=["elapsed_s"])))
        with tx.open(files[PARQUET], "wb") as f:
            buf = io.BytesIO()
            df.to_parquet(buf, index=False)
            f.write(buf.getvalue())
        if CURVES_CSV in files:
            tx.write_text(files[CURVES_CSV], csv_text(curves))
        index = make_plots(df, curves, plan, tx, outs, outcome.folder) if plots else []
        tx.write_text(files[PLOTS_JSON], json.dumps({"study": plan.study_file,
                                                     "plots": index}, indent=2) + "\n")
    outcome.files = {k: str(v) for k, v in files.items()}
    outcome.plots = index
