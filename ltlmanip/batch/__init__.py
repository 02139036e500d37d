"""Batch runs: TOML manifests of sweeps, isolated worker processes, resumable JSONL results.

``ltlmanip batch`` (``docs/batch.md``) is a thin layer over these functions.
"""

from ltlmanip.batch._batch import BatchOutcome, Engine, run_batch
from ltlmanip.batch._check import (
    DEFAULT_RATIO,
    DEFAULT_REGRESSION_METRICS,
    FAIL_ON,
    Failure,
    check,
    load_baseline,
)
from ltlmanip.batch._engine_dask import DaskEngine
from ltlmanip.batch._engine_local import LocalEngine
from ltlmanip.batch._inputs import InputReader, RunInputs
from ltlmanip.batch._manifest import (
    Manifest,
    RunSpec,
    load_manifest,
    make_run,
    run_id,
)
from ltlmanip.batch._plot import plot_scaling
from ltlmanip.batch._process import WorkerProcess, execute
from ltlmanip.batch._results import ResultsFile, read_rows, row_content
from ltlmanip.batch._run import STATUSES, run_one
from ltlmanip.batch._scratch import RunFolder, sweep_run_folders
from ltlmanip.batch._summary import METRICS, RENDERERS, GroupSummary, Stat, summarise

ENGINES = ("local", "dask")
"""Engine names for ``--engine``."""

__all__ = [
    "DEFAULT_RATIO",
    "DEFAULT_REGRESSION_METRICS",
    "ENGINES",
    "FAIL_ON",
    "METRICS",
    "RENDERERS",
    "STATUSES",
    "BatchOutcome",
    "DaskEngine",
    "Engine",
    "Failure",
    "GroupSummary",
    "InputReader",
    "LocalEngine",
    "Manifest",
    "ResultsFile",
    "RunFolder",
    "RunInputs",
    "RunSpec",
    "Stat",
    "WorkerProcess",
    "check",
    "execute",
    "load_baseline",
    "load_manifest",
    "make_run",
    "plot_scaling",
    "read_rows",
    "row_content",
    "run_batch",
    "run_id",
    "run_one",
    "summarise",
    "sweep_run_folders",
]
