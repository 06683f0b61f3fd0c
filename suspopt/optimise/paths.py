"""Study input paths, built by name instead of by hand: ``paths.axle("front").
spring_rate_N_per_mm`` is ``"axle.front.spring_rate_N_per_mm"``,
``paths.axle(a).hardpoint("uca_front").z`` is ``"axle.<a>.hardpoints.uca_front.z"``,
``paths.load_state(s).cg_height_mm`` is ``"load_states.<s>.cg_height_mm"``.

The tables keyed by a name (an axle, a load state, a load case, a point) and the nested
tables are methods and attributes here; a key of a table is any attribute (or ``[key]``
for a computed one). Which keys exist is the study schema's business
(:mod:`suspopt.study.schema`, listed by ``suspopt check --inputs``); a test checks that
every path the package builds is one it declares.
"""

from __future__ import annotations


class Table:
    """A table of study inputs: its keys are attributes, its path is :attr:`prefix`."""

    __slots__ = ("prefix",)
    #: nested tables: attribute -> the table's class
    tables: dict[str, type["Table"]] = {}

    def __init__(self, prefix: str):
        self.prefix = prefix

    def __getattr__(self, key: str) -> str:
        if key.startswith("_"):
            raise AttributeError(key)
        cls = type(self).tables.get(key)
        return cls(f"{self.prefix}.{key}") if cls is not None else f"{self.prefix}.{key}"

    def __getitem__(self, key: str) -> str:
        return f"{self.prefix}.{key}"

    def __repr__(self) -> str:
        return f"<inputs {self.prefix}>"


class Point(Table):
    """A hardpoint's coordinates, ISO 8855 mm: ``.x``, ``.y``, ``.z`` or ``.axis(a)``."""

    def axis(self, a: str) -> str:
        if a not in ("x", "y", "z"):
            raise ValueError(f"no axis {a!r}")
        return f"{self.prefix}.{a}"


class Axle(Table):
    """``axle.<axle>``: its rates and masses, ``.bar``, ``.his``, ``.strut`` and its
    corner's points by :meth:`hardpoint`."""

    tables = {"bar": Table, "his": Table, "strut": Table}

    def hardpoint(self, name: str) -> Point:
        return Point(f"{self.prefix}.hardpoints.{name}")


class Ride(Table):
    tables = {"bump": Table, "seat": Table}


class Adjuster(Table):
    tables = {"screw": Table, "motor": Table, "limits": Table}


class Paths:
    """The root of the study's input paths."""

    vehicle = Table("vehicle")
    brakes = Table("brakes")
    braking = Table("braking")
    ride = Ride("ride")
    adjuster = Adjuster("adjuster")

    @staticmethod
    def axle(axle: str) -> Axle:
        return Axle(f"axle.{axle}")

    @staticmethod
    def load_state(state: str) -> Table:
        return Table(f"load_states.{state}")

    @staticmethod
    def load_case(case: str) -> Table:
        return Table(f"load_cases.{case}")


paths = Paths()
