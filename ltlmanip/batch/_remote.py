"""What a Dask worker runs: one run from shipped inputs, reporting each attempt as it starts.

These functions run on the cluster's workers (they need only
``pip install 'ltlmanip[cluster]'``); :mod:`~ltlmanip.batch._engine_dask`
submits them.
"""

from __future__ import annotations

import uuid

from ltlmanip.batch._process import execute
from ltlmanip.batch._scratch import sweep_run_folders

ATTEMPT_TOPIC = "ltlmanip-batch-attempt"
"""Dask event topic: one ``{"key", "attempt", "worker"}`` event each time a run starts."""


def file_bytes(data: bytes) -> bytes:
    """A shipped input file as a task of its own: its bytes live in the task, so a lost copy is
    recomputed from the scheduler's graph instead of being lost with its worker."""
    return data


def run_remote(key: str, spec_doc: dict, inputs_doc: dict, blobs: dict[str, bytes]) -> dict:
    """Run one spec on this worker from its shipped files; the row and which attempt made it."""
    attempt = uuid.uuid4().hex
    address = _report_start(key, attempt)
    sweep_run_folders()
    row = execute(spec_doc, inputs_doc=inputs_doc, blobs=blobs)
    return {"row": row, "attempt": attempt, "worker": address}


def _report_start(key: str, attempt: str) -> str | None:
    from distributed import get_worker

    try:
        worker = get_worker()
    except ValueError:  # not on a Dask worker (called directly)
        return None
    worker.log_event(ATTEMPT_TOPIC, {"key": key, "attempt": attempt, "worker": worker.address})
    return worker.address
