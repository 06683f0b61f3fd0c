"""The optimisation problem a study describes: its variables (bounds, ties, packaging
boxes), its targets (stations, curves, the adjuster's limits) and the checks that the
baseline design can start the optimiser (every target reachable and defined).
"""

from __future__ import annotations

import io
import math

import numpy as np

from ..errors import InputError, KinematicsError
from ..input_files import read_text
from ..kinematics.model import AXES
from ..kinematics.reasons import never_defined
from ..kinematics.solver import CornerSolver
from ..optimise.inputs import Input
from ..optimise.paths import InputPath, paths
from ..optimise.problem import AxleModel, DesignVariable, Problem
from ..optimise.quantities import resolve
from ..optimise.targets import Bounds, Target, target_kind
from . import limits
from .registry import param_source
from .schema.types import IMPLICIT_STATE, MAX_TRAVEL_MM


def build_problem(study) -> Problem:
    """The optimisation problem of a :class:`~suspopt.study.loader.Study` (checked
    against the geometry: every travel a target needs is reachable by the baseline
    design, and every target is defined there)."""
    return _Build(study).problem()


class _Build:
    def __init__(self, study):
        self.study = study
        self.file, self.spec, self.inputs = study.file, study.spec, study.inputs
        self.states, self.derived, self.hardpoints = study.states, study.derived, \
            study.hardpoints
        self.base = study.base

    def problem(self) -> Problem:
        values = {i.path: i.value for i in self.inputs}
        # each axle's corner with the study's overrides (spring rate, vehicle data)
        axles = {}
        for a, hp in self.hardpoints.items():
            source = _source(a)
            axles[a] = AxleModel(a, AxleModel(a, hp, source).hardpoints_at(
                values, self.states[0]), source)
        variables = [] if self.spec.study.mode == "analyse" else self._variables()
        targets, checks = self._targets(axles)
        s = self.spec.solver
        problem = Problem(self.inputs, axles, self.states, variables, targets,
                          s.max_iterations, s.tolerance, s.multi_start, s.seed,
                          self.study.settings(), self.derived, checks)
        self._check_reach(problem)
        self._check_defined(problem)
        return problem

    # -- variables ----------------------------------------------------------------------
    def _variables(self) -> list[DesignVariable]:
        out, seen = [], {}
        boxes = self._boxes()
        made = {p: d for d in self.derived for p in d.outputs}
        for k, v in enumerate(self.spec.variables):
            key = f"variables[{k}]"
            inp = self._finite_input(v.path, f"{key}.path")
            for path in [v.path] + list(v.tie):
                if path in made:
                    raise InputError(f"{path} is generated from [strut] "
                                     "spring_inclination_deg and spring_offset_mm: make "
                                     "those the variables", file=self.file, key=key)
            counts = {p: self.inputs.get(p).meta.integer for p in [v.path] + list(v.tie)
                      if p in self.inputs and self.inputs.get(p).meta is not None
                      and self.inputs.get(p).meta.integer}
            if counts:
                p = v.path if v.path in counts else sorted(counts)[0]
                raise InputError(f"{p} is {counts[p]}, an integer: enumerate it "
                                 f"with [[choose]] key = \"{p}\", values = [...]",
                                 file=self.file, key=f"{key}.path")
            if v.path in seen:
                raise InputError(f"{v.path} is already a variable ({seen[v.path]})",
                                 file=self.file, key=f"{key}.path")
            if v.range is not None:
                lo, hi = inp.value + v.range[0], inp.value + v.range[1]
            else:
                lo, hi = v.lower, v.upper
            limits.check_variable_bounds(
                v.path, inp.unit, lo, hi, file=self.file, key=f"{key}.range"
                if v.range is not None else (f"{key}.lower", f"{key}.upper"))
            if v.path in boxes:
                blo, bhi, bkey = boxes[v.path]
                lo, hi = max(lo, blo), min(hi, bhi)
                if lo > hi:
                    raise InputError(f"its bounds and the packaging box ({bkey}) do not "
                                     "overlap", file=self.file, key=key)
            for t in v.tie:
                tied = self._finite_input(t, f"{key}.tie")
                limits.check_variable_bounds(t, tied.unit, tied.value + lo - inp.value,
                                             tied.value + hi - inp.value, file=self.file,
                                             key=f"{key}.tie")
                if t == v.path or t in seen:
                    raise InputError(f"{t} is tied twice or to itself", file=self.file,
                                     key=f"{key}.tie")
            seen[v.path] = key
            for t in v.tie:
                seen[t] = f"tied in {key}"
            out.append(DesignVariable(v.path, inp.value, lo, hi, inp.unit, tuple(v.tie)))
        tied = {t for v in out for t in v.tie}
        clash = tied & {v.path for v in out}
        if clash:
            raise InputError(f"{sorted(clash)[0]} is both tied and a variable",
                             file=self.file, key="variables")
        free = {v.path for v in out} | tied
        for path, (lo, hi, bkey) in boxes.items():
            val = self.inputs.get(path).value
            if path not in free and not lo <= val <= hi:
                raise InputError(f"{path} = {val:g} is outside the box and not a variable",
                                 file=self.file, key=bkey)
        return out

    def _boxes(self) -> dict[str, tuple[float, float, str]]:
        out = {}
        for k, box in enumerate(self.spec.packaging):
            key = f"packaging[{k}].point"
            for a, lo, hi in zip(AXES, box.lower, box.upper):
                path = InputPath(box.point).axis(a)
                self.inputs.get(path, file=self.file, key=key)
                out[path] = (lo, hi, f"packaging[{k}]")
        return out

    def _finite_input(self, path: str, key: str) -> Input:
        inp = self.inputs.get(path, file=self.file, key=key)
        if not math.isfinite(inp.value):
            raise InputError(f"{path} has no value in the study or its hardpoint file",
                             file=self.file, key=key)
        return inp

    # -- targets --------------------------------------------------------------------------
    def _targets(self, axles) -> list[Target]:
        s = self.spec.solver
        out, checks = [], []
        names = limits.target_names(self.spec.targets, self._limit_quantities(),
                                    file=self.file)
        for k, t in enumerate(self.spec.targets):
            key = f"targets[{k}]"
            named = () if self.states == (IMPLICIT_STATE,) else self.states
            ref = resolve(t.quantity, tuple(axles), named, file=self.file,
                          key=f"{key}.quantity")
            if not target_kind(t.kind).holds(ref.quantity.parts, t.min, t.max):
                what = "largest" if ref.quantity.parts == "largest" else "smallest"
                goal = "minimise it or give it a max" if what == "largest" else \
                    "maximise it or give it a min"
                raise InputError(f"{t.quantity} is the {what} of several values: a target "
                                 f"can {goal}", file=self.file, key=key)
            check = not ref.quantity.target
            if check and (t.kind != "bounds" or t.over_travel_mm is not None
                          or t.curve is not None):
                raise InputError(f"{t.quantity} is an analysis output (a simulation's): a "
                                 "target can only bound it (min/max), which the simulation "
                                 "checks and the optimiser does not hold", file=self.file,
                                 key=f"{key}.quantity")
            missing = ref.missing({i.path: i.value for i in self.inputs}, self.states)
            if missing:
                raise InputError(f"{t.quantity} needs {', '.join(missing)}, which the "
                                 "study does not give", file=self.file,
                                 key=f"{key}.quantity")
            never = _never_defined(ref, {a: am.hardpoints for a, am in axles.items()})
            if never:
                raise InputError(f"{t.quantity} is undefined: {never}", file=self.file,
                                 key=f"{key}.quantity")
            limits.check_target_values(t, ref, file=self.file, key=key)
            if (t.over_travel_mm is not None or t.curve is not None) and \
                    not ref.quantity.over_travel:
                raise InputError(f"{t.quantity} is not a function of wheel travel",
                                 file=self.file, key=f"{key}.over_travel_mm")
            curve = None
            if t.curve is not None:
                if t.tolerance is None:
                    raise InputError("a curve target needs a tolerance (RMS, in "
                                     f"{ref.quantity.unit})", file=self.file, key=key)
                curve = self._curve(t.curve, ref, f"{key}.curve")
                a, b = curve[0][0], curve[0][-1]
                self._station_counts(a, b, key, nlp=False)
                n = t.stations or min(len(curve[0]), 41)
                stations = np.linspace(a, b, n) if n != len(curve[0]) else curve[0]
                verify = _grid(a, b, s.verify_spacing_mm)
            elif t.over_travel_mm is not None:
                a, b = t.over_travel_mm
                self._station_counts(a, b, key, nlp=t.stations is None)
                n = t.stations or int(math.ceil((b - a) / s.station_spacing_mm - 1e-9)) + 1
                stations = np.round(np.linspace(a, b, max(n, 2)), 9)
                verify = _grid(a, b, s.verify_spacing_mm)
            else:
                stations = verify = np.array([0.0])
            made = target_kind(t.kind).make(
                names[k], ref, stations, verify, goal=t.equal, tolerance=t.tolerance,
                lower=t.min, upper=t.max, weight=t.minimise or t.maximise, curve=curve,
                key=key, margin=t.margin)
            (checks if check else out).append(made)
        return out + self._adjuster_limits(names[len(self.spec.targets):]), checks

    #: the limits the verification's fuller lift model judges (``margin_pct`` applies)
    LIFT_LIMITS = ("lift_time_s", "mean_power_W", "peak_current_A", "mean_current_A",
                   "rated_current_ratio")

    def _station_counts(self, a: float, b: float, key: str, nlp: bool) -> None:
        """The stations the [solver] spacings make over a target's travel, bounded."""
        s = self.spec.solver
        if nlp:
            limits.station_count(a, b, s.station_spacing_mm, limit=limits.MAX_NLP_STATIONS,
                                 what="NLP", target_key=key, file=self.file,
                                 key="solver.station_spacing_mm")
        limits.station_count(a, b, s.verify_spacing_mm, limit=limits.MAX_VERIFY_STATIONS,
                             what="verification", target_key=key, file=self.file,
                             key="solver.verify_spacing_mm")

    def _limit_quantities(self) -> list[str]:
        """The quantities of the [adjuster.limits] targets, in order."""
        return [f"adjuster.{q}" for q, _, _ in self._limit_rows()]

    def _limit_rows(self) -> list[tuple]:
        a = self.spec.adjuster
        if a is None:
            return []
        lim = a.limits
        rows = [(q, None, getattr(lim, q)) for q in self.LIFT_LIMITS
                if getattr(lim, q) is not None]
        if lim.reduction is not None:
            rows.append(("reduction_ratio", None, lim.reduction))
        if lim.irreversible:
            rows.append(("self_locking_margin_deg", lim.self_locking_margin_deg, None))
        if lim.efficiency_below_half:
            rows.append(("efficiency_raise", None, 0.5))
        if a.damper_tube_diameter_mm is not None:
            rows.append(("bore_clearance_mm", lim.bore_clearance_mm, None))
        return rows

    def _adjuster_limits(self, names: list[str]) -> list[Target]:
        """``[adjuster.limits]``: seed 000's constraints as bound targets (``names``:
        theirs, unique among all targets)."""
        out, zero = [], np.array([0.0])
        pct = self.spec.adjuster.limits.margin_pct if self.spec.adjuster else 0.0
        for (q, lo, hi), name in zip(self._limit_rows(), names):
            ref = resolve(f"adjuster.{q}", tuple(self.hardpoints), ())
            margin = 0.01 * pct * abs(hi) if q in self.LIFT_LIMITS and hi else 0.0
            out.append(Bounds(name, ref, zero, zero, lower=lo, upper=hi,
                              key=paths.adjuster.limits[q], margin=margin))
        return out

    def _curve(self, rel: str, ref, key):
        import pandas as pd

        path = self.base / rel
        text = read_text(path, file=self.file, key=key)
        try:
            df = pd.read_csv(io.StringIO(text))
        except Exception as err:              # pandas' parser errors are many types
            raise InputError(f"cannot read curve file {str(path)!r}: {err}".splitlines()[0],
                             file=self.file, key=key) from None
        metric = ref.name.split("@")[0].split(".", 1)[-1]
        col = next((c for c in (ref.name, metric) if c in df.columns), None)
        if "travel_mm" not in df.columns or col is None:
            raise InputError(f"needs columns travel_mm and {metric} (has "
                             f"{', '.join(map(str, df.columns))})", file=str(path), key=key)
        z = pd.to_numeric(df["travel_mm"], errors="coerce").to_numpy(float)
        v = pd.to_numeric(df[col], errors="coerce").to_numpy(float)
        if len(z) < 2 or not (np.all(np.isfinite(z)) and np.all(np.isfinite(v))):
            raise InputError("needs at least two rows of finite numbers", file=str(path),
                             key=key)
        if np.any(np.diff(z) <= 0):
            raise InputError("travel_mm must increase row by row", file=str(path), key=key)
        if np.max(np.abs(z)) > MAX_TRAVEL_MM:          # as a target's over_travel_mm
            raise InputError(f"travel_mm reaches {np.max(np.abs(z)):g} mm: beyond "
                             f"±{MAX_TRAVEL_MM:g} mm of wheel travel", file=str(path),
                             key=key)
        return z, v

    def _check_reach(self, problem: Problem) -> None:
        """Every station a target needs must be reachable by the study's own design."""
        for axle, am in problem.axles.items():
            solver = CornerSolver(am.hardpoints)
            for t in problem.targets:
                if t.ref.axle != axle:
                    continue
                zs = np.union1d(t.stations, t.verify_stations)
                try:
                    solver.solve(zs)
                except KinematicsError as err:
                    raise InputError(f"{t.name}: {err.reason}", file=self.file,
                                     key=f"{t.key}.over_travel_mm") from None


    def _check_defined(self, problem: Problem) -> None:
        """Every target must have a value at the study's own design (the optimiser
        cannot start from NaN: a wheel rate without a spring rate, an instant centre
        at infinity)."""
        from ..optimise.numeric import numeric_context

        ctx = numeric_context(problem)
        for t in problem.targets:
            zs = t.stations if len(t.stations) > 1 else 0.0
            try:
                vals = np.asarray(t.ref.evaluate(ctx, zs), float).ravel()
            except KinematicsError:
                continue                       # the reach check speaks for geometry
            bad = ~np.isfinite(vals)
            if bad.any():
                where = "" if np.ndim(zs) == 0 else \
                    f" at {np.atleast_1d(zs)[bad[:np.size(zs)]][0]:g} mm of travel"
                raise InputError(f"{t.ref.name}"
                                 f" is undefined at the study's design{where} (the "
                                 "optimiser cannot start from it): check the inputs it "
                                 "reads", file=self.file, key=f"{t.key}.quantity")


def _grid(a: float, b: float, step: float) -> np.ndarray:
    n = int(math.floor((b - a) / step + 1e-9))
    return np.unique(np.round(np.append(a + step * np.arange(n + 1), b), 9))


def _never_defined(ref, hardpoints) -> str | None:
    """Why a corner-metric target names a metric its axle's corner never has (a
    steering axis on a trailing arm, anti-dive on a rear axle, ...), else None."""
    head, _, metric = ref.quantity.pattern.partition(".")
    if head != "{axle}" or ref.axle not in hardpoints:
        return None
    return never_defined(hardpoints[ref.axle]).get(metric)


def _source(axle: str):
    return lambda param, state: param_source(axle, param, state)
