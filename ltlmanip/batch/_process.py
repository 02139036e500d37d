"""One run in its own OS process, watched and, past its deadline, killed from outside.

:class:`WorkerProcess` is non-blocking (``poll``), so one thread can drive
many; :func:`execute` is the blocking form a cluster worker calls. Wall time
is measured by the parent; peak memory is the child's ``ru_maxrss`` as
reported by ``wait4``. Each run has a private folder (:class:`RunFolder`);
given shipped inputs, the run's files are written there and the run works
in that folder, reading nothing else of the machine's files.
"""

from __future__ import annotations

import contextlib
import dataclasses
import json
import os
import signal
import socket
import subprocess
import sys
import time
from collections.abc import Mapping
from pathlib import Path

from ltlmanip.batch._inputs import RunInputs, lay_out
from ltlmanip.batch._manifest import RunSpec
from ltlmanip.batch._run import PLAN_FIELD, base_row
from ltlmanip.batch._scratch import RunFolder

_PACKAGE_ROOT = str(Path(__file__).resolve().parents[2])
_STDERR_TAIL = 2000


class WorkerProcess:
    """A started run; call :meth:`poll` until it returns the finished row."""

    def __init__(
        self,
        spec: RunSpec,
        *,
        inputs: RunInputs | None = None,
        blobs: Mapping[str, bytes] | None = None,
    ):
        """Start the run; with ``inputs``, its files come from ``blobs`` (SHA-256 -> bytes)."""
        self.spec = spec
        self._folder = RunFolder(spec.run_id)
        self._dir = str(self._folder.path)
        self._row_file = os.path.join(self._dir, "row.json")
        cwd = None
        self._rename: dict[str, str] = {}
        if inputs is not None:
            cwd = self._folder.path / "inputs"
            try:
                scene, ltl = lay_out(inputs, blobs or {}, cwd)
            except BaseException:
                self._folder.remove()
                raise
            spec = dataclasses.replace(spec, scene_path=str(scene), spec_path=str(ltl))
            root = inputs.root.rstrip("/")  # "" when the files' common folder is "/"
            self._rename = {str(cwd.resolve()): root, str(cwd): root}
        spec_file = os.path.join(self._dir, "spec.json")
        with open(spec_file, "w") as fh:
            json.dump(spec.to_dict(), fh)
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join(p for p in (_PACKAGE_ROOT, env.get("PYTHONPATH")) if p)
        self._stderr = open(os.path.join(self._dir, "stderr.txt"), "w+b")  # noqa: SIM115
        self.started = time.monotonic()
        self._proc = subprocess.Popen(
            [
                sys.executable,
                "-m",
                "ltlmanip.batch._child",
                spec_file,
                self._row_file,
                str(os.getpid()),
            ],
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
            stderr=self._stderr,
            env=env,
            cwd=cwd,
            start_new_session=True,
        )
        self._killed = False

    @property
    def pid(self) -> int:
        return self._proc.pid

    def poll(self) -> dict | None:
        """The row if the process has ended (killing it past its deadline), else None."""
        deadline = self.spec.deadline
        if not self._killed and deadline is not None and self.elapsed() > deadline:
            self.kill()
        pid, status, usage = os.wait4(self.pid, 0 if self._killed else os.WNOHANG)
        if pid == 0:
            return None
        self._proc.returncode = os.waitstatus_to_exitcode(status)
        return self._finish(status, usage)

    def elapsed(self) -> float:
        return time.monotonic() - self.started

    def kill(self) -> None:
        """Kill the run and everything it started (its own session)."""
        self._killed = True
        with contextlib.suppress(ProcessLookupError):
            os.killpg(self.pid, signal.SIGKILL)

    def abandon(self) -> None:
        """Kill and reap without producing a row (the batch is being interrupted)."""
        self.kill()
        try:
            os.waitpid(self.pid, 0)
            self._proc.returncode = -signal.SIGKILL
        except ChildProcessError:
            pass
        self._cleanup()

    def _finish(self, status: int, usage) -> dict:
        wall = self.elapsed()
        row = None
        if not self._killed and os.path.exists(self._row_file):
            with open(self._row_file) as fh:
                row = json.load(fh)
        if row is None:
            row = base_row(self.spec)
            if self._killed:
                row.update(
                    status="timeout",
                    error=f"killed after {wall:.2f} s (limit {self.spec.deadline:g} s "
                    f"= time_limit + kill_grace)",
                )
            else:
                row.update(status="crash", error=self._crash_message(status))
        for field in ("error", PLAN_FIELD):  # name the client's files, not this scratch copy
            if isinstance(row.get(field), str):
                for scratch, root in self._rename.items():
                    row[field] = row[field].replace(scratch, root)
        row["wall_time"] = wall
        row["peak_rss_mb"] = usage.ru_maxrss / 1024.0  # Linux reports KiB
        row["host"] = socket.gethostname()
        row["attempts"] = 1
        row["worker_losses"] = []
        self._cleanup()
        return row

    def _crash_message(self, status: int) -> str:
        if os.WIFSIGNALED(status):
            what = f"worker killed by signal {signal.Signals(os.WTERMSIG(status)).name}"
        else:
            what = f"worker exited with code {os.WEXITSTATUS(status)} and no result"
        self._stderr.seek(0)
        tail = self._stderr.read().decode(errors="replace")[-_STDERR_TAIL:].strip()
        return f"{what}: {tail}" if tail else what

    def _cleanup(self) -> None:
        self._stderr.close()
        self._folder.remove()


def execute(
    spec_doc: dict,
    poll_interval: float = 0.05,
    *,
    inputs_doc: dict | None = None,
    blobs: Mapping[str, bytes] | None = None,
) -> dict:
    """Run one spec in a fresh process and wait for its row (used by cluster workers).

    ``inputs_doc`` (:meth:`RunInputs.to_dict`) and ``blobs`` ship the run's
    files with it, for a worker that cannot read the client's disk.
    """
    inputs = RunInputs.from_dict(inputs_doc) if inputs_doc is not None else None
    proc = WorkerProcess(RunSpec.from_dict(spec_doc), inputs=inputs, blobs=blobs)
    try:
        while True:
            row = proc.poll()
            if row is not None:
                return row
            time.sleep(poll_interval)
    except BaseException:
        proc.abandon()
        raise
