"""The cluster engine: Dask distributed (``pip install 'ltlmanip[cluster]'``).

The workers need not see the client's files. Before submitting anything the
client reads every file each run opens (:class:`~ltlmanip.batch._inputs.InputReader`)
and submits each distinct file once, as a task holding its bytes (so a copy
lost with its worker is recomputed from the graph). Each run is one task
(:func:`~ltlmanip.batch._remote.run_remote`) that depends on its files: on the
worker it lays them out in a private folder, starts a fresh process for the
run there, kills it past its deadline and returns the row.

A run whose worker dies is rescheduled by the scheduler on another worker,
up to its ``allowed-failures`` times (Dask's default: 3); each attempt reports
its start as a Dask event, so the row records ``attempts`` and the addresses
of the lost workers. When the scheduler gives up on a run, the run was on
each of ``allowed-failures + 1`` workers that died: if it was running on every
one of them it is the run's own fault (it kills its worker, e.g. out of
memory) and it ends as a ``crash`` row saying so; if it was only queued on
some, it is submitted again (up to :data:`MAX_REQUEUES` times). The client
writes rows as runs finish, so resume and the one-row-per-run guarantee are
the local engine's. A lost scheduler ends the batch with
:class:`~ltlmanip.errors.ClusterError`; rows received are kept.
"""

from __future__ import annotations

import contextlib
import logging
import threading
from collections.abc import Callable, Iterable
from concurrent.futures import CancelledError
from dataclasses import dataclass, field

from ltlmanip.batch._inputs import InputReader, RunInputs
from ltlmanip.batch._manifest import RunSpec
from ltlmanip.batch._remote import ATTEMPT_TOPIC, file_bytes, run_remote
from ltlmanip.batch._run import base_row
from ltlmanip.errors import ClusterError, InputError

log = logging.getLogger(__name__)

MAX_REQUEUES = 3
"""Times a run the scheduler gave up on, though it never took its worker down, is resubmitted."""


@dataclass(frozen=True)
class DaskEngine:
    """Submit runs to a Dask scheduler at ``address``, or to a new local cluster if None."""

    address: str | None = None
    """Scheduler address such as ``tcp://10.0.0.5:8786``; None starts a LocalCluster."""
    jobs: int = 1
    """Worker processes of the LocalCluster started when ``address`` is None."""
    connect_timeout: float = 10.0
    """Seconds to wait for the scheduler (at start, and to reconnect) before giving up."""

    name = "dask"

    def run(self, specs: Iterable[RunSpec], on_row: Callable[[dict], None]) -> None:
        distributed = _import_distributed()
        specs = list(specs)
        if not specs:
            return
        reader = InputReader()
        staged = [(spec, reader.inputs(spec)) for spec in specs]  # read all before running any
        with contextlib.ExitStack() as stack:
            address = self.address
            if address is None:
                cluster = distributed.LocalCluster(
                    n_workers=self.jobs,
                    threads_per_worker=1,
                    host="127.0.0.1",
                    dashboard_address=None,
                    processes=True,
                )
                stack.callback(cluster.close)
                address = cluster.scheduler_address
            client = _connect(distributed, address, self.connect_timeout)
            stack.callback(_close, client)
            _Submission(distributed, client, address).run(staged, reader.blobs, on_row)


class _Attempts:
    """Start events of run attempts, by task key (filled from the client's event thread)."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._by_key: dict[str, dict[str, str]] = {}

    def record(self, event) -> None:
        _, msg = event
        with self._lock:
            self._by_key.setdefault(msg["key"], {})[msg["attempt"]] = msg["worker"]

    def lost(self, key: str, final: str | None = None) -> list[str]:
        """Workers of the key's attempts other than ``final``: the ones that died running it."""
        with self._lock:
            return [w for a, w in self._by_key.get(key, {}).items() if a != final]


@dataclass
class _Run:
    """One run's progress on the cluster."""

    spec: RunSpec
    inputs: RunInputs
    key: str
    """Key of its current task."""
    lost: list[str] = field(default_factory=list)
    """Workers that died running it under earlier keys."""
    requeues: int = 0


class _Submission:
    """One batch's tasks on one client: submit, collect rows, release what is done."""

    def __init__(self, distributed, client, address: str):
        self.distributed, self.client, self.address = distributed, client, address
        self.attempts = _Attempts()
        self.files: dict = {}
        self.users: dict[str, int] = {}

    def run(self, staged: list[tuple[RunSpec, RunInputs]], blobs: dict, on_row) -> None:
        client = self.client
        client.subscribe_topic(ATTEMPT_TOPIC, self.attempts.record)
        import dask

        # Input files are embedded in their tasks on purpose (see the module docstring).
        with dask.config.set({"distributed.admin.large-graph-warning-threshold": "64GiB"}):
            self.files = {
                sha: client.submit(file_bytes, data, key=f"ltlmanip-file-{sha[:32]}")
                for sha, data in blobs.items()
            }
        self.users = {sha: 0 for sha in self.files}
        runs = {}
        for spec, inputs in staged:
            run = _Run(spec=spec, inputs=inputs, key=f"ltlmanip-run-{spec.run_id}-{inputs.digest}")
            for _, sha in inputs.files:
                self.users[sha] += 1
            future = self._submit(run)
            runs[future.key] = (future, run)
        done = self.distributed.as_completed([f for f, _ in runs.values()])
        try:
            for future in done:
                _, run = runs.pop(future.key)
                row = self._row(future, run)
                future.release()
                if row is None:  # requeued under a new key
                    again = self._submit(run)
                    runs[again.key] = (again, run)
                    done.add(again)
                    continue
                on_row(row)
                self._release_files(run.inputs)
        except BaseException:
            with contextlib.suppress(Exception):
                client.cancel([f for f, _ in runs.values()])
            raise

    def _submit(self, run: _Run):
        files = {sha: self.files[sha] for _, sha in run.inputs.files}
        args = (run.key, run.spec.to_dict(), run.inputs.to_dict(), files)
        return self.client.submit(run_remote, *args, key=run.key, retries=0)

    def _release_files(self, inputs: RunInputs) -> None:
        for _, sha in inputs.files:
            self.users[sha] -= 1
            if self.users[sha] == 0:
                self.files.pop(sha).release()

    def _row(self, future, run: _Run) -> dict | None:
        try:
            result = future.result()
        except self.distributed.KilledWorker as err:
            return self._killed(run, err)
        except (CancelledError, OSError) as err:
            raise ClusterError(
                f"lost the Dask scheduler at {self.address} mid-batch "
                f"({getattr(err, 'reason', None) or type(err).__name__}); the rows received so "
                "far are kept: rerun the same command against a running scheduler to finish "
                "the rest"
            ) from None
        except Exception as err:  # the task failed on the worker outside the run's own process
            raise ClusterError(
                f"run {run.spec.run_id} failed on its Dask worker, outside the run: "
                f"{type(err).__name__}: {err} (is 'ltlmanip[cluster]' of this version installed "
                "on every worker?); the rows received so far are kept"
            ) from None
        row = result["row"]
        lost = run.lost + self.attempts.lost(run.key, result["attempt"])
        row["attempts"] = len(lost) + 1
        row["worker_losses"] = lost
        return row

    def _killed(self, run: _Run, err) -> dict | None:
        """The scheduler gave up on the run after worker deaths: requeue it, or blame it.

        The scheduler also counts deaths of workers that only had the run queued;
        the run is blamed only if its worker died every time it actually ran.
        """
        started = self.attempts.lost(run.key)
        run.lost += started
        if len(started) < err.allowed_failures + 1 and run.requeues < MAX_REQUEUES:
            run.requeues += 1
            run.key = f"{run.key.split('~')[0]}~{run.requeues}"
            return None
        row = base_row(run.spec)
        row.update(
            status="crash",
            error=f"its Dask worker died each of the {len(started)} times it ran this run (the "
            f"last was {err.last_worker.address}): the run itself kills its worker, e.g. by "
            "running out of memory",
            wall_time=None,
            peak_rss_mb=None,
            host=None,
            attempts=len(run.lost),
            worker_losses=run.lost,
        )
        return row


def _close(client) -> None:
    """Close the client; with its scheduler gone, without Dask's own reconnect tracebacks."""
    if client.status == "running":
        client.close()
        return
    # the loss is reported once, as a ClusterError, not as Dask's reconnect tracebacks
    quiet = [logging.getLogger(n) for n in ("distributed", "distributed.client")]
    levels = [q.level for q in quiet]
    for q in quiet:
        q.setLevel(logging.CRITICAL + 1)
    try:
        client.close()  # returns once Dask's reconnect attempts (connect_timeout) are over
    except Exception:  # closing a client whose scheduler is gone
        log.debug("closing a client without a scheduler", exc_info=True)
    finally:
        for q, level in zip(quiet, levels, strict=True):
            q.setLevel(level)


def _import_distributed():
    try:
        import distributed
    except ImportError:
        raise InputError(
            "--engine dask needs Dask distributed: pip install 'ltlmanip[cluster]'"
        ) from None
    return distributed


def _connect(distributed, address: str, timeout: float):
    try:
        return distributed.Client(address, timeout=f"{timeout}s")
    except (OSError, TimeoutError) as err:
        raise InputError(f"cannot reach the Dask scheduler at {address}: {err}") from None
