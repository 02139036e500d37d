"""--fail-on conditions and regression detection against a baseline."""

from __future__ import annotations

import json

import pytest
from _batch_fixtures import result_row

from ltlmanip.batch import check, load_baseline, summarise
from ltlmanip.batch._summary import render_json
from ltlmanip.errors import PlanFileError


def _row(i, status="task_only", generated=100, task_time=1.0, abstraction="manip"):
    error = None if status == "task_only" else "boom"
    return result_row(
        f"r{i}",
        i,
        abstraction=abstraction,
        status=status,
        error=error,
        generated=generated,
        task_time=task_time,
    )


def test_error_and_timeout_conditions_pick_their_statuses():
    rows = [_row(0), _row(1, "error"), _row(2, "crash"), _row(3, "timeout"), _row(4, "partial")]
    assert check(rows, ()) == []
    errors = check(rows, ("error",))
    assert [f.message.split(":")[0] for f in errors] == ["run r1 (s, seed 1)", "run r2 (s, seed 2)"]
    timeouts = check(rows, ("timeout",))
    assert {f.message.split(" ")[1] for f in timeouts} == {"r3", "r4"}
    assert check([_row(0), _row(1, "unsatisfiable")], ("error", "timeout")) == []


def test_regression_is_a_mean_worse_than_ratio_times_baseline():
    baseline = summarise([_row(0, generated=100, task_time=1.0), _row(1, task_time=1.0)])
    same = [_row(0, generated=100, task_time=1.4), _row(1, task_time=1.4)]
    assert check(same, ("regression",), baseline=baseline, ratio=1.5) == []
    slower = [_row(0, task_time=2.0), _row(1, task_time=1.2)]
    found = check(slower, ("regression",), baseline=baseline, ratio=1.5)
    assert len(found) == 1 and "task_time mean 1.6 > 1.5 x baseline 1" in found[0].message
    bigger = [_row(0, generated=151), _row(1, generated=151)]
    found = check(bigger, ("regression",), baseline=baseline, ratio=1.5, metrics=("generated",))
    assert len(found) == 1 and found[0].condition == "regression"
    other_group = [_row(0, task_time=50.0, abstraction="naive")]
    assert check(other_group, ("regression",), baseline=baseline) == []


def test_baseline_from_summary_json_or_results_jsonl(tmp_path):
    rows = [_row(0), _row(1, task_time=3.0)]
    summary = tmp_path / "base.json"
    summary.write_text(render_json(summarise(rows)))
    results = tmp_path / "base.jsonl"
    results.write_text("".join(json.dumps(r) + "\n" for r in rows))
    assert load_baseline(summary) == load_baseline(results) == summarise(rows)
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "ltlmanip-plan"}')
    with pytest.raises(PlanFileError, match="not a batch summary"):
        load_baseline(bad)
    with pytest.raises(PlanFileError, match="no such baseline"):
        load_baseline(tmp_path / "none.json")
