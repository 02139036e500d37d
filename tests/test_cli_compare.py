"""``ltlmanip compare SCENE SPEC --task-only``: both abstractions, three formats."""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

import pytest
from click.testing import CliRunner

from ltlmanip.cli.main import cli

ROOT = Path(__file__).resolve().parent.parent
ARGS = [str(ROOT / "scenes" / "serving.toml"), str(ROOT / "specs" / "serving_phi4.ltl")]


def test_table_has_both_rows_with_the_same_action_counts():
    result = CliRunner().invoke(cli, ["compare", *ARGS, "--task-only", "--runs", "5"])
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    rows = [
        ln.split() for ln in lines if ln.startswith(("manip ", "naive ")) and "guide:" not in ln
    ]
    assert [r[0] for r in rows] == ["manip", "naive"]
    assert rows[0][-3:] == rows[1][-3:]  # grasps, places, moves
    assert rows[0][1] == "9,420"  # |P| is deterministic
    assert any(ln.startswith("manip guide: move to T4, grasp can at T4") for ln in lines)


def test_json_and_csv():
    runner = CliRunner()
    out = runner.invoke(cli, ["compare", *ARGS, "--task-only", "--runs", "2", "--format", "json"])
    rows = json.loads(out.output)
    assert {r["abstraction"] for r in rows} == {"manip", "naive"}
    manip, naive = rows
    assert manip["generated"] > naive["generated"] > 0
    assert manip["cost"] == 2 * naive["cost"] - 1  # every manip move goes through I
    assert naive["speedup_pct"] == 0.0 and manip["time_std_s"] >= 0
    out = runner.invoke(cli, ["compare", *ARGS, "--task-only", "--runs", "1", "--format", "csv"])
    table = list(csv.DictReader(io.StringIO(out.output)))
    assert [r["abstraction"] for r in table] == ["manip", "naive"]
    assert table[0]["actions"].startswith("move to T4; grasp can at T4")


@pytest.mark.slow
def test_full_compare_plans_with_both_abstractions():
    result = CliRunner().invoke(cli, ["compare", *ARGS, "--runs", "1", "--format", "json"])
    assert result.exit_code == 0, result.output
    rows = json.loads(result.output)
    assert [r["abstraction"] for r in rows] == ["manip", "naive"]
    assert all(r["motion_time_s"] > 0 and r["actions"] == rows[0]["actions"] for r in rows)
