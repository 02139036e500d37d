"""The JSONL results file: one line per run id, torn tails repaired, resume state."""

from __future__ import annotations

import json

import pytest

from ltlmanip.batch import ResultsFile, read_rows, row_content
from ltlmanip.errors import InputError, PlanFileError


def _row(i, **extra):
    return {"run_id": f"id{i}", "status": "task_only", "generated": i, **extra}


def test_append_writes_each_run_once_and_resume_knows_them(tmp_path):
    path = tmp_path / "sub" / "r.jsonl"
    with ResultsFile(path) as f:
        assert f.append(_row(1))
        assert f.append(_row(2))
        assert not f.append(_row(1, generated=99))
    with ResultsFile(path) as f:
        assert f.done == {"id1", "id2"}
        assert not f.append(_row(2))
        assert f.append(_row(3))
    assert [r["run_id"] for r in read_rows(path)] == ["id1", "id2", "id3"]
    assert read_rows(path)[0]["generated"] == 1


def test_restart_empties_the_file(tmp_path):
    path = tmp_path / "r.jsonl"
    with ResultsFile(path) as f:
        f.append(_row(1))
    with ResultsFile(path, resume=False) as f:
        assert f.done == set()
    assert read_rows(path) == []


def test_torn_last_line_is_ignored_then_cut_before_appending(tmp_path):
    path = tmp_path / "r.jsonl"
    path.write_text(json.dumps(_row(1)) + "\n" + json.dumps(_row(2))[:17])
    assert [r["run_id"] for r in read_rows(path)] == ["id1"]
    with ResultsFile(path) as f:
        assert f.done == {"id1"}
        f.append(_row(2))
    lines = path.read_text().splitlines()
    assert [json.loads(line)["run_id"] for line in lines] == ["id1", "id2"]


def test_a_bad_line_in_the_middle_is_an_error_with_its_line_number(tmp_path):
    path = tmp_path / "r.jsonl"
    path.write_text(json.dumps(_row(1)) + "\n{oops\n" + json.dumps(_row(2)) + "\n")
    with pytest.raises(PlanFileError, match=r"r\.jsonl:2: not a JSON row"):
        read_rows(path)
    assert len(read_rows(path, strict=False)) == 2
    path.write_text('{"status": "x"}\n')
    with pytest.raises(PlanFileError, match="no 'run_id'"):
        read_rows(path)
    with pytest.raises(PlanFileError, match="no such results file"):
        read_rows(tmp_path / "none.jsonl")


def test_row_content_drops_only_volatile_fields():
    row = _row(1, wall_time=1.0, peak_rss_mb=50.0, host="h", task_time=0.2, dfa_size=4)
    row["iteration_stats"] = [{"iteration": 1, "task_time": 0.1, "generated": 5}]
    content = row_content(row)
    assert content == {
        "run_id": "id1",
        "status": "task_only",
        "generated": 1,
        "dfa_size": 4,
        "iteration_stats": [{"iteration": 1, "generated": 5}],
    }


def test_a_second_writer_on_the_same_file_is_refused(tmp_path):
    path = tmp_path / "r.jsonl"
    with ResultsFile(path) as f:
        f.append(_row(1))
        with pytest.raises(InputError, match="another batch is writing to this file"):
            ResultsFile(path)
    with ResultsFile(path) as f:
        assert f.done == {"id1"}
