"""What runs in a worker: the evaluator built once per process and sweep (from the plan's
description, no CasADi object pickled) and the task that evaluates one batch."""

from __future__ import annotations

import os
import threading
import time

import numpy as np

from ...errors import InputError
from ..loader import Study, load_study
from .digests import changed_inputs, input_digests
from .evaluate import evaluator
from .points import Plan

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
