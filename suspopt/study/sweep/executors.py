"""Where a sweep's batches run: in this process, on spawned local worker processes that
die with the sweep, or on a Dask cluster; each yields (batch ids, result) as they finish
and says a lost cluster or worker as :class:`Lost`."""

from __future__ import annotations

import os
import threading
import time

from ...errors import InputError
from .points import Plan
from .workers import run_batch


def default_workers() -> int:
    return max(1, min(os.cpu_count() or 1, 8))


class Lost(Exception):
    """The executor cannot finish the jobs (said as one phrase)."""


def executor(spec, plan: Plan, workers: int, dask, warnings: list):
    if dask is not None:
        return _Dask(spec, plan, dask, warnings)
    if workers <= 1:
        return _InProcess(spec, plan)
    return _Pool(spec, plan, workers)


class _InProcess:
    key = "workers"

    def __init__(self, spec, plan):
        self.spec, self.plan = spec, plan

    @property
    def where(self) -> str:
        """Where the batches run, as the console says it."""
        return "in this process"

    @property
    def drawing_pool(self):
        """The local worker processes (``submit``) that may draw the plots, or None."""
        return None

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

    @property
    def where(self) -> str:
        return f"on {self.workers} local worker processes"

    @property
    def drawing_pool(self):
        return self.pool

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
                    raise Lost("a worker process died (killed, or out of memory) while "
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
        self.n_workers = 0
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
            nthreads = self.client.nthreads()
            threaded = {w: n for w, n in nthreads.items() if n > 1}
        except (OSError, TimeoutError) as err:
            self.__exit__(None)
            raise InputError(f"cannot reach the Dask scheduler {self.address!r}: "
                             f"{_one_line(err)}", key="dask") from None
        self.n_workers = len(nthreads)
        if threaded:
            self.warnings.append(
                f"{len(threaded)} Dask worker(s) have several threads and run one batch "
                "at a time each (CasADi and IPOPT are not shared between threads): start "
                "them with --nthreads 1 --nworkers N to use every core")
        return self

    drawing_pool = None          # the plots are drawn here: the cluster's workers may
                                 # not see the output folder

    @property
    def where(self) -> str:
        """'on Dask at tcp://host:port: 2 workers' (the workers when the sweep started)."""
        address = self.address if isinstance(self.address, str) else \
            getattr(getattr(self.client, "scheduler", None), "address", None) or "a client"
        n = self.n_workers
        return f"on Dask at {address}: {n} worker{'' if n == 1 else 's'}"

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
                raise Lost(f"the Dask scheduler was lost ({_one_line(err)})") from None
            progressed = False
            for f in finished:
                ids = futures[f]
                if f.status == "cancelled":
                    raise Lost("the Dask scheduler was lost (the cluster cancelled the "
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
                        raise Lost(f"Dask workers died evaluating points {ids[0]}-"
                                    f"{ids[-1]} ({name})") from None
                    if name in ("CancelledError", "FutureCancelledError",
                                "CommClosedError") or isinstance(err, (OSError,
                                                                        TimeoutError)):
                        raise Lost(f"the Dask scheduler was lost ({name})") from None
                    raise
                pending.discard(f)
                progressed = True
                yield ids, result
            if not pending or progressed:
                idle_since = None
                continue
            if client.status not in ("running", "newly-created"):
                raise Lost(f"the Dask scheduler was lost (client {client.status})")
            try:
                n = len(client.scheduler_info().get("workers", {}))
            except Exception as err:
                raise Lost(f"the Dask scheduler was lost ({_one_line(err)})") from None
            if n:
                idle_since = None
            else:
                idle_since = idle_since or time.monotonic()
                if time.monotonic() - idle_since > DASK_IDLE_S:
                    raise Lost(f"no Dask worker for {DASK_IDLE_S:g} s")


def _one_line(err) -> str:
    text = str(err).strip().splitlines()
    return text[0] if text else type(err).__name__
