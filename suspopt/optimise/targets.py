"""Target kinds: a goal on a quantity over a set of wheel-travel stations (0 = design).

Each kind is one class, and everything that depends on the kind is on it: its band
(the NLP's scaled constraint rows and their bounds), its objective term, the one number
it reports from its values over the stations, its pass test on the verified values, and
its goal as results.json holds it and as a person reads it. The optimiser, the
verification, the study's results, the report and the command line all ask the class.

Adding a kind is one subclass here, named by its ``kind=`` (the string results.json
carries), e.g. ``class AtTravel(Target, kind="at_travel")`` (tests/optimise/test_targets.py);
a study file names it by a key of the study schema's ``[[targets]]``.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import KW_ONLY, dataclass, fields
from typing import TYPE_CHECKING, ClassVar

import numpy as np

if TYPE_CHECKING:                      # the report reads the kinds without the registry
    from .quantities import QuantityRef

#: the NLP's default margin inside a target's band, as a fraction of its scale
DEFAULT_MARGIN = 1e-3
AGREEMENT = 0.01          # predicted and verified agree within 1 % of the quantity's scale
BOUND_SLACK = 1e-6        # bounds hold to the solver's tolerance (x the quantity's scale)

#: kind name -> class, in the order the kinds are defined
KINDS: dict[str, type[Target]] = {}


def target_kind(kind: str) -> type[Target]:
    """The class of a kind named by its results.json string."""
    return KINDS[kind]


def _num(v) -> str:
    return f"{v:g}"


@dataclass(frozen=True)
class Target(ABC):
    """A goal on ``ref`` at the NLP's ``stations`` (mm of wheel travel), verified at
    ``verify_stations``. ``tolerance``: the band (equal) or RMS allowance (curve), and
    reported as the study gives it for any kind; ``key``: where the target is in the
    study file (messages)."""

    name: str
    ref: QuantityRef
    stations: np.ndarray
    verify_stations: np.ndarray
    _: KW_ONLY
    tolerance: float | None = None
    key: str = ""

    kind: ClassVar[str]
    #: the objective pulls it towards its goal, which a compromise may miss (a missed
    #: soft target is a compromise of the optimum, not a verification failure)
    soft: ClassVar[bool] = False

    def __init_subclass__(cls, kind: str | None = None, **kw):
        super().__init_subclass__(**kw)
        if kind is not None:
            cls.kind = kind
            KINDS[kind] = cls

    @property
    def unit(self) -> str:
        return self.ref.quantity.unit

    @property
    def scale(self) -> float:
        """What the NLP divides its values by (the unit's nominal size by default)."""
        return self.ref.quantity.scale

    @property
    def nlp_margin(self) -> float:
        """How far inside its band the NLP holds it (in the quantity's unit)."""
        return 0.0

    @classmethod
    def holds(cls, parts: str | None, lower=None, upper=None) -> bool:
        """Whether it can hold a quantity of ``parts`` (None: one value; "largest" or
        "smallest" of several, each of which the NLP holds)."""
        return parts is None

    # -- the NLP ------------------------------------------------------------------------
    def parameters(self) -> tuple[float, ...]:
        """Its goals that are the NLP's parameters (a sweep changes them without a new
        transcription)."""
        return ()

    def structure(self) -> tuple:
        """Everything the NLP is made from but its parameters and band bounds."""
        return (self.name, self.ref.name, self.kind, self.stations.tolist(), self.tolerance)

    def nlp(self, v, p, epigraph):
        """(constraint rows or None, objective term or None) for its values ``v`` (a
        column over the stations), ``p`` its parameters' symbols; ``epigraph()`` makes
        an epigraph variable."""
        return None, None

    def band(self) -> tuple[float, float]:
        """The bounds of its scaled constraint rows."""
        return -np.inf, np.inf

    def epigraph_start(self, values) -> float:
        """The start of its epigraph variable from its values at the NLP's start (only
        a kind whose :meth:`nlp` makes an epigraph is asked)."""
        raise TypeError(f"a {self.kind} target makes no epigraph")

    def pull(self, v):
        """Its objective's pull towards its goal (a soft target's term, at its own
        goal), for :func:`~suspopt.optimise.nlp.limited_by`."""
        raise TypeError(f"a {self.kind} target has no goal to pull to")

    # -- the convex rate layer -------------------------------------------------------------
    convex: ClassVar[bool] = True     # the rate layer can hold it on an affine quantity
    in_objective: ClassVar[bool] = False      # it has a convex_objective term

    def interval(self) -> tuple[float | None, float | None]:
        """The values the optimiser holds it to (margins applied; None: open)."""
        return None, None

    def convex_objective(self, q, square):
        """Its objective term on an affine cvxpy expression ``q`` (None: none);
        ``square`` the solver's square."""
        return None

    # -- reading the values -------------------------------------------------------------------
    def reduce(self, values, z) -> float:
        """The one number it reports from its values at travels ``z``."""
        v = np.atleast_1d(np.asarray(values, float))
        return float(v[0]) if v.size == 1 else self._reduce(v, z)

    def _reduce(self, v: np.ndarray, z) -> float:
        """The one number from values at several stations (a kind held over travel says
        how: its worst station, its RMS error, ...)."""
        raise TypeError(f"a {self.kind} target has no reduction over stations")

    def agrees(self, v: float, predicted, spread: float) -> bool:
        """Whether the verified ``v`` confirms the NLP's ``predicted``: within
        AGREEMENT of the scale, or the verification's relative ``spread``."""
        return predicted is not None and abs(v - predicted) <= max(
            AGREEMENT * self.ref.quantity.scale, spread * abs(predicted))

    @abstractmethod
    def passes(self, v: float, values: np.ndarray, predicted, stat: float,
               fuller: float) -> bool:
        """The pass test on the verified value ``v`` and the ``values`` at the
        verification stations; ``stat`` a statistical verification's relative spread,
        ``fuller`` a fuller verification model's allowance."""

    # -- results.json and what a person reads --------------------------------------------------
    def goal_record(self):
        """Its goal as results.json holds it."""
        return self.kind

    @classmethod
    def goal_text(cls, goal, tolerance) -> str:
        """The goal, from its results.json record, as the study file gives it."""
        return cls.kind

    @classmethod
    def shortfall_text(cls, verified, unit: str, goal, tolerance, num) -> str:
        """What a missed target reached against its goal (``num`` formats a number)."""
        return f"{num(verified)} {unit}, goal {cls.goal_text(goal, tolerance)}"

    @classmethod
    def record_band(cls, goal, tolerance):
        """(lower, upper) of the values it allows, from its record (None: no band)."""
        return None

    @classmethod
    def record_problem(cls, goal, tolerance) -> str | None:
        """What is wrong with a results.json record of this kind (None: nothing)."""
        return None

    @classmethod
    def make(cls, name, ref, stations, verify_stations, **given) -> Target:
        """The target from every value a study may give; the ones it takes are read
        (the study's schema has refused the others), None meaning not given."""
        own = {f.name for f in fields(cls)}
        return cls(name, ref, stations, verify_stations,
                   **{k: v for k, v in given.items() if k in own and v is not None})


def _sumsqr(e):
    """The NLP's sum of squares (casadi imported here, not by the report)."""
    import casadi as ca

    return ca.sumsqr(e)


def _sumsqr_mean(e):
    return _sumsqr(e) / e.numel()


@dataclass(frozen=True, kw_only=True)
class Equal(Target, kind="equal"):
    """goal ± tolerance at every station; the objective pulls it to the goal."""

    goal: float
    margin: float = 0.0       # the NLP keeps this far inside (0: DEFAULT_MARGIN)
    soft: ClassVar[bool] = True
    in_objective: ClassVar[bool] = True

    @property
    def scale(self) -> float:
        return self.tolerance

    @property
    def nlp_margin(self) -> float:
        return self.margin or DEFAULT_MARGIN * self.tolerance

    def parameters(self):
        return (self.goal,)

    def structure(self):
        return super().structure() + (self.margin,)

    def nlp(self, v, p, epigraph):
        (goal,) = p
        return (v - goal) / self.scale, _sumsqr((v - goal) / self.scale) / v.numel()

    def band(self):
        band = 1.0 - self.nlp_margin / self.scale
        return -band, band

    def pull(self, v):
        return _sumsqr_mean((v - self.goal) / self.scale)

    def interval(self):
        band = self.tolerance - self.nlp_margin
        return self.goal - band, self.goal + band

    def convex_objective(self, q, square):
        return square((q - self.goal) / self.scale)

    def _reduce(self, v, z):
        return float(v[np.argmax(np.abs(v - self.goal))])     # the farthest from the goal

    def passes(self, v, values, predicted, stat, fuller):
        return abs(v - self.goal) <= self.tolerance * (1 + 1e-9) + stat * abs(self.goal)

    def goal_record(self):
        return self.goal

    @classmethod
    def goal_text(cls, goal, tolerance):
        return f"{_num(goal)} ± {_num(tolerance)}"

    @classmethod
    def record_band(cls, goal, tolerance):
        return goal - tolerance, goal + tolerance

    @classmethod
    def record_problem(cls, goal, tolerance):
        if not (isinstance(goal, float) and tolerance is not None):
            return "an equal target needs a number goal and a tolerance"
        return None


@dataclass(frozen=True, kw_only=True)
class Bounds(Target, kind="bounds"):
    """lower <= value <= upper at every station (either may be open)."""

    lower: float | None = None
    upper: float | None = None
    margin: float = 0.0       # the NLP keeps this far inside (0: DEFAULT_MARGIN)

    @property
    def nlp_margin(self) -> float:
        """``margin``, else DEFAULT_MARGIN of the unit's nominal size, at most a quarter
        of a two-sided band: an optimum on an edge verifies with room rather than on
        the last digit."""
        if self.margin:
            return self.margin
        m = DEFAULT_MARGIN * self.ref.quantity.scale
        if self.lower is not None and self.upper is not None:
            m = min(m, 0.25 * (self.upper - self.lower))
        return m

    @classmethod
    def holds(cls, parts, lower=None, upper=None):
        # every part below a max holds the largest; above a min, the smallest
        return parts is None or (parts == "largest" and lower is None) or \
            (parts == "smallest" and upper is None)

    def structure(self):
        return super().structure() + (self.lower is None, self.upper is None, self.margin)

    def nlp(self, v, p, epigraph):
        return v / self.scale, None

    def band(self):
        s, m = self.scale, self.nlp_margin
        return (-np.inf if self.lower is None else (self.lower + m) / s,
                np.inf if self.upper is None else (self.upper - m) / s)

    def interval(self):
        m = self.nlp_margin
        return (None if self.lower is None else self.lower + m,
                None if self.upper is None else self.upper - m)

    def _reduce(self, v, z):
        """The value nearest to (or past) a bound."""
        margins = []
        if self.lower is not None:
            margins.append((v - self.lower, v))
        if self.upper is not None:
            margins.append((self.upper - v, v))
        m, vals = min(margins, key=lambda mv: mv[0].min())
        return float(vals[np.argmin(m)])

    def passes(self, v, values, predicted, stat, fuller):
        eps = BOUND_SLACK * self.ref.quantity.scale
        lo, hi = self.lower, self.upper
        return (lo is None or values.min() >= lo - eps - stat * abs(lo)) and \
            (hi is None or values.max() <= hi + eps + stat * abs(hi))

    def goal_record(self):
        return [self.lower, self.upper]

    @classmethod
    def goal_text(cls, goal, tolerance):
        lo, hi = goal
        return f"[{'−∞' if lo is None else _num(lo)}, {'∞' if hi is None else _num(hi)}]"

    @classmethod
    def record_band(cls, goal, tolerance):
        lo, hi = goal
        return lo, hi

    @classmethod
    def record_problem(cls, goal, tolerance):
        if not (isinstance(goal, list) and len(goal) == 2):
            return "a bounds target's goal is [lower, upper]"
        return None


@dataclass(frozen=True, kw_only=True)
class Curve(Target, kind="curve"):
    """Goal values over travel (``curve``: travel_mm, value), least squares; passes on
    the RMS deviation within ``tolerance``."""

    curve: tuple[np.ndarray, np.ndarray]
    soft: ClassVar[bool] = True
    convex: ClassVar[bool] = False

    @property
    def scale(self) -> float:
        return self.tolerance

    def curve_at(self, z) -> np.ndarray:
        return np.interp(z, *self.curve)

    def structure(self):
        return super().structure() + ([c.tolist() for c in self.curve],)

    def nlp(self, v, p, epigraph):
        return None, _sumsqr((v - self.curve_at(self.stations)) / self.scale) / v.numel()

    def pull(self, v):
        return _sumsqr_mean((v - self.curve_at(self.stations)) / self.scale)

    def reduce(self, values, z):
        v = np.atleast_1d(np.asarray(values, float))          # one station is an RMS too
        return float(np.sqrt(np.mean((v - self.curve_at(z)) ** 2)))

    def agrees(self, v, predicted, spread):
        return predicted is not None and abs(v - predicted) <= max(
            AGREEMENT * self.tolerance, spread * abs(predicted))

    def passes(self, v, values, predicted, stat, fuller):
        return v <= self.tolerance

    def goal_record(self):
        return "curve"

    @classmethod
    def goal_text(cls, goal, tolerance):
        return f"curve, RMS ≤ {_num(tolerance)}"

    @classmethod
    def shortfall_text(cls, verified, unit, goal, tolerance, num):
        return f"rms error {num(verified)} {unit} > {num(tolerance)}"

    @classmethod
    def record_problem(cls, goal, tolerance):
        return None if tolerance is not None else "a curve target needs a tolerance"


@dataclass(frozen=True, kw_only=True)
class Minimise(Target, kind="minimise"):
    """The largest value over the stations, made as small as the others allow
    (``weight`` relative to the other targets); passes when the verification confirms
    the prediction."""

    weight: float = 1.0
    in_objective: ClassVar[bool] = True
    sign: ClassVar[float] = 1.0
    parts: ClassVar[str] = "largest"         # the part of several values it holds

    @classmethod
    def holds(cls, parts, lower=None, upper=None):
        return parts in (None, cls.parts)

    def structure(self):
        return super().structure() + (self.weight,)

    def nlp(self, v, p, epigraph):
        if v.numel() == 1:
            return None, self.sign * self.weight * v / self.scale
        e = epigraph()                             # minimax: an epigraph variable
        return self.sign * v / self.scale - e, self.weight * e

    def band(self):
        return -np.inf, 0.0

    def epigraph_start(self, values) -> float:
        return np.max(self.sign * values / self.scale)

    def convex_objective(self, q, square):
        return self.sign * self.weight * q / self.scale

    def _reduce(self, v, z):
        return float(v.max())

    def passes(self, v, values, predicted, stat, fuller):
        return self.agrees(v, predicted, stat + fuller)


@dataclass(frozen=True, kw_only=True)
class Maximise(Minimise, kind="maximise"):
    """The smallest value over the stations, made as large as the others allow."""

    sign: ClassVar[float] = -1.0
    parts: ClassVar[str] = "smallest"

    def _reduce(self, v, z):
        return float(v.min())
