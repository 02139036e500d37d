"""Worker process entry: ``python -m ltlmanip.batch._child SPEC.json ROW.json PARENT_PID``.

Runs :func:`~ltlmanip.batch._run.run_one` and writes the row to ROW.json
atomically. The process asks the kernel to kill it when its parent dies, so a
killed batch leaves no orphaned runs behind.

For tests only: with ``LTLMANIP_TEST_HOLD=DIR`` in the environment, each worker
writes ``DIR/<run_id>.started`` (JSON: its pid and row file) before its run and,
if ``DIR/<run_id>.hold`` exists, waits until that file is removed (or the
worker is killed). Tests interrupt a batch at a state it reported, not after a
guessed time (docs/batch.md, "Testing hooks").
"""

from __future__ import annotations

import ctypes
import json
import os
import signal
import sys
import time
from pathlib import Path

PR_SET_PDEATHSIG = 1


def _die_with_parent(parent_pid: int) -> None:
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(PR_SET_PDEATHSIG, signal.SIGKILL)
    except (OSError, AttributeError):  # not Linux: the parent still kills us on timeout
        pass
    if os.getppid() != parent_pid:  # the parent died before prctl took effect
        os._exit(1)


def _hold_for_tests(run_id: str, row_file: str) -> None:
    folder = os.environ.get("LTLMANIP_TEST_HOLD")
    if not folder:
        return
    started = Path(folder) / f"{run_id}.started"
    tmp = started.with_suffix(".tmp")
    tmp.write_text(json.dumps({"pid": os.getpid(), "row_file": row_file}))
    os.replace(tmp, started)
    hold = Path(folder) / f"{run_id}.hold"
    while hold.exists():
        time.sleep(0.01)


def main(argv: list[str]) -> int:
    spec_file, row_file, parent_pid = argv
    _die_with_parent(int(parent_pid))
    from ltlmanip.batch._run import run_one

    with open(spec_file) as fh:
        spec = json.load(fh)
    _hold_for_tests(spec["run_id"], row_file)
    row = run_one(spec)
    tmp = row_file + ".tmp"
    with open(tmp, "w") as fh:
        json.dump(row, fh)
    os.replace(tmp, row_file)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
