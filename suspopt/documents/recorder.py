"""Recording a study's cases, as OpenMDAO's case recorders do: one interface for the
run's result folder (:class:`suspopt.study.runner.ResultFolder`: one case, the solved
and verified design, written as results.json, report_data.json, the hardpoint files
and the reports together) and the sweep's store (:class:`suspopt.study.sweep.store.
Store`: a case per batch of points, one SQLite transaction each). A recorder is made
with what it records (the folder checked, the store's plan written) before any case
is computed, so bad output is refused before the work."""

from __future__ import annotations

from typing import Protocol, runtime_checkable


@runtime_checkable
class Recorder(Protocol):
    def record(self, case) -> None:
        """Keep one case: all of it, or nothing of it (a kill, a full disk)."""

    def close(self) -> None:
        """Release what the recorder holds; the cases recorded stay."""
