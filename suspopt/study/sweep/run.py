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
every point not stored yet, wherever the gaps are (the plan's digest must match the
store's, and every file the study reads -- the study, the hardpoint files and the tables
they import, the curve CSVs -- must be unchanged: the store records their SHA-256, and a
worker checks them again when it loads the study).

Faults end in one line (:class:`SweepStopped`, exit 2) that says how many points are
committed: the store unwritable (disk full), the Dask scheduler lost, no Dask worker for
``DASK_IDLE_S``, a local worker process killed. Nothing is written before the Dask
scheduler answers. Local workers die with the sweep process (PR_SET_PDEATHSIG on Linux,
and a thread that polls the parent elsewhere) and hold /dev/null as their standard
streams, so a killed sweep leaves no idle process holding its pipes.
"""

from __future__ import annotations

import itertools
import math
import time
from dataclasses import dataclass, field
from pathlib import Path


from ...atomic import OutputSet
from ...errors import InputError
from ..loader import Study
from .digests import changed_inputs, input_digests, input_files
from .evaluate import output_names
from .executors import Lost, default_workers, executor
from .points import Plan
from .store import STORE, Case, Store, StoreError, check_path
from .workers import run_batch, worker_spec

CSV, CURVES_CSV, PARQUET, PLOTS_JSON = ("sweep.csv", "sweep_curves.csv", "sweep.parquet",
                                        "plots.json")
MAX_BATCH = {"analyse": 2000, "optimise": 50}

class SweepStopped(InputError):
    """The sweep could not go on (the cluster or the workers lost, the store unwritable):
    what was committed is kept and ``--resume`` continues."""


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
    where: str = ""          # where the batches ran (executors: ``where``)

    @property
    def failed(self) -> int:
        return int((self.frame["status"] != "ok").sum()) if self.frame is not None else 0


def prepare(study: Study, plan: Plan, out_dir, *, resume: bool = False):
    """The outputs checked, and an existing store checked and opened (``resume``),
    before any work; nothing is written. Returns (outputs, files, the store's path, its
    meta, the open store or None for a new one)."""
    outs = OutputSet(inputs=list(input_files(study).values()))
    folder = outs.add_folder(out_dir, key="out")
    files = {k: outs.add(folder / k, key="out") for k in (CSV, PARQUET, PLOTS_JSON)}
    if plan.curves:
        files[CURVES_CSV] = outs.add(folder / CURVES_CSV, key="out")
    path = folder / STORE
    meta = {"digest": plan.digest(), "study_file": study.file, "study": study.name,
            "study_sha256": study.sha256, "inputs": input_digests(study),
            "mode": plan.mode, "method": plan.method,
            "paths": list(plan.paths), "units": plan.units,
            "outputs": output_names(study, plan), "curves": list(plan.curves),
            "travel": plan.travel().tolist(), "n_points": plan.n,
            "pareto": list(plan.pareto) if plan.pareto else None}
    check_path(path)
    if not path.exists():
        return outs, files, path, meta, None
    if not resume:
        raise InputError(f"{str(path)!r} holds a sweep already: --resume continues it, "
                         "or choose another --out", key="out")
    store = Store(path)
    try:
        held = store.meta()
        if "inputs" not in held:
            raise InputError(f"{str(path)!r} was written by an older suspopt that did not "
                             "record the study's input files: it cannot be resumed safely",
                             key="resume")
        changed = changed_inputs(held["inputs"], meta["inputs"])
        if changed:
            raise InputError(f"{changed} changed since the sweep in {str(path)!r} started: "
                             "resuming would mix two designs (restore it, or choose another "
                             "--out)", key="resume")
        if held.get("digest") != meta["digest"]:
            raise InputError(f"{str(path)!r} holds another sweep (other study, points or "
                             "columns): it cannot be resumed with this one", key="resume")
    except BaseException:
        store.close()
        raise
    return outs, files, path, meta, store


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
              announce=None, plots: bool = True) -> SweepOutcome:
    """Run (or resume) the sweep, commit every batch as it finishes, then export
    sweep.csv, sweep.parquet, the curves and the plots. ``progress(done, total)``;
    ``announce(where)`` once the workers are reached ("on Dask at tcp://...: 2 workers",
    "on 2 local worker processes", "in this process"; also the outcome's ``where``).
    ``workers`` None: the cores for an optimise sweep; an analysis runs in this process
    unless its points would take it longer than starting workers costs (its first
    points timed here: :func:`_workers_worth_it`).

    Nothing is written before the workers (or the Dask scheduler) are reached. Every
    point not in the store is computed, wherever the gaps are. A sweep that cannot go
    on (the cluster or every worker lost, the store unwritable) stops with one
    :class:`SweepStopped` saying how many points are committed: ``--resume`` continues."""
    t0 = time.perf_counter()
    outs, files, path, meta, store = prepare(study, plan, out_dir, resume=resume)
    folder = path.parent
    warnings: list = []
    busy: dict = {}
    try:
        spec = worker_spec(plan, study)
        stored = store.done() if store is not None else set()
        todo = [i for i in range(plan.n) if i not in stored]
        done = plan.n - len(todo)
        if progress:
            progress(done, plan.n)
        probe = None
        if workers is None and dask is None:
            workers, probe = _workers_worth_it(spec, plan, todo)
        workers = workers or default_workers()        # (Dask: the batches' count)
        with executor(spec, plan, workers, dask, warnings) as ex:   # reached first
            where = ex.where
            if announce:
                announce(where)
            if store is None:
                folder.mkdir(parents=True, exist_ok=True)
                store = Store.create(path, meta)
            rest = todo[len(probe[0]):] if probe else todo
            jobs = batches(plan, rest, 1 if dask is None and workers == 1 else workers)
            results = ex.results(jobs)
            if probe:
                results = itertools.chain([probe], results)
            try:
                for ids, (batch, secs, pid) in results:
                    busy[pid] = busy.get(pid, 0.0) + secs
                    store.record(Case(batch, plan.points[ids], secs))
                    done += len(ids)
                    if progress:
                        progress(done, plan.n)
            except StoreError as err:
                raise SweepStopped(f"{err.reason}: {store.count()} of {plan.n} points are "
                                   "committed; --resume continues once it can write",
                                   file=err.file, key=err.key) from None
            except Lost as err:
                raise SweepStopped(f"{err}: {store.count()} of {plan.n} points are "
                                   "committed; --resume continues", key=ex.key) from None
            frame = store.frame()
            curves = store.curves() if plan.curves else None
            store.close()
            store = None
            outcome = SweepOutcome(folder, plan.n, len(todo), frame,
                                   busy_s=max(busy.values(), default=0.0),
                                   warnings=warnings, where=where)
            # the workers, idle now, draw the figures (none were started for a sweep
            # found complete)
            _export(outcome, plan, outs, files, curves, plots,
                    ex.drawing_pool if todo else None)
    finally:
        if store is not None:
            store.close()
    outcome.seconds = time.perf_counter() - t0
    return outcome


PROBE_POINTS = 100       # an analysis first times this many points in this process
POOL_WORTH_S = 8.0       # and starts worker processes only for more work than this: each
                         # imports suspopt and builds the evaluator (~3 s quiet), so two
                         # workers pay off on two cores beyond about twice that


def _workers_worth_it(spec, plan: Plan, todo: list[int]):
    """The default worker count, and the probe batch (ids, result) if one was run: an
    optimise sweep (seconds a point) always takes the cores; an analysis (thousands of
    designs a second) times its first points here and stays here unless the rest would
    take longer than POOL_WORTH_S."""
    cores = default_workers()
    if plan.mode != "analyse" or cores == 1 or len(todo) <= PROBE_POINTS:
        return (cores if plan.mode != "analyse" else 1), None
    ids = todo[:PROBE_POINTS]
    result = run_batch(spec, ids, plan.points[ids])
    rest_s = result[1] / len(ids) * (len(todo) - len(ids))
    return (1 if rest_s < POOL_WORTH_S else cores), (ids, result)


def _export(outcome: SweepOutcome, plan: Plan, outs: OutputSet, files, curves, plots,
            pool=None):
    import io
    import json

    from .plots import make_plots
    from ...tables import csv_text
    df = outcome.frame
    with outs.transaction() as tx:
        tx.write_text(files[CSV], csv_text(df.drop(columns=["elapsed_s"])))
        with tx.open(files[PARQUET], "wb") as f:
            buf = io.BytesIO()
            df.to_parquet(buf, index=False)
            f.write(buf.getvalue())
        if CURVES_CSV in files:
            tx.write_text(files[CURVES_CSV], csv_text(curves))
        index = make_plots(df, curves, plan, tx, outs, outcome.folder, pool) if plots \
            else []
        tx.write_text(files[PLOTS_JSON], json.dumps({"study": plan.study_file,
                                                     "plots": index}, indent=2) + "\n")
    outcome.files = {k: str(v) for k, v in files.items()}
    outcome.plots = index
