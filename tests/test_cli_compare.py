"""``ltlmanip compare SCENE SPEC --task-only``: both abstractions, three formats."""

from __future__ import annotations

import csv
import io
import json
import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

from ltlmanip.batch import run_id
from ltlmanip.cli._compare import _run_spec, full_rows
from ltlmanip.cli.main import cli

ROOT = Path(__file__).resolve().parent.parent
ARGS = [str(ROOT / "scenes" / "serving.toml"), str(ROOT / "specs" / "serving_phi4.ltl")]


def test_compare_runs_have_the_run_id_a_manifest_gives_the_same_inputs():
    scene, spec = ARGS
    run = _run_spec(scene, spec, "naive", "astar", 3)
    inputs = {"scene": scene, "spec": spec, "abstraction": "naive", "search": "astar"}
    inputs |= {"planner": None, "seed": 3, "task_only": False}
    inputs |= {"time_limit": None, "query_time": None}
    assert run.run_id == run_id(inputs)
    assert (run.sweep, run.kill_grace, run.write_plan) == ("compare", 0.0, False)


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
def test_full_compare_runs_each_seed_in_its_own_process_without_warnings(tmp_path):
    spec = tmp_path / "trash.ltl"
    spec.write_text("F can@trash\n")
    cmd = ["compare", ARGS[0], str(spec), "--runs", "2", "--format", "json"]
    proc = subprocess.run(
        [sys.executable, "-m", "ltlmanip", *cmd],
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr == ""  # no "OMPL already seeded ... ignoring seed" or any other warning
    rows = json.loads(proc.stdout)
    assert [r["abstraction"] for r in rows] == ["manip", "naive"]
    assert all(r["motion_time_s"] > 0 and r["actions"] == rows[0]["actions"] for r in rows)
    assert [[s["seed"] for s in r["per_seed"]] for r in rows] == [[0, 1], [0, 1]]


CLUTTER = """
[[obstacles]]
name = "post1"
geometry = { type = "box", size = [0.04, 0.04, 0.45] }
pose = { xyz = [0.52, -0.15, 0.225] }

[[obstacles]]
name = "post2"
geometry = { type = "box", size = [0.04, 0.04, 0.45] }
pose = { xyz = [0.52, 0.15, 0.225] }

[[obstacles]]
name = "beam"
geometry = { type = "box", size = [0.04, 0.34, 0.04] }
pose = { xyz = [0.52, 0.0, 0.47] }
"""


@pytest.mark.slow
def test_the_seed_decides_the_motions(tmp_path):
    """Two seeds give different paths; the same seed, in another process, the same path.

    The serving table with a gate of posts in front of the robot: the motions need OMPL
    (no straight joint-space edge is free), with a query budget that never runs out, so a
    run depends on its seed only, not on the machine's load.
    """
    robots = ROOT / "scenes" / "robots"
    text = (ROOT / "scenes" / "serving.toml").read_text()
    text = text.replace('"robots/', f'"{robots}/').replace("query_time = 2.0", "query_time = 120.0")
    scene = tmp_path / "gate.toml"
    scene.write_text(text + CLUTTER)
    (tmp_path / "t.ltl").write_text("F can@trash\n")
    args = (str(scene), str(tmp_path / "t.ltl"))
    (two,) = full_rows(*args, runs=2, abstractions=("manip",))
    (one,) = full_rows(*args, runs=1, abstractions=("manip",))
    seed0, seed1 = two["per_seed"]
    assert seed0["path_length"] != seed1["path_length"]
    assert one["per_seed"][0]["path_length"] == seed0["path_length"]
    assert one["per_seed"][0]["generated"] == seed0["generated"]


def test_compare_task_only_and_export_pddl_refuse_a_two_arm_scene_clearly(tmp_path):
    from pathlib import Path

    from click.testing import CliRunner

    from ltlmanip.cli.main import cli
    from ltlmanip.errors import EXIT_BAD_INPUT

    root = Path(__file__).resolve().parent.parent
    scene = str(root / "scenes" / "serving_two_arms.toml")
    spec = str(root / "specs" / "serving_two_arms.ltl")
    runner = CliRunner()
    got = runner.invoke(cli, ["compare", scene, spec, "--task-only"])
    assert got.exit_code == EXIT_BAD_INPUT and "2 robots (left, right)" in got.output
    out = str(tmp_path / "pddl")
    got = runner.invoke(cli, ["export-pddl", scene, spec, "-o", out])
    assert got.exit_code == EXIT_BAD_INPUT and "2 robots (left, right)" in got.output
