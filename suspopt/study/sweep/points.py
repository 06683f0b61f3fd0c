"""Sweep definitions: which study inputs a sweep moves, to which values, in what order.

A :class:`Plan` is the whole definition of a sweep, checked against its study before
anything runs: the swept paths (study inputs, or target goals
``targets.<name>.<equal|min|max>``), the points (one row per point, its id the row
number, so a resumed sweep names its points as the first run did), the mode and what is
kept. Points come from ``[sweep]`` in the study file or from the command line
(``--param PATH=a:b:n`` or ``--param PATH=v1,v2,...``), as a full grid, a seeded Latin
hypercube (:class:`scipy.stats.qmc.LatinHypercube`) or an explicit list.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
from dataclasses import asdict, dataclass, field

import numpy as np

from ...errors import InputError
from ...kinematics.metrics import METRICS
from ...optimise.quantities import names as quantity_names
from ...optimise.quantities import resolve
from ..loader import Study
from ..schema.sweep import Sweep

GOAL_FIELDS = ("equal", "min", "max")
DEFAULT_CURVES = ("camber_deg", "toe_deg", "rc_height_mm")
MAX_POINTS = 1_000_000


@dataclass
class Plan:
    """A sweep checked against its study (see the module docstring)."""

    study_file: str
    study_sha256: str
    mode: str                                  # "analyse" | "optimise"
    method: str
    paths: tuple[str, ...]
    points: np.ndarray                         # n_points x len(paths)
    quantities: tuple[str, ...]                # the output columns
    travel_mm: tuple[float, float] | None = None
    stations: int = 11
    curves: tuple[str, ...] = ()               # "<axle>.<metric>" kept over travel
    pareto: tuple[str, ...] | None = None
    batch: int | None = None
    seed: int = 0
    units: dict = field(default_factory=dict)

    @property
    def n(self) -> int:
        return len(self.points)

    def travel(self) -> np.ndarray:
        """The curve stations (mm); empty without ``travel_mm``."""
        if self.travel_mm is None:
            return np.zeros(0)
        return np.linspace(*self.travel_mm, self.stations)

    def meta(self) -> dict:
        """Everything but the points (what a worker needs besides its batch)."""
        d = asdict(self)
        d.pop("points")
        return d

    def digest(self) -> str:
        """Equal digests, equal sweeps: a store only resumes the sweep it holds. (The
        study by its content, not its path; how the points are batched is no part.)"""
        meta = {k: v for k, v in self.meta().items() if k not in ("study_file", "batch")}
        h = hashlib.sha256(json.dumps(meta, sort_keys=True, default=str).encode())
        h.update(np.ascontiguousarray(self.points, float).tobytes())
        return h.hexdigest()


def goal_target(study: Study, path: str):
    """``targets.<name>.<field>`` -> (index in spec.targets, field), else None."""
    if not path.startswith("targets."):
        return None
    name, _, fld = path[len("targets."):].rpartition(".")
    if fld not in GOAL_FIELDS:
        return None
    for k, t in enumerate(study.spec.targets):
        if (t.name or t.quantity) == name:
            return k, fld
    return -1, fld


def make_plan(study: Study, sweep: Sweep | None = None, *, params=None, mode=None,
              method=None, samples=None, seed=None) -> Plan:
    """The plan of ``study``'s ``[sweep]`` (or ``sweep``), with command-line overrides:
    ``params`` (a list of SweepParameter) replaces the file's parameters."""
    file = study.file
    sw = sweep or study.spec.sweep or Sweep()
    over = {k: v for k, v in (("mode", mode), ("method", method), ("samples", samples),
                              ("seed", seed)) if v is not None}
    if params:
        over["parameters"] = params
    if over:
        try:
            sw = Sweep.model_validate({**sw.model_dump(), **{
                k: ([p.model_dump() for p in v] if k == "parameters" else v)
                for k, v in over.items()}})
        except Exception as err:                       # pydantic: one line
            msg = (err.errors() if hasattr(err, "errors") else [{"msg": str(err)}])[0]["msg"]
            raise InputError(msg.removeprefix("Value error, "), file=file,
                             key="sweep") from None
    if not sw.parameters:
        raise InputError("nothing to sweep: give [[sweep.parameters]] or --param",
                         file=file, key="sweep.parameters")
    problem = study.problem()
    paths, units = [], {}
    for k, p in enumerate(sw.parameters):
        key = f"sweep.parameters[{k}].path"
        if p.path in paths:
            raise InputError(f"{p.path!r} is swept twice", file=file, key=key)
        goal = goal_target(study, p.path)
        if goal is not None:
            idx, fld = goal
            if idx < 0:
                known = ", ".join(repr(t.name or t.quantity) for t in study.spec.targets)
                raise InputError(f"no target named {p.path[8:].rpartition('.')[0]!r} "
                                 f"(the study's targets: {known or 'none'})", file=file, key=key)
            if sw.mode != "optimise":
                raise InputError("a target's goal is swept in mode = \"optimise\" only "
                                 "(an analysis has no targets to meet)", file=file, key=key)
            t = study.spec.targets[idx]
            if getattr(t, fld) is None:
                raise InputError(f"target {t.name or t.quantity!r} has no {fld} to sweep",
                                 file=file, key=key)
            units[p.path] = resolve(t.quantity, tuple(problem.axles), problem.states).quantity.unit
        else:
            inp = study.inputs.get(p.path, file=file, key=key)
            units[p.path] = inp.unit
            if sw.mode == "optimise" and p.path in {v.path for v in problem.variables}:
                raise InputError(f"{p.path!r} is a decision variable of the study: the "
                                 "optimiser moves it", file=file, key=key)
        paths.append(p.path)
    points = _points(sw, file)
    quantities = _quantities(study, problem, sw, file)
    curves = _curves(problem, sw, file)
    units.update(_column_units(problem, quantities, curves))
    pareto = None
    if sw.pareto:
        columns = set(quantities)
        if sw.mode == "optimise":
            columns |= {"solver.objective", "solver.iterations", "moves.rms",
                        "moves.max_abs"} | \
                {f"optimised.{v.path}" for v in problem.variables} | \
                {f"predicted.{t.name}" for t in problem.targets}
        for k, name in enumerate(sw.pareto):
            if name.lstrip("-") not in columns:
                raise InputError(f"{name.lstrip('-')!r} is not one of the sweep's columns",
                                 file=file, key=f"sweep.pareto[{k}]")
        pareto = tuple(sw.pareto)
    if sw.mode == "optimise" and sw.travel_mm is not None:
        raise InputError("travel_mm (the curves) is for mode = \"analyse\"", file=file,
                         key="sweep.travel_mm")
    return Plan(file, study.sha256, sw.mode, sw.method, tuple(paths), points,
                tuple(quantities), tuple(sw.travel_mm) if sw.travel_mm else None,
                sw.stations, tuple(curves), pareto, sw.batch, sw.seed, units)


def _column_units(problem, quantities, curves) -> dict[str, str]:
    """The unit of each quantity column and curve (the plots' axis labels); the solver's
    and the moves' columns have none."""
    out = {}
    for q in quantities:
        try:
            out[q] = resolve(q, tuple(problem.axles), problem.states).quantity.unit
        except InputError:
            pass
    for c in curves:
        metric = c.partition(".")[2]
        if metric in METRICS:
            out[c] = METRICS[metric][0]
    return out


def _points(sw: Sweep, file) -> np.ndarray:
    def values(p):
        return np.asarray(p.values, float) if p.values is not None else \
            np.linspace(p.range[0], p.range[1], p.steps)
    if sw.method == "list":
        return np.column_stack([values(p) for p in sw.parameters])
    if sw.method == "lhs":
        from scipy.stats import qmc
        lo = np.array([p.range[0] for p in sw.parameters])
        hi = np.array([p.range[1] for p in sw.parameters])
        unit = qmc.LatinHypercube(d=len(lo), seed=np.random.default_rng(sw.seed)
                                  ).random(sw.samples)
        return lo + unit * (hi - lo)
    axes = [values(p) for p in sw.parameters]
    n = math.prod(len(a) for a in axes)
    if n > MAX_POINTS:
        raise InputError(f"the grid has {n} points, more than {MAX_POINTS}", file=file,
                         key="sweep.parameters")
    return np.array(list(itertools.product(*axes)), float).reshape(n, len(axes))


def _quantities(study: Study, problem, sw: Sweep, file) -> list[str]:
    given = {i.path: i.value for i in problem.inputs}
    known = quantity_names(tuple(problem.axles), given, problem.states)
    if sw.quantities is None:     # results.json's, less the time-domain analysis outputs
        return [n for n in known
                if resolve(n, tuple(problem.axles), problem.states).quantity.target]
    out = []
    for k, name in enumerate(sw.quantities):
        ref = resolve(name, tuple(problem.axles), problem.states, file=file,
                      key=f"sweep.quantities[{k}]")
        if not ref.quantity.target:
            raise InputError(f"{name!r} is a time-domain analysis output, not kept by a "
                             "sweep", file=file, key=f"sweep.quantities[{k}]")
        missing = ref.missing(given, problem.states)
        if missing:
            raise InputError(f"{name!r} needs {', '.join(missing)}", file=file,
                             key=f"sweep.quantities[{k}]")
        out.append(name)
    return out


def _curves(problem, sw: Sweep, file) -> list[str]:
    from ...kinematics.metrics import METRICS
    if sw.travel_mm is None:
        if sw.curves:
            raise InputError("curves need travel_mm = [a, b]", file=file, key="sweep.curves")
        return []
    if sw.curves is None:
        return [f"{a}.{m}" for a in problem.axles for m in DEFAULT_CURVES]
    for k, c in enumerate(sw.curves):
        axle, _, metric = c.partition(".")
        if axle not in problem.axles or metric not in METRICS:
            raise InputError(f"{c!r} is not <axle>.<kinematic metric> of this study",
                             file=file, key=f"sweep.curves[{k}]")
    return list(sw.curves)


def point_study(study: Study, plan_paths, values) -> Study:
    """The study with the swept paths at ``values``, as a study of its own: what
    ``suspopt run`` would read for that point."""
    import dataclasses

    from ...optimise.inputs import InputSet
    over = dict(zip(plan_paths, (float(v) for v in values)))
    spec = study.spec
    goals = {p: goal_target(study, p) for p in over if p.startswith("targets.")}
    goals = {p: g for p, g in goals.items() if g is not None}
    if goals:
        targets = list(spec.targets)
        for p, (k, fld) in goals.items():
            targets[k] = targets[k].model_copy(update={fld: over.pop(p)})
        spec = spec.model_copy(update={"targets": targets})
    inputs = InputSet([dataclasses.replace(i, value=over.get(i.path, i.value))
                       for i in study.inputs])
    return dataclasses.replace(study, spec=spec, inputs=inputs, choices=[])
