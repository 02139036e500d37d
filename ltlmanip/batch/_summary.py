"""Summaries of result rows: mean, median and spread of each metric per group of runs.

A group is every run with the same inputs except the seed. Renderers give a
plain text table, CSV, JSON (``ltlmanip-batch-summary`` version 1, also the
baseline format of ``--fail-on regression``) and markdown.
"""

from __future__ import annotations

import csv
import io
import json
import statistics
from collections import Counter
from dataclasses import dataclass
from pathlib import PurePath

GROUP_FIELDS = ("sweep", "scene", "spec", "abstraction", "search", "planner", "task_only")
METRICS = (
    "dfa_size",
    "generated",
    "iterations",
    "task_time",
    "motion_time",
    "plan_time",
    "wall_time",
    "peak_rss_mb",
)
"""Row fields summarised; rows without a value (e.g. timeouts) are left out of that metric."""
SUMMARY_FORMAT = "ltlmanip-batch-summary"
SUMMARY_VERSION = 1


@dataclass(frozen=True)
class Stat:
    """Statistics of one metric over the runs of a group."""

    n: int
    mean: float
    median: float
    stdev: float
    """Sample standard deviation (0 for a single run)."""
    min: float
    max: float


@dataclass(frozen=True)
class GroupSummary:
    """One group of runs (same inputs, different seeds)."""

    key: dict
    """The ``GROUP_FIELDS`` values shared by the group."""
    runs: int
    statuses: dict
    """Status -> number of runs."""
    metrics: dict
    """Metric name -> :class:`Stat` (only metrics some run of the group has)."""

    @property
    def label(self) -> str:
        return group_label(self.key)


def group_label(key: dict) -> str:
    """Stable text id of a group, used to match groups against a baseline."""
    return "|".join(f"{k}={key.get(k)}" for k in GROUP_FIELDS)


def summarise(rows: list[dict]) -> list[GroupSummary]:
    """Group rows (first-seen order) and compute each metric's statistics."""
    groups: dict[str, list[dict]] = {}
    keys: dict[str, dict] = {}
    for row in rows:
        key = {k: row.get(k) for k in GROUP_FIELDS}
        label = group_label(key)
        groups.setdefault(label, []).append(row)
        keys[label] = key
    return [_group(keys[label], members) for label, members in groups.items()]


def _group(key: dict, rows: list[dict]) -> GroupSummary:
    metrics = {}
    for m in METRICS:
        values = [float(r[m]) for r in rows if isinstance(r.get(m), int | float)]
        if values:
            metrics[m] = Stat(
                n=len(values),
                mean=statistics.fmean(values),
                median=statistics.median(values),
                stdev=statistics.stdev(values) if len(values) > 1 else 0.0,
                min=min(values),
                max=max(values),
            )
    statuses = dict(sorted(Counter(r.get("status", "?") for r in rows).items()))
    return GroupSummary(key=key, runs=len(rows), statuses=statuses, metrics=metrics)


def summary_to_dict(groups: list[GroupSummary]) -> dict:
    return {
        "format": SUMMARY_FORMAT,
        "version": SUMMARY_VERSION,
        "groups": [
            {
                "key": g.key,
                "runs": g.runs,
                "statuses": g.statuses,
                "metrics": {m: vars(s) for m, s in g.metrics.items()},
            }
            for g in groups
        ],
    }


def summary_from_dict(doc: dict) -> list[GroupSummary]:
    return [
        GroupSummary(
            key=g["key"],
            runs=g["runs"],
            statuses=g["statuses"],
            metrics={m: Stat(**s) for m, s in g["metrics"].items()},
        )
        for g in doc["groups"]
    ]


def render_json(groups: list[GroupSummary]) -> str:
    return json.dumps(summary_to_dict(groups), indent=1)


def render_csv(groups: list[GroupSummary]) -> str:
    stats = ("n", "mean", "median", "stdev", "min", "max")
    header = [*GROUP_FIELDS, "runs", "statuses"]
    header += [f"{m}_{s}" for m in METRICS for s in stats]
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(header)
    for g in groups:
        line = [g.key.get(k) for k in GROUP_FIELDS]
        line += [g.runs, " ".join(f"{k}={v}" for k, v in g.statuses.items())]
        for m in METRICS:
            s = g.metrics.get(m)
            line += [getattr(s, f) if s else "" for f in stats]
        writer.writerow(line)
    return buf.getvalue()


_COLUMNS = (
    ("sweep", None),
    ("scene", None),
    ("spec", None),
    ("abstraction", None),
    ("search", None),
    ("runs", None),
    ("status", None),
    ("|Aφ|", "dfa_size"),
    ("|P|", "generated"),
    ("iters", "iterations"),
    ("T_task (s)", "task_time"),
    ("T_motion (s)", "motion_time"),
    ("wall (s)", "wall_time"),
    ("peak MB", "peak_rss_mb"),
)


def _cells(g: GroupSummary) -> list[str]:
    out = [str(g.key["sweep"]), _stem(g.key["scene"]), _stem(g.key["spec"])]
    out += [str(g.key["abstraction"]), str(g.key["search"]), str(g.runs)]
    out.append(" ".join(f"{k}={v}" for k, v in g.statuses.items()))
    for _, metric in _COLUMNS[7:]:
        s = g.metrics.get(metric)
        out.append("-" if s is None else _fmt_stat(metric, s))
    return out


def _stem(path) -> str:
    return PurePath(str(path)).stem


def _fmt_stat(metric: str, s: Stat) -> str:
    if metric in ("dfa_size", "generated", "iterations"):
        text = f"{s.mean:,.0f}" if s.mean == round(s.mean) else f"{s.mean:,.1f}"
        return text if s.stdev == 0 else f"{text} ±{s.stdev:,.1f}"
    return f"{s.mean:.3g} ±{s.stdev:.2g} (med {s.median:.3g})"


def render_table(groups: list[GroupSummary]) -> str:
    heads = [c for c, _ in _COLUMNS]
    rows = [_cells(g) for g in groups]
    widths = [max(len(x) for x in col) for col in zip(heads, *rows, strict=False)]
    lines = ["  ".join(h.ljust(w) for h, w in zip(heads, widths, strict=True))]
    lines.append("  ".join("-" * w for w in widths))
    lines += ["  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)) for r in rows]
    return "\n".join(lines) + "\n"


def render_markdown(groups: list[GroupSummary]) -> str:
    heads = [_md(c) for c, _ in _COLUMNS]
    lines = ["| " + " | ".join(heads) + " |", "|" + "---|" * len(heads)]
    lines += ["| " + " | ".join(_md(c) for c in _cells(g)) + " |" for g in groups]
    return "\n".join(lines) + "\n"


def _md(cell: str) -> str:
    return cell.replace("|", "\\|")


RENDERERS = {
    "table": render_table,
    "csv": render_csv,
    "json": render_json,
    "markdown": render_markdown,
}
"""Summary format name -> renderer (feeds the CLI's ``--format`` choice)."""
