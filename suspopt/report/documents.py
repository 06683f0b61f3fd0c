"""The result folder's documents as typed models: ``results.json`` (DESIGN.md) and the
parts of ``report_data.json`` the report reads. A folder edited by hand or by an
attacker is refused in one line naming the file, the key and why, never a traceback
deep in the layout.

Types are checked; extra keys are allowed (both formats are open: a newer suspopt may
add to them). Arrays the figures draw are lists of numbers (or nulls where a value is
undefined). JSON is read with a size cap and a nesting guard.
"""

from __future__ import annotations

import json
import os
import stat
from pathlib import Path
from typing import Any, Literal, Optional, Union

from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from ..errors import InputError
from ..optimise.targets import KINDS

MAX_JSON_BYTES = 256 << 20          # a full-vehicle report_data.json is about 1 MB
Num = Optional[float]


def read_json(path: Path, limit: int = MAX_JSON_BYTES, key: str | None = None):
    """The JSON document in ``path`` (a regular file, at most ``limit`` bytes), or one
    InputError: unreadable, not JSON, nested too deep."""
    try:
        st = os.stat(path)
        if not stat.S_ISREG(st.st_mode):
            raise InputError("is not a regular file", file=str(path), key=key)
        if st.st_size > limit:
            raise InputError(f"is {st.st_size} bytes, over the limit of {limit}",
                             file=str(path), key=key)
        with open(path, "rb") as f:
            blob = f.read(limit + 1)
        return json.loads(blob)
    except InputError:
        raise
    except RecursionError:
        raise InputError("is not a readable document: JSON nested too deep",
                         file=str(path), key=key) from None
    except (UnicodeDecodeError, json.JSONDecodeError) as err:
        raise InputError(f"is not JSON ({str(err).splitlines()[0][:120]})",
                         file=str(path), key=key) from None
    except OSError as err:
        raise InputError(f"cannot be read: {err.strerror or err}", file=str(path),
                         key=key) from None


class _Open(BaseModel):
    model_config = ConfigDict(extra="allow", strict=False)


# -- results.json ------------------------------------------------------------------------
class Target(_Open):
    name: str
    quantity: str
    kind: Literal[tuple(KINDS)]
    goal: Union[float, list[Num], str, None] = None
    tolerance: Num = None
    predicted: Num = None
    verified: Num = None
    unit: str
    pass_: bool = Field(alias="pass")
    agrees: Optional[bool] = None         # null: not independently verified
    verification: Optional[str] = None
    limited_by: Optional[list[Any]] = None
    over_travel_mm: Optional[list[float]] = None
    verified_range: Optional[list[Num]] = None
    message: Optional[str] = ""

    @model_validator(mode="after")
    def check_shape(self):
        problem = KINDS[self.kind].record_problem(self.goal, self.tolerance)
        if problem:
            raise ValueError(problem)
        if self.over_travel_mm is not None and len(self.over_travel_mm) != 2:
            raise ValueError("over_travel_mm is [from, to]")
        return self


class Variable(_Open):
    name: str
    baseline: float
    optimised: float
    lower: float
    upper: float
    unit: str
    active: bool = False


class Solver(_Open):
    iterations: Optional[int] = None
    time_s: Num = None
    message: str = ""
    starts: Optional[int] = 1
    objective: Num = None
    history: Optional[list[dict[str, Union[Num, str]]]] = None


class Option(_Open):
    values: dict[str, Union[str, float, int, bool, None]]
    status: str
    objective: Num = None
    targets: dict[str, dict[str, Union[bool, float, None]]]

    @model_validator(mode="after")
    def check_passes(self):
        if not all(isinstance(t.get("pass"), bool) for t in self.targets.values()):
            raise ValueError("every alternative's target has a pass flag")
        return self


class Choices(_Open):
    keys: list[str]
    chosen: int
    rule: str
    options: list[Option]


class Results(_Open):
    study: str
    description: Optional[str] = ""
    mode: Optional[str] = None
    status: str
    variables: list[Variable]
    targets: list[Target]
    solver: Solver
    conflicts: Optional[list[str]] = None
    warnings: list[str] = []
    quantities: dict[str, Any] = {}       # a table; its values are the registry's
    predicted_quantities: dict[str, Any] = {}
    soft_targets_missed: Optional[list[str]] = None
    suspopt_version: str = ""
    study_sha256: str = ""
    choices: Optional[Choices] = None


# -- report_data.json: what the report reads -----------------------------------------------
Series = list[Num]
Pair = dict[Literal["baseline", "optimised"], Num]


class Points(_Open):
    baseline: dict[str, list[float]]
    optimised: dict[str, list[float]]

    @model_validator(mode="after")
    def check_xyz(self):
        for design in (self.baseline, self.optimised):
            for name, p in design.items():
                if len(p) != 3:
                    raise ValueError(f"point {name[:80]!r} is not [x, y, z]")
        if set(self.baseline) - set(self.optimised):
            raise ValueError("every baseline point has an optimised one")
        return self


class Axle(_Open):
    name: str
    type: str
    side: str
    points: Points
    sweeps: dict[Literal["travel", "roll", "rack"], dict[str, dict[str, Series]]]


class Mode(_Open):
    kind: str
    frequency_hz: Num = None
    damping_ratio: Num = None


class Ride(_Open):
    speed_kmh: Num = None
    weighted_rms_m_s2: Pair
    comfort: dict[Literal["baseline", "optimised"], str]
    modes: dict[Literal["baseline", "optimised"], list[Mode]]
    bump: Optional[dict] = None


class RampEnd(_Open):
    roll_gradient_deg_per_g: Num = None
    lltd_front: Num = None


class Roll(_Open):
    ramp: dict[Literal["baseline", "optimised"], RampEnd]


class Stop(_Open):
    stop_distance_m: Num = None
    first_lock: Optional[str] = None


class Braking(_Open):
    share: Pair
    stop: dict[Literal["baseline", "optimised"], Stop]
    speed_kmh: Num = None
    mu: Num = None
    state: str = ""
    mass_kg: Num = None


class Strut(_Open):
    axle: str
    travel_mm: list[float]
    cases: list[str]
    side_load_N: dict[Literal["baseline", "optimised"], dict[str, Series]]
    inclination: dict

    @model_validator(mode="after")
    def check_cases(self):
        if not self.travel_mm:
            raise ValueError("travel_mm is empty")
        for d in self.side_load_N.values():
            for c in self.cases:
                if len(d.get(c, ())) != len(self.travel_mm) or all(v is None for v in d[c]):
                    raise ValueError(f"side_load_N of {c!r} is not one value per travel")
        return self


class Adjuster(_Open):
    kind: str
    model: dict[Literal["baseline", "optimised"], dict[str, Union[Num, str, bool]]]


class ReportData(_Open):
    vehicle: str = ""
    date: str = ""
    study_file: str = ""
    notes: list[str] = []
    baseline_quantities: dict[str, Any] = {}
    axles: dict[str, Axle] = {}
    ride: Optional[Ride] = None
    roll: Optional[Roll] = None
    braking: Optional[Braking] = None
    strut: Optional[Strut] = None
    adjuster: Optional[Adjuster] = None


def _where(err: ValidationError) -> tuple[str, str]:
    e = err.errors()[0]
    loc = ".".join(str(p) for p in e["loc"]) or None
    return loc, e["msg"].removeprefix("Value error, ")


def check(results, data, folder) -> None:
    """InputError (one line) unless both documents have the report's types."""
    for doc, model, name in ((results, Results, "results.json"),
                             (data, ReportData, "report_data.json")):
        if not isinstance(doc, dict):
            raise InputError("is not a JSON object", file=str(Path(folder) / name))
        try:
            model.model_validate(doc)
        except ValidationError as err:
            key, why = _where(err)
            raise InputError(f"not a suspopt result ({why})", file=str(Path(folder) / name),
                             key=key) from None
        except RecursionError:
            raise InputError("not a suspopt result: nested too deep",
                             file=str(Path(folder) / name)) from None
