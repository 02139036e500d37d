"""The JSON-lines results file: append-and-flush writer, tolerant reader, resume state.

Each finished run is one line, written with a single ``write`` and flushed
and fsynced, so a batch killed at any moment loses at most the line being
written; that torn last line (no newline) is cut off when the file is opened
for resuming, so it never fuses with the next row.
"""

from __future__ import annotations

import fcntl
import json
import os
from pathlib import Path

from ltlmanip.errors import InputError, PlanFileError

VOLATILE_FIELDS = frozenset(
    {
        "wall_time",
        "run_time",
        "plan_time",
        "task_time",
        "motion_time",
        "peak_rss_mb",
        "host",
        "attempts",
        "worker_losses",
    }
)
"""Row fields that differ between two runs of the same inputs (timing, memory, machine, retries)."""
_VOLATILE_ITERATION_FIELDS = frozenset({"task_time", "motion_time"})


def row_content(row: dict) -> dict:
    """A row without its volatile fields: equal for two runs of a deterministic input."""
    out = {k: v for k, v in row.items() if k not in VOLATILE_FIELDS}
    if "iteration_stats" in out:
        out["iteration_stats"] = [
            {k: v for k, v in it.items() if k not in _VOLATILE_ITERATION_FIELDS}
            for it in out["iteration_stats"]
        ]
    return out


def read_rows(path: str | Path, *, strict: bool = True) -> list[dict]:
    """All rows of a results file; a torn last line is skipped, other bad lines raise (strict)."""
    path = Path(path)
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise PlanFileError(f"{path}: no such results file") from None
    rows = []
    lines = text.split("\n")
    for lineno, line in enumerate(lines, 1):
        if not line.strip():
            continue
        try:
            row = json.loads(line)
        except json.JSONDecodeError as err:
            if lineno == len(lines):  # torn last line of a killed batch
                break
            if strict:
                raise PlanFileError(f"{path}:{lineno}: not a JSON row: {err.msg}") from None
            continue
        if not isinstance(row, dict) or "run_id" not in row:
            if strict:
                raise PlanFileError(f"{path}:{lineno}: not a batch result row (no 'run_id')")
            continue
        rows.append(row)
    return rows


class ResultsFile:
    """Append rows to a results file; knows which run ids are already there."""

    def __init__(self, path: str | Path, *, resume: bool = True):
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._fh = open(self.path, "a")  # noqa: SIM115 - closed in close()
        try:
            fcntl.flock(self._fh.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            self._fh.close()
            raise InputError(f"{self.path}: another batch is writing to this file") from None
        if resume:
            _cut_torn_tail(self.path)
            self.done = {row["run_id"] for row in read_rows(self.path)}
        else:
            self._fh.truncate(0)
            self.done = set()

    def append(self, row: dict) -> bool:
        """Write one row (once per run id); returns False if that run is already recorded."""
        if row["run_id"] in self.done:
            return False
        self._fh.write(json.dumps(row, sort_keys=True) + "\n")
        self._fh.flush()
        os.fsync(self._fh.fileno())
        self.done.add(row["run_id"])
        return True

    def close(self) -> None:
        self._fh.close()

    def __enter__(self) -> ResultsFile:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _cut_torn_tail(path: Path) -> None:
    data = path.read_bytes()
    if data and not data.endswith(b"\n"):
        with open(path, "r+b") as fh:
            fh.truncate(data.rfind(b"\n") + 1)
