"""``ltlmanip validate --physics`` as a user runs it: tables, exit codes, a missing MuJoCo."""

from __future__ import annotations

import subprocess
import sys

import pytest
from _sim_plans import PROBLEMS, dive_into_table, make_plan, make_task_only_plan
from click.testing import CliRunner

from ltlmanip.cli.main import cli
from ltlmanip.errors import EXIT_BAD_INPUT, EXIT_INVALID_PLAN, EXIT_OK

SCENE, SPEC = (str(p) for p in PROBLEMS["serving"])


@pytest.fixture(scope="module")
def serving(tmp_path_factory):
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("LTLMANIP_CACHE_DIR", str(tmp_path_factory.mktemp("cache")))
        yield make_plan(tmp_path_factory.mktemp("plans"), "serving")


@pytest.mark.slow
def test_the_serving_plan_passes_as_a_subprocess(serving):
    proc = subprocess.run(
        [sys.executable, "-m", "ltlmanip", "validate", SCENE, SPEC, str(serving), "--physics"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == EXIT_OK, proc.stdout + proc.stderr
    out = proc.stdout
    assert "physics replay (MuJoCo" in out and "TCP err mm" in out and "end error mm" in out
    assert "physics: passed" in out and "0 unplanned contacts" in out
    assert "physics replay passed)" in out.splitlines()[-1]
    assert proc.stderr == ""  # no warnings


@pytest.mark.slow
def test_a_plan_through_the_table_exits_5_with_the_contact_in_the_table(serving, tmp_path):
    tampered = tmp_path / "dive.json"
    dive_into_table(serving, tampered)
    result = CliRunner().invoke(cli, ["validate", SCENE, SPEC, str(tampered), "--physics"])
    assert result.exit_code == EXIT_INVALID_PLAN, result.output
    out = result.output
    assert "unplanned contacts:" in out and "physics: failed" in out
    assert any(line.startswith("1 ") and "obstacle table" in line for line in out.splitlines()), out
    assert "physics: action 1: link panda_" in out and "touches obstacle table" in out
    assert "is not a valid plan" in out


def test_without_mujoco_validate_physics_exits_2_naming_the_extra(tmp_path, monkeypatch):
    plan = make_task_only_plan(tmp_path, "serving")
    monkeypatch.setitem(sys.modules, "mujoco", None)  # what an environment without it does
    result = CliRunner().invoke(cli, ["validate", SCENE, SPEC, str(plan), "--physics"])
    assert result.exit_code == EXIT_BAD_INPUT
    assert "needs MuJoCo" in result.output and "pip install 'ltlmanip[sim]'" in result.output
    assert "Traceback" not in result.output


@pytest.mark.slow
def test_validate_without_physics_never_needs_mujoco(serving, monkeypatch):
    monkeypatch.setitem(sys.modules, "mujoco", None)
    result = CliRunner().invoke(cli, ["validate", SCENE, SPEC, str(serving)])
    assert result.exit_code == EXIT_OK, result.output
    assert "physics" not in result.output


def test_a_task_only_plan_has_nothing_to_simulate(tmp_path):
    plan = make_task_only_plan(tmp_path, "serving")
    result = CliRunner().invoke(cli, ["validate", SCENE, SPEC, str(plan), "--physics"])
    assert result.exit_code == EXIT_BAD_INPUT
    assert "task-only plan has no trajectories; --physics needs a motion plan" in result.output


def test_a_two_robot_report_names_each_actions_robot_and_the_arm_arm_contacts():
    from _two_arms import crash_plan, two_arm_scene

    from ltlmanip.cli._physics import render_physics
    from ltlmanip.sim import replay_plan

    scene = two_arm_scene()
    text = render_physics(replay_plan(scene, crash_plan(scene)))
    lines = text.splitlines()
    head = next(line for line in lines if line.startswith("#"))
    assert head.split()[:3] == ["#", "robot", "action"]
    assert any(line.split()[:3] == ["2", "right", "move"] for line in lines)
    assert any("link left/panda_hand" in line and "link right/panda_hand" in line for line in lines)
    assert "physics: failed" in lines[-1] and "between robots)" in lines[-1]
