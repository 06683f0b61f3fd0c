"""The console's live line while a command works: the phase in words, the time it has
taken, and a bar with its count when the phase counts its steps (the report's
figures). Gone when the command prints its result."""

from __future__ import annotations

from contextlib import contextmanager

from ..console import literal


class _Line:
    def __init__(self, progress=None, task=None):
        self._p, self._task = progress, task

    def phase(self, text: str) -> None:
        """A phase that does not count its steps (a pulsing bar)."""
        if self._p is not None:
            self._p.update(self._task, description=literal(text), total=None,
                           completed=0, count="")

    def step(self, what: str, done=None, total=None) -> None:
        """``done`` of ``total`` steps of ``what`` (uncounted when total is None)."""
        if self._p is None:
            return
        if not total:
            self.phase(what)
            return
        self._p.update(self._task, description=literal(what), total=total,
                       completed=done, count=f"{done}/{total}")


@contextmanager
def live(con):
    """A :class:`_Line` on ``con`` (a rich console), or one that shows nothing (None, or
    not a terminal: a log gets the result, not the spinner's blank line)."""
    if con is None or not con.is_terminal:
        yield _Line()
        return
    from rich.progress import (BarColumn, Progress, SpinnerColumn, TextColumn,
                               TimeElapsedColumn)

    with Progress(SpinnerColumn(), TextColumn("{task.description}"),
                  BarColumn(bar_width=24), TextColumn("{task.fields[count]}"),
                  TimeElapsedColumn(), console=con, transient=True) as p:
        yield _Line(p, p.add_task("", total=None, count=""))
