"""The local engine: up to ``jobs`` worker processes at a time, driven from one thread."""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass

from ltlmanip.batch._manifest import RunSpec
from ltlmanip.batch._process import WorkerProcess


@dataclass(frozen=True)
class LocalEngine:
    """Run each spec in its own process on this machine, ``jobs`` at a time."""

    jobs: int = 1
    """Number of worker processes running at once."""
    poll_interval: float = 0.02
    """Seconds between checks of the running processes."""

    name = "local"

    def run(self, specs: Iterable[RunSpec], on_row: Callable[[dict], None]) -> None:
        """Run every spec; ``on_row`` gets each row as its run finishes (in finishing order)."""
        pending = list(specs)
        pending.reverse()
        running: list[WorkerProcess] = []
        try:
            while pending or running:
                while pending and len(running) < self.jobs:
                    running.append(WorkerProcess(pending.pop()))
                still = []
                for proc in running:
                    row = proc.poll()
                    if row is None:
                        still.append(proc)
                    else:
                        on_row(row)
                running = still
                if running:
                    time.sleep(self.poll_interval)
        except BaseException:
            for proc in running:
                proc.abandon()
            raise
