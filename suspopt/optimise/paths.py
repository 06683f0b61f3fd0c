"""Study input paths, built by name instead of by hand: ``paths.axle("front").
spring_rate_N_per_mm`` is ``"axle.front.spring_rate_N_per_mm"``,
``paths.axle(a).hardpoint("uca_front").z`` is ``"axle.<a>.hardpoints.uca_front.z"``,
``paths.load_state(s).cg_height_mm`` is ``"load_states.<s>.cg_height_mm"``,
``paths.axle(a).strut.guide_spacing_mm``, ``paths.brakes[f"{axle}_pistons"]``.

A path is a ``str``; its attributes (and ``[key]`` for a computed key) are the paths
below it, so a new key or a new nested table needs nothing here. Which paths exist is
the study schema's business (:mod:`suspopt.study.schema`, listed by ``suspopt check
--inputs``); a test checks that every path the package builds is one it declares.
"""

from __future__ import annotations


class InputPath(str):
    """A dotted study input path; ``.key`` and ``[key]`` are the paths below it."""

    __slots__ = ()

    def __getattr__(self, key: str) -> "InputPath":
        if key.startswith("_"):
            raise AttributeError(key)
        return InputPath(f"{self}.{key}")

    def __getitem__(self, key):
        """``[key]``: the path below (an int or a slice indexes the text, as a str)."""
        if isinstance(key, str):
            return InputPath(f"{self}.{key}")
        return str.__getitem__(self, key)

    def hardpoint(self, name: str) -> "InputPath":
        """A point of an axle's corner: ``.x``, ``.y``, ``.z`` or ``.axis(a)`` below it."""
        return InputPath(f"{self}.hardpoints.{name}")

    def axis(self, a: str) -> "InputPath":
        if a not in ("x", "y", "z"):
            raise ValueError(f"no axis {a!r}")
        return InputPath(f"{self}.{a}")


class Paths:
    """The root of the study's input paths: the tables keyed by a name are methods."""

    vehicle = InputPath("vehicle")
    brakes = InputPath("brakes")
    braking = InputPath("braking")
    ride = InputPath("ride")
    handling = InputPath("handling")
    adjuster = InputPath("adjuster")

    @staticmethod
    def axle(axle: str) -> InputPath:
        return InputPath(f"axle.{axle}")

    @staticmethod
    def load_state(state: str) -> InputPath:
        return InputPath(f"load_states.{state}")

    @staticmethod
    def load_case(case: str) -> InputPath:
        return InputPath(f"load_cases.{case}")


paths = Paths()
