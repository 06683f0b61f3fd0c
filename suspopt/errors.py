"""The one exception type for bad input: the command turns it into one line and exit code 2."""


class InputError(ValueError):
    """Bad user input, located by file and key.

    ``str(err)`` is the one line the command prints: ``FILE: KEY: REASON``.
    """

    def __init__(self, reason: str, *, file: str | None = None, key: str | None = None):
        self.reason = reason
        self.file = file
        self.key = key
        super().__init__(reason)

    def located(self, *, file: str | None = None, key: str | None = None) -> "InputError":
        """Return a copy with the file (and key, if not set yet) filled in."""
        return InputError(self.reason, file=self.file or file, key=self.key or key)

    def __str__(self) -> str:
        parts = [p for p in (self.file, self.key) if p]
        return ": ".join(parts + [self.reason])


class KinematicsError(InputError):
    """The geometry cannot reach a requested position (or would jump assembly branch)."""

    station: float | None = None     # the wheel travel (mm) that failed, when known
