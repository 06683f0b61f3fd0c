"""What every part of an output transaction shares: the temporaries' prefix, the
errors, a target and path helpers (see :mod:`suspopt.atomic`)."""

from __future__ import annotations

import os
import secrets
import signal
import stat
from dataclasses import dataclass
from pathlib import Path

from ..errors import InputError

TEMP_PREFIX = ".suspopt-"


class OutputError(InputError):
    """An output could not be written; none of the run's outputs appeared or changed."""


class Terminated(SystemExit):
    """SIGTERM during a transaction: unwinds like an exception so temporaries go away."""

    def __init__(self):
        super().__init__(128 + signal.SIGTERM)


@dataclass(frozen=True)
class Target:
    given: str      # as the caller wrote it (for messages)
    final: Path     # symlinks resolved: where the bytes end up
    key: str | None


def resolved(path) -> Path:
    return Path(os.path.realpath(os.fspath(path)))


def temp_name() -> str:
    return TEMP_PREFIX + secrets.token_hex(4)


def name_max(folder: Path) -> int:
    try:
        return os.pathconf(folder, "PC_NAME_MAX")
    except (OSError, ValueError, AttributeError):
        return 255


def kind_of(mode: int) -> str:
    for test, name in ((stat.S_ISCHR, "character device"), (stat.S_ISBLK, "block device"),
                       (stat.S_ISFIFO, "FIFO"), (stat.S_ISSOCK, "socket")):
        if test(mode):
            return name
    return "special file"


def why(err: OSError) -> str:
    return err.strerror or str(err)
