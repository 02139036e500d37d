"""Run a manifest: skip what the results file already has, run the rest, append rows."""

from __future__ import annotations

import logging
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

from ltlmanip._output import write_output
from ltlmanip.batch._manifest import Manifest, RunSpec
from ltlmanip.batch._progress import Progress
from ltlmanip.batch._results import ResultsFile, read_rows
from ltlmanip.batch._run import PLAN_FIELD
from ltlmanip.batch._scratch import sweep_run_folders

log = logging.getLogger(__name__)


class Engine(Protocol):
    """Something that runs specs and hands back each row as it finishes."""

    name: str

    def run(self, specs, on_row) -> None: ...


@dataclass(frozen=True)
class BatchOutcome:
    """What one ``run_batch`` call did."""

    output: Path
    ran: int
    """Runs executed by this call."""
    skipped: int
    """Runs skipped because the results file already had them."""
    rows: tuple[dict, ...]
    """Rows of this manifest's runs in the results file after the call (manifest order)."""


def run_batch(
    manifest: Manifest,
    engine: Engine,
    *,
    output: Path | None = None,
    resume: bool = True,
    progress: bool = True,
) -> BatchOutcome:
    """Run the manifest's unfinished runs on ``engine``; rows are appended as they finish.

    Run folders that killed batches left in the temp dir are swept first.
    """
    sweep_run_folders()
    output = Path(output) if output is not None else manifest.output
    with ResultsFile(output, resume=resume) as results:
        todo: list[RunSpec] = [r for r in manifest.runs if r.run_id not in results.done]
        skipped = len(manifest.runs) - len(todo)
        log.info("%s: %d runs, %d already done", manifest.path, len(manifest.runs), skipped)
        with Progress(len(todo), skipped=skipped, enabled=progress) as bar:

            def on_row(row: dict) -> None:
                plan = row.pop(PLAN_FIELD, None)
                if row["run_id"] in results.done:
                    return
                if plan is not None and manifest.plans is not None:  # before its row: a row
                    manifest.plans.mkdir(parents=True, exist_ok=True)  # means its plan is there
                    write_output(manifest.plans / f"{row['run_id']}.json", plan, force=True)
                if results.append(row):
                    bar.update(row)

            engine.run(todo, on_row)
    by_id = {row["run_id"]: row for row in read_rows(output)}
    rows = tuple(by_id[r.run_id] for r in manifest.runs if r.run_id in by_id)
    return BatchOutcome(output=output, ran=len(todo), skipped=skipped, rows=rows)
