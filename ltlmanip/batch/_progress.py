"""Progress of a batch: counts, elapsed and estimated remaining time.

A live ``rich`` bar on a terminal, one plain line per finished run otherwise
(CI logs), nothing with ``enabled=False``. Output goes to stderr.
"""

from __future__ import annotations

import sys
import time
from collections import Counter
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from rich.progress import Progress as RichProgress
    from rich.progress import TaskID


def _clock(seconds: float | None) -> str:
    if seconds is None:
        return "--:--"
    seconds = round(seconds)
    h, rest = divmod(seconds, 3600)
    m, s = divmod(rest, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m:02d}:{s:02d}"


class Progress:
    """Report finished runs; use as a context manager around the batch."""

    _task: TaskID
    """The rich bar's task; set in ``__enter__`` together with ``_rich``."""

    def __init__(self, total: int, *, skipped: int = 0, enabled: bool = True, stream=None):
        self.total = total
        self.skipped = skipped
        self.done = 0
        self.statuses: Counter[str] = Counter()
        self.enabled = enabled
        self.stream = stream or sys.stderr
        self.started = time.monotonic()
        self._rich: RichProgress | None = None

    def eta(self) -> float | None:
        """Seconds left, from the mean time per finished run so far."""
        if not self.done:
            return None
        return self.elapsed() / self.done * (self.total - self.done)

    def elapsed(self) -> float:
        return time.monotonic() - self.started

    def counts(self) -> str:
        return " ".join(f"{k}={v}" for k, v in sorted(self.statuses.items()))

    def line(self, row: dict | None = None) -> str:
        head = f"[{self.done}/{self.total}]"
        if row is not None:
            head += f" {row['run_id']} {row['sweep']} seed={row['seed']} {row['status']}"
            head += f" {row.get('wall_time', 0.0):.2f}s"
        clocks = f"elapsed {_clock(self.elapsed())} eta {_clock(self.eta())}"
        return f"{head} | {self.counts()} | {clocks}"

    def __enter__(self) -> Progress:
        if self.enabled and getattr(self.stream, "isatty", lambda: False)():
            from rich.console import Console
            from rich.progress import (
                BarColumn,
                MofNCompleteColumn,
                TextColumn,
                TimeElapsedColumn,
                TimeRemainingColumn,
            )
            from rich.progress import Progress as RichProgress

            self._rich = RichProgress(
                TextColumn("batch"),
                BarColumn(),
                MofNCompleteColumn(),
                TextColumn("{task.fields[counts]}"),
                TimeElapsedColumn(),
                TextColumn("eta"),
                TimeRemainingColumn(),
                console=Console(file=self.stream),
            )
            self._rich.start()
            self._task = self._rich.add_task("batch", total=self.total, counts="")
        elif self.enabled and self.skipped:
            print(f"resuming: {self.skipped} runs already done", file=self.stream, flush=True)
        return self

    def update(self, row: dict) -> None:
        self.done += 1
        self.statuses[row["status"]] += 1
        if not self.enabled:
            return
        if self._rich is not None:
            self._rich.update(self._task, completed=self.done, counts=self.counts())
        else:
            print(self.line(row), file=self.stream, flush=True)

    def __exit__(self, *exc) -> None:
        if self._rich is not None:
            self._rich.stop()
