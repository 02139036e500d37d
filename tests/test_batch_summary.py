"""Summaries: grouping by inputs, statistics against hand-computed values, every format."""

from __future__ import annotations

import csv
import io
import json
import statistics

from _batch_fixtures import result_row

from ltlmanip.batch import summarise
from ltlmanip.batch._summary import (
    render_csv,
    render_json,
    render_markdown,
    render_table,
    summary_from_dict,
)


def _row(seed, abstraction, generated, task_time, status="task_only"):
    return result_row(
        f"{abstraction}{seed}",
        seed,
        abstraction=abstraction,
        status=status,
        generated=generated,
        task_time=task_time,
        dfa_size=4,
    )


ROWS = [
    _row(0, "manip", 100, 1.0),
    _row(1, "manip", 100, 2.0),
    _row(2, "manip", 100, 6.0),
    _row(0, "naive", 40, 3.0),
    {**_row(1, "naive", 0, 0.0, status="timeout"), "generated": None, "task_time": None},
]


def test_groups_by_inputs_except_seed_and_computes_statistics():
    groups = summarise(ROWS)
    assert [g.key["abstraction"] for g in groups] == ["manip", "naive"]
    manip, naive = groups
    assert manip.runs == 3 and manip.statuses == {"task_only": 3}
    t = manip.metrics["task_time"]
    assert (t.n, t.mean, t.median, t.min, t.max) == (3, 3.0, 2.0, 1.0, 6.0)
    assert t.stdev == statistics.stdev([1.0, 2.0, 6.0])
    assert manip.metrics["generated"].stdev == 0.0
    assert naive.runs == 2 and naive.statuses == {"task_only": 1, "timeout": 1}
    assert naive.metrics["task_time"].n == 1 and naive.metrics["task_time"].stdev == 0.0
    assert "wall_time" not in naive.metrics


def test_json_round_trips_and_csv_has_one_line_per_group():
    groups = summarise(ROWS)
    doc = json.loads(render_json(groups))
    assert doc["format"] == "ltlmanip-batch-summary" and doc["version"] == 1
    assert summary_from_dict(doc) == groups
    table = list(csv.DictReader(io.StringIO(render_csv(groups))))
    assert len(table) == 2
    assert float(table[0]["task_time_mean"]) == 3.0
    assert table[1]["statuses"] == "task_only=1 timeout=1"
    assert table[1]["wall_time_mean"] == ""


def test_table_and_markdown_show_every_group_and_metric():
    groups = summarise(ROWS)
    text = render_table(groups)
    lines = text.splitlines()
    assert len(lines) == 2 + 2
    assert "|P|" in lines[0] and "T_task (s)" in lines[0]
    assert "3 ±2.6 (med 2)" in lines[2]
    md = render_markdown(groups).splitlines()
    assert md[0].startswith("| sweep |") and md[1].startswith("|---|")
    assert len(md) == 4 and "timeout=1" in md[3]
    assert "\\|P\\|" in md[0]  # escaped, so the header keeps one cell per column
    assert all(line.replace("\\|", "").count("|") == len(md[1]) // 4 + 1 for line in md)
