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

import hashlib
import math
import os
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ...atomic import OutputSet
from ...errors import InputError
from ...input_files import read_text
from ...optimise.paths import paths
from ..loader import Study, load_study
from .evaluate import evaluator, output_names
from .points import Plan
from .store import STORE, Store, StoreError, check_path

CSV, CURVES_CSV, PARQUET, PLOTS_JSON = ("sweep.csv", "sweep_curves.csv", "sweep.parquet",
                                        "plots.json")
MAX_BATCH = {"analyse": 2000, "optimise": 50}

_EVALUATORS: dict[str, object] = {}      # per worker process: plan digest -> evaluator


def _evaluator(spec: dict):
    key = spec["digest"]
    if key not in _EVALUATORS:
        study = load_study(spec["study_file"])
        changed = changed_inputs(spec["inputs"], input_digests(study))
        if changed:
            raise InputError(f"{changed} changed since the sweep started (every point must "
                             "see the same inputs)", file=spec["study_file"])
        meta = {k: v for k, v in spec.items() if k not in ("digest", "bounds", "inputs")}
        for k in ("paths", "quantities", "curves"):
            meta[k] = tuple(meta[k])
        meta["travel_mm"] = tuple(meta["travel_mm"]) if meta["travel_mm"] else None
        meta["pareto"] = tuple(meta["pareto"]) if meta["pareto"] else None
        plan = Plan(points=np.array(spec["bounds"], float), **meta)
        _EVALUATORS.clear()                  # one sweep at a time per worker
        _EVALUATORS[key] = evaluator(study, plan)
    return _EVALUATORS[key]


def input_files(study: Study) -> dict[str, str]:
    """Every file the study reads, by what it is: the study, each axle's hardpoint file
    (and the table it imports), each target's curve."""
    files = {"study": study.file}
    for axle, hp in study.hardpoints.items():
        for k, f in enumerate(hp.sources):
            files[paths.axle(axle).hardpoints + (" import" if k else "")] = str(f)
    for k, t in enumerate(study.spec.targets):
        if t.curve:
            files[f"targets[{k}].curve"] = str(study.base / t.curve)
    return files


def input_digests(study: Study) -> dict[str, list[str]]:
    """what -> [file, SHA-256 of its text] for every file the study reads."""
    out = {}
    for what, f in input_files(study).items():
        try:
            text = read_text(f)
        except InputError:                   # gone or unreadable now: differs from any
            text = "\0unreadable"
        out[what] = [f, hashlib.sha256(text.encode("utf-8")).hexdigest()]
    return out


def changed_inputs(before: dict, now: dict) -> str | None:
    """The first input that differs between two :func:`input_digests`, said as a phrase,
    else None."""
    for what in dict.fromkeys(list(before) + list(now)):
        a, b = before.get(what), now.get(what)
        if a is None or b is None:
            return f"the study's inputs ({what} {'added' if a is None else 'removed'})"
        if a[1] != b[1]:
            return f"{b[0]!r} ({what})" if a[0] == b[0] else \
                f"{what} ({a[0]!r}, now {b[0]!r})"
    return None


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


def worker_spec(plan: Plan, study: Study) -> dict:
    spec = plan.meta()
    spec["digest"] = plan.digest()
    spec["inputs"] = input_digests(study)
    spec["bounds"] = [plan.points.min(axis=0).tolist(), plan.points.max(axis=0).tolist()] \
        if plan.n else []
    return spec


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
              plots: bool = True) -> SweepOutcome:
    """Run (or resume) the sweep, commit every batch as it finishes, then export
    sweep.csv, sweep.parquet, the curves and the plots. ``progress(done, total)``.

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
        workers = workers or default_workers()
        spec = worker_spec(plan, study)
        with _executor(spec, plan, workers, dask, warnings) as ex:   # reached first
            if store is None:
                folder.mkdir(parents=True, exist_ok=True)
                store = Store.create(path, meta)
            done_ids = store.done()
            todo = [i for i in range(plan.n) if i not in done_ids]
            jobs = batches(plan, todo, 1 if dask is None and workers == 1 else workers)
            done = plan.n - len(todo)
            if progress:
                progress(done, plan.n)
            try:
                for ids, (batch, secs, pid) in ex.results(jobs):
                    busy[pid] = busy.get(pid, 0.0) + secs
                    store.commit(batch, plan.points[ids], secs)
                    done += len(ids)
                    if progress:
                        progress(done, plan.n)
            except StoreError as err:
                raise SweepStopped(f"{err.reason}: {store.count()} of {plan.n} points are "
                                   "committed; --resume continues once it can write",
                                   file=err.file, key=err.key) from None
            except _Lost as err:
                raise SweepStopped(f"{err}: {store.count()} of {plan.n} points are "
                                   "committed; --resume continues", key=ex.key) from None
        frame = store.frame()
        curves = store.curves() if plan.curves else None
    finally:
        if store is not None:
            store.close()
    outcome = SweepOutcome(folder, plan.n, len(todo), frame,
                           busy_s=max(busy.values(), default=0.0), warnings=warnings)
    _export(outcome, plan, outs, files, curves, plots)
    outcome.seconds = time.perf_counter() - t0
    return outcome


def default_workers() -> int:
    return max(1, min(os.cpu_count() or 1, 8))


class _Lost(Exception):
    """The executor cannot finish the jobs (said as one phrase)."""


def _executor(spec, plan: Plan, workers: int, dask, warnings: list):
    if dask is not None:
        return _Dask(spec, plan, dask, warnings)
    if workers <= 1:
        return _InProcess(spec, plan)
    return _Pool(spec, plan, workers)


class _InProcess:
    key = "workers"

    def __init__(self, spec, plan):
        self.spec, self.plan = spec, plan

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False

    def results(self, jobs):
        for ids in jobs:
            yield ids, run_batch(self.spec, ids, self.plan.points[ids])


class _Pool(_InProcess):
    """Spawned local worker processes. Each watches its parent and exits when it dies
    (a killed sweep leaves no idle workers behind), and holds /dev/null, not the
    parent's terminal or pipes, as its standard streams."""

    def __init__(self, spec, plan, workers: int):
        super().__init__(spec, plan)
        self.workers = workers
        self.pool = None

    def __enter__(self):
        import multiprocessing as mp
        from concurrent.futures import ProcessPoolExecutor

        self.pool = ProcessPoolExecutor(max_workers=self.workers,
                                        mp_context=mp.get_context("spawn"),
                                        initializer=worker_init, initargs=(os.getpid(),))
        return self

    def __exit__(self, exc_type, *_):
        if exc_type is None:
            self.pool.shutdown(wait=True)
            return False
        # stopping early: running batches are not waited for
        procs = list((getattr(self.pool, "_processes", None) or {}).values())
        self.pool.shutdown(wait=False, cancel_futures=True)
        for p in procs:
            if p.is_alive():
                p.terminate()
        for p in procs:
            p.join(timeout=5)
        return False

    def results(self, jobs):
        from concurrent.futures import FIRST_COMPLETED, wait
        from concurrent.futures.process import BrokenProcessPool

        pending = {self.pool.submit(run_batch, self.spec, ids, self.plan.points[ids]): ids
                   for ids in jobs}
        while pending:
            finished, _ = wait(pending, return_when=FIRST_COMPLETED)
            for f in finished:
                ids = pending.pop(f)
                try:
                    result = f.result()
                except BrokenProcessPool:
                    raise _Lost("a worker process died (killed, or out of memory) while "
                                f"evaluating points {ids[0]}-{ids[-1]}") from None
                yield ids, result


def worker_init(parent: int) -> None:
    """A local worker's start: exit when the sweep process ``parent`` dies, and let go
    of its standard streams."""
    try:                                     # Linux: the kernel kills us with the parent
        import ctypes
        import signal as _signal
        libc = ctypes.CDLL(None, use_errno=True)
        PR_SET_PDEATHSIG = 1
        libc.prctl(PR_SET_PDEATHSIG, int(_signal.SIGKILL), 0, 0, 0)
    except Exception:                        # noqa: BLE001 (no prctl here: the thread)
        pass
    if os.getppid() != parent:               # the parent died before prctl
        os._exit(0)

    def watch():                             # elsewhere (and as a second line): poll
        while True:
            time.sleep(WATCH_S)
            if os.getppid() != parent:
                os._exit(0)
    threading.Thread(target=watch, name="suspopt-parent-watch", daemon=True).start()
    fd = os.open(os.devnull, os.O_RDWR)
    for std in (0, 1, 2):
        os.dup2(fd, std)
    os.close(fd)


WATCH_S = 0.5            # a local worker checks this often whether its sweep is alive
DASK_CONNECT_S = 10.0    # how long the scheduler has to answer
DASK_IDLE_S = 60.0       # a Dask sweep with no worker for this long stops (one line)
DASK_POLL_S = 1.0


class _Dask:
    """The jobs on a Dask cluster. The connection is made on entering (nothing is
    written before); losing the scheduler, or having no worker for DASK_IDLE_S while
    jobs wait, is :class:`_Lost`."""

    key = "dask"

    def __init__(self, spec, plan, address, warnings):
        self.spec, self.plan, self.address, self.warnings = spec, plan, address, warnings
        self.client = None
        self._muted: list = []

    def __enter__(self):
        try:
            from dask.distributed import Client
        except ImportError:
            raise InputError("--dask needs dask.distributed (pip install "
                             "'dask[distributed]')", key="dask") from None
        self._mute()
        if not isinstance(self.address, str):           # a Client given (tests, API)
            self.client, self.own = self.address, False
        else:
            try:
                self.client = Client(self.address, timeout=f"{DASK_CONNECT_S:g}s")
            except (OSError, TimeoutError, ValueError) as err:
                self.__exit__(None)
                raise InputError(f"cannot reach the Dask scheduler {self.address!r}: "
                                 f"{_one_line(err)}", key="dask") from None
            self.own = True
        try:
            threaded = {w: n for w, n in self.client.nthreads().items() if n > 1}
        except (OSError, TimeoutError) as err:
            self.__exit__(None)
            raise InputError(f"cannot reach the Dask scheduler {self.address!r}: "
                             f"{_one_line(err)}", key="dask") from None
        if threaded:
            self.warnings.append(
                f"{len(threaded)} Dask worker(s) have several threads and run one batch "
                "at a time each (CasADi and IPOPT are not shared between threads): start "
                "them with --nthreads 1 --nworkers N to use every core")
        return self

    def __exit__(self, *_):
        if getattr(self, "own", False) and self.client is not None:
            import contextlib
            with contextlib.suppress(Exception):        # a lost scheduler: nothing to close
                self.client.close(timeout=5)
        for logger, disabled in self._muted:
            logger.disabled = disabled
        self._muted = []
        return False

    def _mute(self) -> None:
        """The client's own logging off while it serves the sweep: a lost scheduler
        makes distributed log reconnection tracebacks on stderr, and the sweep says
        what happened in one line itself."""
        import logging
        names = [n for n in list(logging.Logger.manager.loggerDict)
                 if n.split(".")[0] in ("distributed", "asyncio", "tornado")]
        for n in dict.fromkeys(["distributed", "asyncio", "tornado"] + names):
            logger = logging.getLogger(n)
            self._muted.append((logger, logger.disabled))
            logger.disabled = True

    def results(self, jobs):
        from dask.distributed import wait

        client = self.client
        futures = {client.submit(run_batch, self.spec, ids, self.plan.points[ids],
                                 pure=False): ids for ids in jobs}
        pending = set(futures)
        idle_since = None
        while pending:
            try:
                finished = wait(list(pending), timeout=DASK_POLL_S,
                                return_when="FIRST_COMPLETED").done
            except TimeoutError:
                finished = set()
            except Exception as err:                    # the comm closed under us
                raise _Lost(f"the Dask scheduler was lost ({_one_line(err)})") from None
            progressed = False
            for f in finished:
                ids = futures[f]
                if f.status == "cancelled":
                    raise _Lost("the Dask scheduler was lost (the cluster cancelled the "
                                "work)")
                try:
                    # bounded: a result whose worker died before it was fetched is
                    # computed again, and with no worker left it never comes
                    result = f.result(timeout=DASK_POLL_S)
                except TimeoutError:
                    continue                            # still pending; checked below
                except InputError:
                    raise
                except Exception as err:
                    name = type(err).__name__
                    if name == "KilledWorker":             # the task killed its workers
                        raise _Lost(f"Dask workers died evaluating points {ids[0]}-"
                                    f"{ids[-1]} ({name})") from None
                    if name in ("CancelledError", "FutureCancelledError",
                                "CommClosedError") or isinstance(err, (OSError,
                                                                        TimeoutError)):
                        raise _Lost(f"the Dask scheduler was lost ({name})") from None
                    raise
                pending.discard(f)
                progressed = True
                yield ids, result
            if not pending or progressed:
                idle_since = None
                continue
            if client.status not in ("running", "newly-created"):
                raise _Lost(f"the Dask scheduler was lost (client {client.status})")
            try:
                n = len(client.scheduler_info().get("workers", {}))
            except Exception as err:
                raise _Lost(f"the Dask scheduler was lost ({_one_line(err)})") from None
            if n:
                idle_since = None
            else:
                idle_since = idle_since or time.monotonic()
                if time.monotonic() - idle_since > DASK_IDLE_S:
                    raise _Lost(f"no Dask worker for {DASK_IDLE_S:g} s")


def _one_line(err) -> str:
    text = str(err).strip().splitlines()
    return text[0] if text else type(err).__name__


def _export(outcome: SweepOutcome, plan: Plan, outs: OutputSet, files, curves, plots):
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
        index = make_plots(df, curves, plan, tx, outs, outcome.folder) if plots else []
        tx.write_text(files[PLOTS_JSON], json.dumps({"study": plan.study_file,
                                                     "plots": index}, indent=2) + "\n")
    outcome.files = {k: str(v) for k, v in files.items()}
    outcome.plots = index
