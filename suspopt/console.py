"""The terminal side of every command: printing never fails after the work is done.

- Streams: a terminal or pipe whose encoding cannot show a character (``LANG=C``,
  ``PYTHONIOENCODING=ascii``) gets a replacement character instead of an exception.
- Text from files (a suspension name) is shown literally: :func:`literal` escapes rich
  markup, so ``[/]`` or ``[bold]`` in a name is printed as written.
- A reader that stops early (``| head``) ends the command quietly:
  :func:`silence_stdout` points stdout at the null device so the interpreter's final
  flush does not report the broken pipe once more.
"""

from __future__ import annotations

import io
import os
import sys


def setup_streams() -> None:
    """Unencodable characters become ``?`` on stdout (a backslash escape on stderr)."""
    for stream, errors in ((sys.stdout, "replace"), (sys.stderr, "backslashreplace")):
        if isinstance(stream, io.TextIOWrapper):
            try:
                stream.reconfigure(errors=errors)
            except (ValueError, io.UnsupportedOperation):   # closed or detached
                pass


def console():
    """A rich console on stdout, at least 120 columns wide (tables stay readable in logs).

    A broken pipe is raised to the command (rich would exit with code 1 itself, which
    means "a target failed" here)."""
    from rich.console import Console

    class _Console(Console):
        def on_broken_pipe(self) -> None:
            raise BrokenPipeError

    return _Console(width=max(Console().width, 120))


def literal(text) -> str:
    """``text`` for rich, with markup characters escaped."""
    from rich.markup import escape

    return escape(str(text))


def silence_stdout() -> None:
    """After a broken pipe: further writes (and the exit flush) go nowhere."""
    try:
        fd = sys.stdout.fileno()
    except (AttributeError, ValueError, OSError):
        return
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, fd)
    finally:
        os.close(devnull)
