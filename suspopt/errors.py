"""Error types. The command maps them to exit codes: bad input 2, a failed solve 1.

``str(err)`` is the one line the command prints: ``FILE: KEY: REASON``. Keys are neutral
names of what was given (``travel_mm``, ``axle.front.hardpoints``), never command-line
spellings; the command line maps its own options onto them.
"""

from __future__ import annotations


class SuspoptError(Exception):
    """An expected failure, located by file and key, told in one line."""

    def __init__(self, reason: str, *, file: str | None = None, key: str | None = None):
        self.reason = reason
        self.file = file
        self.key = key
        super().__init__(reason)

    def located(self, *, file: str | None = None, key: str | None = None):
        """A copy (same type) with the file (and key, if not set yet) filled in."""
        new = type(self)(self.reason, file=self.file or file, key=self.key or key)
        new.__dict__.update({k: v for k, v in self.__dict__.items()
                             if k not in ("reason", "file", "key")})
        return new

    def __str__(self) -> str:
        parts = [str(p) for p in (self.file, self.key) if p]
        return one_line(": ".join(parts + [str(self.reason)]))


def one_line(text: str) -> str:
    """``text`` with every non-printable character (a newline, a tab, a terminal escape)
    written as its escape, so that a message echoing a user's text stays one line."""
    if text.isprintable():
        return text
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)


class InputError(SuspoptError, ValueError):
    """Bad user input: the command prints it and exits with code 2, writing nothing."""


class KinematicsError(SuspoptError):
    """The geometry cannot reach a position (or would jump assembly branch).

    Whether that is bad input (a sweep asked for an unreachable travel) or a failed
    design (an optimised geometry that does not verify) is for the caller to say.
    """

    station: float | None = None     # the wheel travel (mm) that failed, when known
