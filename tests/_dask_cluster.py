"""A real Dask cluster on 127.0.0.1 for batch tests: `dask scheduler` and `dask worker` processes.

Each worker runs in its own folder (its cwd, ``TMPDIR`` and Dask local
directory), where none of the client's files are. Start-up is awaited on
states the processes report (the scheduler file, the scheduler's worker
list), never on elapsed time; timeouts are only safety nets.
"""

from __future__ import annotations

import contextlib
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import distributed

LIMIT = 120.0
"""Safety net, in seconds, for anything awaited here."""


def wait_for(predicate, what: str, limit: float = LIMIT, poll: float = 0.01):
    """Poll ``predicate`` until it returns something truthy; fail after ``limit`` seconds."""
    end = time.monotonic() + limit
    while time.monotonic() < end:
        value = predicate()
        if value:
            return value
        time.sleep(poll)
    raise AssertionError(f"not within {limit} s: {what}")


def _env(extra: dict | None = None) -> dict:
    env = {k: v for k, v in os.environ.items() if not k.startswith("DASK_")}
    env.update(extra or {})
    return env


class Cluster:
    """Scheduler and workers as separate processes; ``close`` kills whatever is left."""

    def __init__(self, folder: Path, *, allowed_failures: int | None = None):
        self.folder = folder
        folder.mkdir(parents=True, exist_ok=True)
        self.workers: dict[str, subprocess.Popen] = {}
        extra = {}
        if allowed_failures is not None:
            extra["DASK_DISTRIBUTED__SCHEDULER__ALLOWED_FAILURES"] = str(allowed_failures)
        file = folder / "scheduler.json"
        self.scheduler = self._start(
            "scheduler",
            ["scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard"],
            ["--scheduler-file", str(file)],
            folder,
            _env(extra),
        )
        self.address = wait_for(lambda: _address(file, self.scheduler), "scheduler up")
        self.client = distributed.Client(self.address, timeout="60s")

    def _start(self, name, head, tail, cwd: Path, env) -> subprocess.Popen:
        log = open(self.folder / f"{name}.log", "wb")  # noqa: SIM115 - the process owns it
        cmd = [sys.executable, "-m", "dask", *head, *tail]
        return subprocess.Popen(cmd, cwd=cwd, env=env, stdout=log, stderr=log)

    def add_workers(self, *names: str) -> list[Path]:
        """Start workers, each in a folder of its own (also its TMPDIR); returns those folders."""
        homes = []
        for name in names:
            home = self.folder / f"worker-{name}"
            (home / "dask").mkdir(parents=True)
            env = _env({"TMPDIR": str(home), "LTLMANIP_CACHE_DIR": str(home / "cache")})
            args = ["--nthreads", "1", "--no-nanny", "--no-dashboard", "--name", name]
            args += ["--local-directory", str(home / "dask"), "--death-timeout", "60"]
            head = ["worker", self.address]
            self.workers[name] = self._start(f"worker-{name}", head, args, home, env)
            homes.append(home)
        wait_for(lambda: set(names) <= set(self.worker_names()), f"workers {names} registered")
        return homes

    def worker_names(self) -> dict[str, str]:
        """Registered workers: name -> address."""
        info = self.client.scheduler_info(n_workers=-1)["workers"]
        return {w["name"]: addr for addr, w in info.items()}

    def run_keys(self) -> list[str]:
        """Keys of the batch runs the scheduler holds."""
        # a lambda travels by value (this test module is not importable on the scheduler)
        return self.client.run_on_scheduler(
            lambda dask_scheduler: [k for k in map(str, dask_scheduler.tasks) if "-run-" in k]
        )

    def kill(self, proc: subprocess.Popen) -> None:
        with contextlib.suppress(ProcessLookupError):
            proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=LIMIT)

    def close(self) -> None:
        with contextlib.suppress(Exception):
            self.client.close(timeout=5)
        for proc in [*self.workers.values(), self.scheduler]:
            if proc.poll() is None:
                self.kill(proc)


def _address(file: Path, proc: subprocess.Popen) -> str | None:
    assert proc.poll() is None, "the scheduler exited at start-up"
    try:
        return json.loads(file.read_text())["address"]
    except (OSError, ValueError, KeyError):
        return None


def children_in(folder: Path) -> dict[int, Path]:
    """Live run processes whose run folder is under ``folder``: pid -> that run folder."""
    found = {}
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            argv = (entry / "cmdline").read_bytes().decode(errors="replace").split("\0")
            state = (entry / "stat").read_text().split(") ")[-1][:1]
        except OSError:
            continue
        if "ltlmanip.batch._child" in argv and state != "Z":
            spec_file = Path(argv[argv.index("ltlmanip.batch._child") + 1])
            if folder in spec_file.parents:
                found[int(entry.name)] = spec_file.parent
    return found
