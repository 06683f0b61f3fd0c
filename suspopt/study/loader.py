"""Loading a study file: validation, the hardpoint files, the inputs.

Every error is one :class:`~suspopt.errors.InputError` naming the study file (or the
hardpoint file), the dotted key and the reason. Paths in a study are relative to it.
The inputs are generated from the schema (:mod:`.registry`), ``[[choose]]`` is expanded
by :mod:`.choose`, and the problem is built by :func:`.build.build_problem`.
"""

from __future__ import annotations

import errno
import hashlib
import math
from dataclasses import dataclass, field, replace
from pathlib import Path

import casadi as ca
import numpy as np

from ..axles import AXLES
from ..errors import InputError
from ..geometry import HardpointSet, load_hardpoints
from ..geometry.bushings import check_bushings
from ..geometry.layouts import MACPHERSON
from ..input_files import load_toml, read_text
from ..kinematics.model import AXES
from ..optimise.inputs import InputSet
from ..optimise.paths import paths
from ..optimise.problem import Derived, Problem
from ..validation import parse_model
from .build import build_problem
from .choose import alternatives
from .registry import study_inputs
from .schema.study import NOT_YET, READ_ONLY, StudyFile
from .schema.types import IMPLICIT_STATE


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
        """The optimisation problem the study describes (:func:`.build.build_problem`)."""
        return build_problem(self)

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
    alts = alternatives(file, data, choose, lambda d: _study(file, sha, d))
    first = alts[0][1]
    first.choices = alts
    return first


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
                             key=paths.axle(axle).hardpoints) from None
        hp = load_hardpoints(path)
        if hp.suspension.axle != axle:
            raise InputError(f"{ad.hardpoints} is a {hp.suspension.axle} corner, not {axle}",
                             file=file, key=paths.axle(axle).hardpoints)
        hps[axle] = _bushed(hp, ad.bushings, file, axle)
    states = tuple(spec.load_states) or (IMPLICIT_STATE,)
    derived = _strut_seats(spec, hps, file)
    inputs = study_inputs(spec, hps, file)
    given = {i.path: i.value for i in inputs}
    for d in derived:                         # the baseline holds the generated values
        given.update({k: float(v) for k, v in d.apply(given.__getitem__).items()})
    inputs = InputSet([replace(i, value=given[i.path]) for i in inputs])
    if spec.braking is not None:
        _check_stop(spec, inputs, file)
    notes = tuple(f"{file}: [{k}] is read and checked; it is used by {what}"
                  for k, what in READ_ONLY.items() if k in data)
    return Study(file, sha, spec, hps, inputs, states, notes, derived)


def _bushed(hp: HardpointSet, table: dict, file: str, axle: str) -> HardpointSet:
    """The corner with the study's ``[axle.<axle>.bushings]`` over its file's, key by key."""
    if not table:
        return hp
    merged = dict(hp.bushings)
    merged.update({j: b.over(hp.bushings.get(j)) for j, b in table.items()})
    try:
        check_bushings(merged, hp.layout, prefix=f"axle.{axle}.bushings")
        out = hp.replace(bushings=merged)
    except InputError as err:
        raise err.located(file=file) from None
    out.file, out.imported = hp.file, hp.imported
    return out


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
    strut, corner = paths.axle(a).strut, paths.axle(a)

    def seats(get):
        top = ca.vertcat(*(get(corner.hardpoint("strut_top").axis(c)) for c in AXES))
        low = ca.vertcat(*(get(corner.hardpoint("strut_lower").axis(c)) for c in AXES))
        up, lo = inclined_spring_seats(top, low, s, get(strut.spring_inclination_deg),
                                       get(strut.spring_offset_mm),
                                       get(strut.spring_seat_distance_mm))
        return [up[i] for i in range(3)] + [lo[i] for i in range(3)]

    outputs = tuple(corner.hardpoint(n).axis(c) for n in ("spring_upper", "spring_lower")
                    for c in AXES)
    return (Derived(outputs, seats),)


def _check_stop(spec: StudyFile, inputs: InputSet, file: str) -> None:
    """The stop simulation that verifies ``braking.*`` pitches on the axles' ride rates:
    one must be given in [braking] or follow from an axle's spring rate."""
    for axle in AXLES:
        if getattr(spec.braking, f"{axle}_ride_rate_N_per_mm") is not None:
            return
        path = paths.axle(axle).spring_rate_N_per_mm
        if path in inputs and math.isfinite(inputs.get(path).value):
            return
    raise InputError("the stop simulation needs a ride rate: give an axle's "
                     "spring_rate_N_per_mm or [braking] front_ride_rate_N_per_mm",
                     file=file, key="braking")
