"""Loading a study file: validation, hardpoint files, the input set, the problem.

Every error is one :class:`~suspopt.errors.InputError` naming the study file (or the
hardpoint file), the dotted key and the reason. Paths in a study are relative to it.
"""

from __future__ import annotations

import copy
import errno
import hashlib
import io
import itertools
import math
from dataclasses import dataclass, field
from pathlib import Path

import casadi as ca
import numpy as np

from ..dynamics.adjuster import PARAMETERS
from ..errors import InputError, KinematicsError
from ..geometry import HardpointSet, load_hardpoints
from ..geometry.layouts import MACPHERSON
from ..input_files import load_toml, read_text
from ..kinematics.model import AXES
from ..kinematics.solver import CornerSolver
from ..kinematics.reasons import never_defined
from ..optimise.inputs import Input, InputSet, point_path
from ..optimise.problem import AxleModel, Derived, DesignVariable, Problem
from ..optimise.quantities import resolve
from ..optimise.targets import Bounds, Target, target_kind
from ..validation import parse_model
from . import limits
from .schema import MAX_TRAVEL_MM, NOT_YET, READ_ONLY, Choices, StudyFile

IMPLICIT_STATE = "design"        # the load state of a study that declares none


@dataclass
class Study:
    """A validated study: the file's model, its hardpoint sets and its inputs."""

    file: str
    sha256: str
    spec: StudyFile
    hardpoints: dict[str, HardpointSet]        # per axle, as the files say
    inputs: InputSet
    states: tuple[str, ...]
    notes: tuple[str, ...] = ()                  # tables read whose models arrive later
    derived: tuple[Derived, ...] = ()            # inputs made from other inputs
    #: [[choose]]: every alternative, (the values set, its study); empty without it
    choices: list[tuple[dict, "Study"]] = field(default_factory=list)

    @property
    def name(self) -> str:
        return self.spec.study.name

    @property
    def base(self) -> Path:
        return Path(self.file).parent

    def problem(self) -> Problem:
        """The optimisation problem the study describes (checked against the geometry:
        every travel a target needs is reachable by the baseline design)."""
        values = {i.path: i.value for i in self.inputs}
        # each axle's corner with the study's overrides (spring rate, vehicle data)
        axles = {a: AxleModel(a, AxleModel(a, hp).hardpoints_at(values, self.states[0]))
                 for a, hp in self.hardpoints.items()}
        variables = [] if self.spec.study.mode == "analyse" else self._variables()
        targets = self._targets(axles)
        s = self.spec.solver
        problem = Problem(self.inputs, axles, self.states, variables, targets,
                          s.max_iterations, s.tolerance, s.multi_start, s.seed,
                          self.settings(), self.derived)
        self._check_reach(problem)
        self._check_defined(problem)
        return problem

    def vehicle(self, state: str = ""):
        """The study's vehicle at a load state (:class:`suspopt.dynamics.vehicle.Vehicle`,
        SI, numbers from the baseline design), for use from Python."""
        from ..optimise.numeric import numeric_context
        from ..optimise.quantity_sets.comfort import vehicle_of

        return vehicle_of(numeric_context(self.problem()), state)

    def settings(self) -> dict:
        """The non-numeric settings the quantity sets read (:attr:`Problem.settings`)."""
        out = {}
        a = self.spec.adjuster
        if a is not None:
            out["adjuster"] = {"kind": a.screw.type, "axle": a.axle,
                               "motor": a.motor if isinstance(a.motor, str) else None}
        r = self.spec.ride
        if r is not None:
            out["ride"] = {"frequencies": r.frequencies, "seed": r.seed}
        return out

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
            if v.path in INTEGER_INPUTS or set(v.tie) & set(INTEGER_INPUTS):
                p = v.path if v.path in INTEGER_INPUTS else sorted(set(v.tie)
                                                                   & set(INTEGER_INPUTS))[0]
                raise InputError(f"{p} is {INTEGER_INPUTS[p]}, an integer: enumerate it "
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
                path = f"{box.point}.{a}"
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
        out = []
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
            if not ref.quantity.target:
                raise InputError(f"{t.quantity} is an analysis output (a simulation's), "
                                 "not something a target can hold", file=self.file,
                                 key=f"{key}.quantity")
            missing = ref.missing({i.path: i.value for i in self.inputs}, self.states)
            if missing:
                raise InputError(f"{t.quantity} needs {', '.join(missing)}, which the "
                                 "study does not give", file=self.file,
                                 key=f"{key}.quantity")
            never = _never_defined(ref, self.hardpoints)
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
            out.append(target_kind(t.kind).make(
                names[k], ref, stations, verify, goal=t.equal, tolerance=t.tolerance,
                lower=t.min, upper=t.max, weight=t.minimise or t.maximise, curve=curve,
                key=key, margin=t.margin))
        return out + self._adjuster_limits(names[len(out):])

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
                              key=f"adjuster.limits.{q}", margin=margin))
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


def load_study(path) -> Study:
    """Read and validate a study file and the hardpoint files it names. With
    ``[[choose]]``, the study is its first alternative and ``choices`` holds every
    alternative (each one validated, its problem built)."""
    file = str(path)
    sha = hashlib.sha256(read_text(path).encode("utf-8")).hexdigest()
    data = load_toml(path)
    choose = data.get("choose") if isinstance(data, dict) else None
    if not choose:
        return _study(file, sha, data)
    spec = parse_model(Choices, {"choose": choose}, "", file)   # the key may be unset
    for k, c in enumerate(spec.choose):
        if not _settable(data, c.key):
            raise InputError(f"{c.key!r} is not a value of a table the study has",
                             file=file, key=f"choose[{k}].key")
    try:                     # the file as written (a chosen key may be left out of it)
        _study(file, sha, data).problem()
    except InputError as err:
        if not (err.reason == "missing key" and err.key in {c.key for c in spec.choose}):
            raise
    first = {c.key: c.values[0] for c in spec.choose}
    for i, c in enumerate(spec.choose):              # each value alone first: exact keys
        for j, v in enumerate(c.values):
            try:
                _study(file, sha, _with(data, first | {c.key: v})).problem()
            except InputError as err:
                raise InputError(f"with {c.key} = {v!r}: {err.key + ': ' if err.key else ''}"
                                 f"{err.reason}", file=file,
                                 key=f"choose[{i}].values[{j}]") from None
    alts = []
    for combo in itertools.product(*(c.values for c in spec.choose)):
        over = dict(zip((c.key for c in spec.choose), combo))
        try:
            alt = _study(file, sha, _with(data, over))
            alt.problem()
        except InputError as err:
            what = ", ".join(f"{k} = {v!r}" for k, v in over.items())
            raise InputError(f"with {what}: {err.key + ': ' if err.key else ''}{err.reason}",
                             file=file, key="choose") from None
        alts.append((over, alt))
    first = alts[0][1]
    first.choices = alts
    return first


def _settable(data: dict, key) -> bool:
    """Whether a dotted key names a value in a table of ``data`` (existing or not)."""
    node = data
    for part in key.split(".")[:-1]:
        node = node.get(part) if isinstance(node, dict) else None
    return isinstance(node, dict)


def _with(data: dict, over: dict) -> dict:
    """A copy of the study data with dotted keys set."""
    out = copy.deepcopy(data)
    for key, value in over.items():
        node = out
        *head, leaf = key.split(".")
        for part in head:
            node = node[part]
        node[leaf] = value
    return out


def _study(file: str, sha: str, data) -> Study:
    for key, what in NOT_YET.items():
        if key in data:
            raise InputError(f"not supported yet (arrives with {what})", file=file, key=key)
    spec = parse_model(StudyFile, data, "", file)
    base = Path(file).parent
    hps = {}
    for axle, ad in spec.axle.items():
        path = base / ad.hardpoints
        try:
            path.stat()
        except OSError as err:            # a name too long for the system, say
            why = "not found" if err.errno == errno.ENOENT else \
                f"cannot be read ({err.strerror.lower()})"
            raise InputError(f"hardpoint file {str(path)!r} {why}", file=file,
                             key=f"axle.{axle}.hardpoints") from None
        hp = load_hardpoints(path)
        if hp.suspension.axle != axle:
            raise InputError(f"{ad.hardpoints} is a {hp.suspension.axle} corner, not {axle}",
                             file=file, key=f"axle.{axle}.hardpoints")
        hps[axle] = hp
    states = tuple(spec.load_states) or (IMPLICIT_STATE,)
    derived = _strut_seats(spec, hps, file)
    inputs = _inputs(spec, hps, file)
    given = {i.path: i.value for i in inputs}
    for d in derived:                         # the baseline holds the generated values
        given.update({k: float(v) for k, v in d.apply(given.__getitem__).items()})
    inputs = InputSet([Input(i.path, given[i.path], i.unit, i.description) for i in inputs])
    if spec.braking is not None:
        _check_stop(spec, inputs, file)
    notes = tuple(f"{file}: [{k}] is read and checked; it is used by {what}"
                  for k, what in READ_ONLY.items() if k in data)
    return Study(file, sha, spec, hps, inputs, states, notes, derived)


def _strut_seats(spec: StudyFile, hps: dict[str, HardpointSet], file: str
                 ) -> tuple[Derived, ...]:
    """The [strut] table checked against its axle; the spring seats it generates (from
    an inclination and an offset) as derived inputs."""
    st = spec.strut
    if st is None:
        return ()
    hp = hps.get(st.axle)
    if hp is None or hp.layout is not MACPHERSON:
        why = "the study has no such axle" if hp is None else f"it is a {hp.type} corner"
        raise InputError(f"[strut] describes the {st.axle} axle's MacPherson strut, but "
                         f"{why}", file=file, key="strut.axle")
    length = float(np.linalg.norm(hp["strut_top"] - hp["strut_lower"]))
    if st.guide_below_top_mm is not None and st.guide_below_top_mm >= length:
        raise InputError(f"{st.guide_below_top_mm:g} mm puts the rod guide below the "
                         f"strut's lower point ({length:.1f} mm from the top mount)",
                         file=file, key="strut.guide_below_top_mm")
    if st.spring_inclination_deg is None:
        return ()
    from ..dynamics.spring_axis import inclined_spring_seats

    a, s = st.axle, hp.side_sign
    pre = f"axle.{a}.strut."

    def seats(get):
        top = ca.vertcat(*(get(point_path(a, "strut_top", c)) for c in AXES))
        low = ca.vertcat(*(get(point_path(a, "strut_lower", c)) for c in AXES))
        up, lo = inclined_spring_seats(top, low, s, get(pre + "spring_inclination_deg"),
                                       get(pre + "spring_offset_mm"),
                                       get(pre + "spring_seat_distance_mm"))
        return [up[i] for i in range(3)] + [lo[i] for i in range(3)]

    outputs = tuple(point_path(a, n, c) for n in ("spring_upper", "spring_lower")
                    for c in AXES)
    return (Derived(outputs, seats),)


def _check_stop(spec: StudyFile, inputs: InputSet, file: str) -> None:
    """The stop simulation that verifies ``braking.*`` pitches on the axles' ride rates:
    one must be given in [braking] or follow from an axle's spring rate."""
    for axle in ("front", "rear"):
        if getattr(spec.braking, f"{axle}_ride_rate_N_per_mm") is not None:
            return
        path = f"axle.{axle}.spring_rate_N_per_mm"
        if path in inputs and math.isfinite(inputs.get(path).value):
            return
    raise InputError("the stop simulation needs a ride rate: give an axle's "
                     "spring_rate_N_per_mm or [braking] front_ride_rate_N_per_mm",
                     file=file, key="braking")


def _inputs(spec: StudyFile, hps: dict[str, HardpointSet], file: str) -> list[Input]:
    nan = float("nan")
    out: list[Input] = []

    def add(path, value, unit, desc):
        out.append(Input(path, nan if value is None else float(value), unit, desc))

    def shared(key, attr, given):
        """A vehicle value: the study's, else the hardpoint files' (which must agree)."""
        if given is not None:
            return given
        vals = {getattr(hp.vehicle, attr) for hp in hps.values()} - {None}
        if len(vals) > 1:
            raise InputError(f"the hardpoint files disagree ({', '.join(map(str, vals))}): "
                             "give it in the study", file=file, key=key)
        return vals.pop() if vals else None

    for axle, hp in hps.items():
        ad = spec.axle[axle]
        for n in hp.point_names():
            for a, c in zip(AXES, hp.points[n]):
                add(point_path(axle, n, a), c, "mm", f"{axle} {n} {a} (ISO 8855)")
        pre = f"axle.{axle}."
        add(pre + "loaded_radius_mm", hp.wheel.loaded_radius_mm, "mm", "loaded tyre radius")
        add(pre + "spring_rate_N_per_mm", ad.spring_rate_N_per_mm or hp.spring.rate_N_per_mm,
            "N/mm", "coil spring rate")
        add(pre + "spring_free_length_mm", hp.spring.free_length_mm, "mm",
            "spring free length")
        add(pre + "unsprung_mass_kg", ad.unsprung_mass_kg, "kg", "unsprung mass per corner")
        add(pre + "tyre_rate_N_per_mm", ad.tyre_rate_N_per_mm or hp.wheel.tyre_rate_N_per_mm,
            "N/mm", "tyre vertical rate")
        add(pre + "damping_N_s_per_m", ad.damping_N_s_per_m, "N s/m", "wheel damping")
        add(pre + "arb_N_m_per_deg", ad.arb_N_m_per_deg, "N m/deg", "anti-roll bar")
        if ad.bar is not None:
            b = ad.bar
            for key, unit, what in (("torsional_rate_N_m_per_rad", "N m/rad", "twist rate"),
                                    ("diameter_mm", "mm", "diameter"),
                                    ("active_length_mm", "mm", "active length"),
                                    ("shear_modulus_MPa", "MPa", "shear modulus"),
                                    ("lever_mm", "mm", "lever arm"),
                                    ("installation_ratio", "-", "installation ratio")):
                add(pre + "bar." + key, getattr(b, key), unit, f"anti-roll bar {what}")
        if ad.his is not None:
            for key, unit in (("piston_radius_mm", "mm"), ("rod_radius_mm", "mm"),
                              ("accumulator_volume_l", "l"), ("precharge_bar", "bar"),
                              ("liquid_volume_l", "l"), ("polytropic_index", "-"),
                              ("motion_ratio", "-")):
                add(pre + "his." + key, getattr(ad.his, key), unit, f"HIS {key}")
    add("vehicle.wheelbase_mm", shared("vehicle.wheelbase_mm", "wheelbase_mm",
                                       spec.vehicle.wheelbase_mm), "mm", "wheelbase")
    add("vehicle.c_factor_mm_per_rev", shared("vehicle.c_factor_mm_per_rev",
                                              "c_factor_mm_per_rev",
                                              spec.vehicle.c_factor_mm_per_rev),
        "mm/rev", "rack travel per steering-wheel turn")
    add("vehicle.overall_length_mm", spec.vehicle.overall_length_mm, "mm", "overall length")
    add("vehicle.roof_height_mm", spec.vehicle.roof_height_mm, "mm", "roof height")
    add("vehicle.drive_front_share", shared("vehicle.drive_front_share",
                                            "drive_front_fraction",
                                            spec.vehicle.drive_front_share), "-",
        "share of the drive force on the front axle")
    add("brakes.front_share", shared("brakes.front_share", "brake_front_fraction",
                                     spec.brakes.front_share), "-",
        "share of the braking force on the front axle")
    bk = spec.brakes
    for key, unit, what in (
            ("time_constant_s", "s", "line pressure lag"),
            ("front_torque_N_m_per_MPa", "N m/MPa", "front brake torque per pressure"),
            ("rear_torque_N_m_per_MPa", "N m/MPa", "rear brake torque per pressure"),
            ("pads_per_caliper", "-", "pads per calliper"),
            ("pad_mu", "-", "pad friction"),
            ("front_piston_area_mm2", "mm2", "front calliper piston area"),
            ("front_pistons", "-", "pistons per front calliper"),
            ("rear_piston_area_mm2", "mm2", "rear calliper piston area"),
            ("rear_pistons", "-", "pistons per rear calliper"),
            ("front_effective_radius_mm", "mm", "front disc effective radius"),
            ("rear_effective_radius_mm", "mm", "rear disc effective radius"),
            ("pedal_force_N", "N", "pedal force"),
            ("pedal_ratio", "-", "pedal leverage"),
            ("booster_gain", "-", "brake servo gain"),
            ("master_cylinder_bore_mm", "mm", "master-cylinder bore"),
            ("caliper_clearance_mm", "mm", "calliper running clearance"),
            ("pedal_travel_mm", "mm", "pedal travel")):
        add(f"brakes.{key}", getattr(bk, key), unit, what)
    if spec.braking is not None:
        b = spec.braking
        lo, hi = b.mu_range if b.mu_range is not None else (b.mu, b.mu)
        radius = b.rolling_radius_mm
        if radius is None:
            radius = next(iter(hps.values())).wheel.loaded_radius_mm
        add("braking.speed_kmh", b.speed_kmh, "km/h", "initial speed of the stop")
        add("braking.mu", b.mu, "-", "tyre-road friction coefficient")
        add("braking.mu_min", lo, "-", "lowest friction of the front-locks-first range")
        add("braking.mu_max", hi, "-", "highest friction of the front-locks-first range")
        add("braking.reaction_time_s", b.reaction_time_s, "s", "driver reaction time")
        add("braking.build_up_time_s", b.build_up_time_s, "s", "brake build-up time")
        add("braking.rolling_radius_mm", radius, "mm", "tyre rolling radius")
        add("braking.abs", 1.0 if b.abs else 0.0, "-", "ABS in the stop simulation (1 = on)")
        for key, unit, what in (
                ("grade_pct", "%", "road grade, + uphill"),
                ("drag_area_m2", "m2", "aerodynamic drag area"),
                ("air_density_kg_per_m3", "kg/m3", "air density"),
                ("rolling_resistance", "-", "rolling resistance coefficient"),
                ("wheel_inertia_kg_m2", "kg m2", "rotating inertia per wheel"),
                ("front_ride_rate_N_per_mm", "N/mm", "front ride rate per wheel"),
                ("rear_ride_rate_N_per_mm", "N/mm", "rear ride rate per wheel"),
                ("front_damping_N_s_per_m", "N s/m", "front damping per wheel"),
                ("rear_damping_N_s_per_m", "N s/m", "rear damping per wheel"),
                ("anti_dive_pct", "%", "front anti-dive"),
                ("anti_lift_pct", "%", "rear anti-lift in braking"),
                ("tyre_B", "-", "Magic Formula B"), ("tyre_C", "-", "Magic Formula C"),
                ("tyre_E", "-", "Magic Formula E"),
                ("relaxation_length_mm", "mm", "tyre relaxation length")):
            add(f"braking.{key}", getattr(b, key), unit, what)
    if spec.ride is not None:
        from ..dynamics.road import road_class_gd_n0

        r = spec.ride
        add("ride.road_gd_n0_m3", road_class_gd_n0(r.road_class), "m3",
            f"ISO 8608 class {r.road_class} roughness G_d(n0)")
        add("ride.speed_kmh", r.speed_kmh, "km/h", "speed of the comfort quantities")
        add("ride.driver_x_mm", r.driver_x_mm, "mm", "driver ahead of the CG")
        add("ride.driver_y_mm", r.driver_y_mm, "mm", "driver left of the centre plane")
        add("ride.duration_s", r.duration_s, "s", "random-road verification run")
        for key in ("height_mm", "length_mm", "speed_kmh"):
            add(f"ride.bump.{key}", getattr(r.bump, key), key.rsplit("_", 1)[-1],
                f"speed bump {key}")
        if r.seat is not None:
            for key, unit in (("mass_kg", "kg"), ("stiffness_N_per_m", "N/m"),
                              ("damping_N_s_per_m", "N s/m")):
                add(f"ride.seat.{key}", getattr(r.seat, key), unit, f"seat {key}")
    if spec.strut is not None and spec.strut.axle in hps:
        st, hp = spec.strut, hps[spec.strut.axle]
        pre = f"axle.{st.axle}.strut."
        for key, unit, what in (
                ("guide_below_top_mm", "mm", "rod guide below the top mount at design"),
                ("guide_spacing_mm", "mm", "rod guide to piston at design"),
                ("friction_coefficient", "-", "rod guide and piston friction coefficient"),
                ("spring_inner_diameter_mm", "mm", "coil inner diameter"),
                ("damper_body_diameter_mm", "mm", "damper tube outer diameter")):
            add(pre + key, getattr(st, key), unit, what)
        if st.spring_inclination_deg is not None:
            add(pre + "spring_inclination_deg", st.spring_inclination_deg, "deg",
                "spring axis inclination about the top mount (+ lower seat outboard)")
            add(pre + "spring_offset_mm", st.spring_offset_mm or 0.0, "mm",
                "spring upper seat offset from the top mount (+ outboard)")
            add(pre + "spring_seat_distance_mm",
                np.linalg.norm(hp["spring_lower"] - hp["spring_upper"]), "mm",
                "spring seat to seat (the hardpoint file's)")
    for c in spec.load_cases:
        for key, unit, what in (("ax_g", "g", "longitudinal acceleration"),
                                ("ay_g", "g", "lateral acceleration"),
                                ("vertical_factor", "-", "vertical load factor")):
            add(f"load_cases.{c.name}.{key}", getattr(c, key), unit, f"{c.name}: {what}")
    if spec.adjuster is not None:
        _adjuster_inputs(spec.adjuster, add)
    if spec.load_states:
        for s, ls in spec.load_states.items():
            add(f"load_states.{s}.mass_kg", ls.mass_kg, "kg", f"{s}: vehicle mass")
            add(f"load_states.{s}.front_fraction", ls.front_fraction, "-",
                f"{s}: static front weight share")
            add(f"load_states.{s}.cg_height_mm", ls.cg_height_mm, "mm", f"{s}: CG height")
            add(f"load_states.{s}.roll_inertia_kg_m2", ls.roll_inertia_kg_m2, "kg m2",
                f"{s}: roll inertia")
            add(f"load_states.{s}.pitch_inertia_kg_m2", ls.pitch_inertia_kg_m2, "kg m2",
                f"{s}: pitch inertia")
    else:
        add(f"load_states.{IMPLICIT_STATE}.cg_height_mm",
            shared("load_states", "cg_height_mm", None), "mm",
            "CG height (from the hardpoint files)")
    return out


#: inputs that are integers: a variable cannot move them (enumerate with [[choose]])
INTEGER_INPUTS = {"adjuster.screw.starts": "the number of thread starts"}


def _adjuster_inputs(a, add) -> None:
    """The ``[adjuster]`` numbers as inputs (``adjuster.screw.pitch_mm`` ...); the motor's
    constants from the catalogue when it is named."""
    s = a.screw
    add("adjuster.load_N", a.load_N, "N", "screw axial load (NaN: from the corner)")
    add("adjuster.lift_mm", a.lift_mm, "mm", "seat lift")
    add("adjuster.supply_voltage_V", a.supply_voltage_V, "V", "supply voltage")
    add("adjuster.damper_tube_diameter_mm", a.damper_tube_diameter_mm, "mm",
        "damper tube outer diameter")
    add("adjuster.reduction", a.reduction, "-", "reduction ratio, motor to screw")
    add("adjuster.reduction_efficiency", a.reduction_efficiency, "-",
        "belt and gear train efficiency")
    add("adjuster.current_limit_A", a.current_limit_A, "A",
        "supply/driver current limit (NaN: none)")
    add("adjuster.actuation_time_s", a.limits.lift_time_s, "s",
        "specified actuation time, [adjuster.limits] lift_time_s (seed 000's t)")
    for key, value, unit, what in (
            ("diameter_mm", s.diameter_mm, "mm", "screw nominal diameter"),
            ("pitch_mm", s.pitch_mm, "mm", "screw pitch"),
            ("starts", s.starts, "-", "thread starts (an integer)"),
            ("friction", s.mu, "-", "thread friction coefficient"),
            ("wall_mm", s.wall_mm, "mm", "screw wall under the thread root"),
            ("ball_diameter_mm", s.ball_mm, "mm", "ball diameter (ball screws)"),
            ("collar_friction", s.collar_friction, "-", "thrust collar friction"),
            ("collar_diameter_mm", s.collar_diameter_mm, "mm", "thrust collar diameter"),
            ("inertia_kg_cm2", s.inertia_kg_cm2, "kg cm2", "screw-side inertia")):
        add(f"adjuster.screw.{key}", value, unit, what)
    m = a.motor_constants
    for key, info in type(m).model_fields.items():
        add(f"adjuster.motor.{key}", getattr(m, key), PARAMETERS[key],
            f"motor: {info.description}")
