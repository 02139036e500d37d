"""``--fail-on``: turn errors, timeouts or regressions against a baseline into a failed batch.

A regression is a group whose mean of a metric exceeds the baseline group's
mean by more than ``ratio`` (current > ratio x baseline). Groups are matched
by their inputs (see :func:`~ltlmanip.batch._summary.group_label`).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

from ltlmanip.batch._results import read_rows
from ltlmanip.batch._summary import (
    SUMMARY_FORMAT,
    SUMMARY_VERSION,
    GroupSummary,
    summarise,
    summary_from_dict,
)
from ltlmanip.errors import PlanFileError

FAIL_ON = ("error", "timeout", "regression")
"""Conditions ``--fail-on`` accepts."""
FAILING_STATUSES = {
    "error": ("error", "crash"),
    "timeout": ("timeout", "partial"),
}
"""Row statuses each condition fails on (a partial plan means the time limit ran out)."""
DEFAULT_RATIO = 1.5
DEFAULT_REGRESSION_METRICS = ("generated", "task_time")


@dataclass(frozen=True)
class Failure:
    """One reason the batch fails."""

    condition: str
    """'error', 'timeout' or 'regression'."""
    message: str


def load_baseline(path: str | Path) -> list[GroupSummary]:
    """A baseline: a summary JSON (``--format json``) or a results ``.jsonl`` file."""
    path = Path(path)
    if path.suffix == ".jsonl":
        return summarise(read_rows(path))
    try:
        doc = json.loads(path.read_text())
    except FileNotFoundError:
        raise PlanFileError(f"{path}: no such baseline file") from None
    except json.JSONDecodeError as err:
        raise PlanFileError(f"{path}:{err.lineno}:{err.colno}: invalid JSON: {err.msg}") from None
    if not isinstance(doc, dict) or doc.get("format") != SUMMARY_FORMAT:
        raise PlanFileError(
            f"{path}: not a batch summary (expected 'format': {SUMMARY_FORMAT!r}; "
            "write one with `ltlmanip batch --summary RESULTS --format json`)"
        )
    if doc.get("version") != SUMMARY_VERSION:
        raise PlanFileError(f"{path}: summary version {doc.get('version')!r} is not supported")
    try:
        return summary_from_dict(doc)
    except (KeyError, TypeError) as err:
        raise PlanFileError(f"{path}: malformed summary: {err!r}") from None


def check(
    rows: list[dict],
    fail_on: tuple[str, ...],
    *,
    baseline: list[GroupSummary] | None = None,
    ratio: float = DEFAULT_RATIO,
    metrics: tuple[str, ...] = DEFAULT_REGRESSION_METRICS,
) -> list[Failure]:
    """Every failure of ``rows`` under the chosen conditions (empty: the batch passes)."""
    failures = []
    for condition in fail_on:
        if condition in FAILING_STATUSES:
            bad = [r for r in rows if r.get("status") in FAILING_STATUSES[condition]]
            for r in bad:
                failures.append(
                    Failure(
                        condition,
                        f"run {r['run_id']} ({r.get('sweep')}, seed {r.get('seed')}): "
                        f"{r['status']}: {r.get('error') or ''}".rstrip(": "),
                    )
                )
        elif condition == "regression":
            failures += regressions(summarise(rows), baseline or [], ratio, metrics)
    return failures


def regressions(
    current: list[GroupSummary],
    baseline: list[GroupSummary],
    ratio: float,
    metrics: tuple[str, ...],
) -> list[Failure]:
    """Groups whose metric mean is worse than ``ratio`` x the baseline's."""
    base = {g.label: g for g in baseline}
    out = []
    for g in current:
        ref = base.get(g.label)
        if ref is None:
            continue
        for m in metrics:
            now, then = g.metrics.get(m), ref.metrics.get(m)
            if now is None or then is None:
                continue
            if now.mean > ratio * then.mean:
                out.append(
                    Failure(
                        "regression",
                        f"{g.key['sweep']} ({g.key['abstraction']}, {g.key['search']}): "
                        f"{m} mean {now.mean:.4g} > {ratio:g} x baseline {then.mean:.4g}",
                    )
                )
    return out
