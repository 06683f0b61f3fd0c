"""The two axles' names, spelt once.

:class:`AxleName` is a :class:`enum.StrEnum`: a member equals its string (``"front"``),
hashes like it (a dict keyed by the study's strings finds it) and formats as it in
f-strings, paths, TOML and JSON, so code that names an axle by this enum reads and
writes the same text as before.
"""

from __future__ import annotations

from enum import StrEnum


class AxleName(StrEnum):
    FRONT = "front"
    REAR = "rear"

    @property
    def other(self) -> "AxleName":
        """The other axle."""
        return AxleName.REAR if self is AxleName.FRONT else AxleName.FRONT


#: both axles, front first (the order of every per-axle listing)
AXLES = tuple(AxleName)
