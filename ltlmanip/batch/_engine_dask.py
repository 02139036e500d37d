"""The cluster engine: Dask distributed (``pip install 'ltlmanip[cluster]'``).

Each run is one Dask task whose body is :func:`~ltlmanip.batch._process.execute`:
on the worker machine it starts a fresh process for the run, kills it past its
deadline and returns the row. The client (this process) writes rows to the
results file as futures complete, so resume and the no-duplicates guarantee
are the same as with the local engine. Scene and spec paths must be valid on
the workers (a shared file system, or the same checkout at the same path).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass

from ltlmanip.batch._manifest import RunSpec
from ltlmanip.batch._process import execute
from ltlmanip.errors import InputError


@dataclass(frozen=True)
class DaskEngine:
    """Submit runs to a Dask scheduler at ``address``, or to a new local cluster if None."""

    address: str | None = None
    """Scheduler address such as ``tcp://10.0.0.5:8786``; None starts a LocalCluster."""
    jobs: int = 1
    """Worker processes of the LocalCluster started when ``address`` is None."""
    connect_timeout: float = 10.0
    """Seconds to wait for the scheduler before giving up."""

    name = "dask"

    def run(self, specs: Iterable[RunSpec], on_row: Callable[[dict], None]) -> None:
        distributed = _import_distributed()
        specs = list(specs)
        if not specs:
            return
        cluster = None
        if self.address is None:
            cluster = distributed.LocalCluster(
                n_workers=self.jobs,
                threads_per_worker=1,
                host="127.0.0.1",
                dashboard_address=None,
                processes=True,
            )
        try:
            client = _connect(
                distributed, self.address or cluster.scheduler_address, self.connect_timeout
            )
            try:
                futures = [
                    client.submit(
                        execute,
                        spec.to_dict(),
                        key=f"ltlmanip-run-{spec.run_id}",
                        pure=False,
                        retries=0,
                    )
                    for spec in specs
                ]
                try:
                    for future in distributed.as_completed(futures):
                        on_row(future.result())
                except BaseException:
                    client.cancel(futures)
                    raise
            finally:
                client.close()
        finally:
            if cluster is not None:
                cluster.close()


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
