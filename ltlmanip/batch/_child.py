"""Worker process entry: ``python -m ltlmanip.batch._child SPEC.json ROW.json PARENT_PID``.

Runs :func:`~ltlmanip.batch._run.run_one` and writes the row to ROW.json
atomically. The process asks the kernel to kill it when its parent dies, so a
killed batch leaves no orphaned runs behind.
"""

from __future__ import annotations

import ctypes
import json
import os
import signal
import sys

PR_SET_PDEATHSIG = 1


def _die_with_parent(parent_pid: int) -> None:
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(PR_SET_PDEATHSIG, signal.SIGKILL)
    except (OSError, AttributeError):  # not Linux: the parent still kills us on timeout
        pass
    if os.getppid() != parent_pid:  # the parent died before prctl took effect
        os._exit(1)


def main(argv: list[str]) -> int:
    spec_file, row_file, parent_pid = argv
    _die_with_parent(int(parent_pid))
    from ltlmanip.batch._run import run_one

    with open(spec_file) as fh:
        spec = json.load(fh)
    row = run_one(spec)
    tmp = row_file + ".tmp"
    with open(tmp, "w") as fh:
        json.dump(row, fh)
    os.replace(tmp, row_file)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
