"""``ltlmanip export`` and ``ltlmanip plot`` as a user runs them: files, refusals, exit codes."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from _timed import timed_plan
from click.testing import CliRunner

from ltlmanip.cli.main import cli
from ltlmanip.errors import EXIT_BAD_INPUT, EXIT_OK
from ltlmanip.plan import plan_to_dict, write_plan


@pytest.fixture
def plan_file(tmp_path):
    path = tmp_path / "plan.json"
    write_plan(timed_plan(), path)
    return path


@pytest.mark.parametrize("whole", [False, True])
def test_export_writes_joint_trajectories_and_refuses_to_overwrite(tmp_path, plan_file, whole):
    out = tmp_path / "out.json"
    args = ["export", str(plan_file), "--format", "joint-trajectory", "-o", str(out)]
    args += ["--whole"] if whole else []
    result = CliRunner().invoke(cli, args)
    assert result.exit_code == EXIT_OK, result.output
    doc = json.loads(out.read_text())
    assert (doc["joint_names"] if whole else doc[1]["joint_names"])[0] == "panda_joint1"
    before = out.read_bytes()
    again = CliRunner().invoke(cli, args)
    assert again.exit_code == EXIT_BAD_INPUT and "--force" in again.output
    assert out.read_bytes() == before
    assert CliRunner().invoke(cli, [*args, "--force"]).exit_code == EXIT_OK


def test_export_csv_to_standard_output(plan_file):
    result = CliRunner().invoke(cli, ["export", str(plan_file), "--format", "csv", "-o", "-"])
    assert result.exit_code == EXIT_OK
    assert result.output.startswith("action,kind,time_from_start,position_panda_joint1")


def test_export_errors_are_clear(tmp_path, plan_file):
    runner = CliRunner()
    missing = runner.invoke(cli, ["export", str(tmp_path / "nope.json"), "-o", "x.json"])
    assert missing.exit_code == EXIT_BAD_INPUT and "no such plan file" in missing.output
    fmt = runner.invoke(cli, ["export", str(plan_file), "--format", "yaml", "-o", "x"])
    assert fmt.exit_code == 2 and "joint-trajectory" in fmt.output
    doc = plan_to_dict(timed_plan())
    doc["actions"][0]["trajectory"] = None
    task_only = tmp_path / "task.json"
    task_only.write_text(json.dumps(doc))
    result = runner.invoke(cli, ["export", str(task_only), "-o", str(tmp_path / "t.json")])
    assert (
        result.exit_code == EXIT_BAD_INPUT and "action 1 (move) has no trajectory" in result.output
    )
    assert "Traceback" not in result.output and not (tmp_path / "t.json").exists()


def test_plot_writes_a_png_and_refuses_to_overwrite(tmp_path, plan_file):
    out = tmp_path / "joints.png"
    result = CliRunner().invoke(cli, ["plot", str(plan_file), "-o", str(out)])
    assert result.exit_code == EXIT_OK, result.output
    assert out.read_bytes()[:4] == b"\x89PNG"
    again = CliRunner().invoke(cli, ["plot", str(plan_file), "-o", str(out)])
    assert again.exit_code == EXIT_BAD_INPUT and "--force" in again.output
    bad = CliRunner().invoke(cli, ["plot", str(plan_file), "-o", str(tmp_path / "j.gif")])
    assert bad.exit_code == EXIT_BAD_INPUT and ".png" in bad.output


def test_plot_without_matplotlib_names_the_extra(tmp_path, plan_file):
    code = (
        "import sys; sys.modules['matplotlib'] = None\n"
        "from ltlmanip.cli.main import main\n"
        f"sys.argv = ['ltlmanip', 'plot', {str(plan_file)!r}, '-o', {str(tmp_path / 'j.png')!r}]\n"
        "main()\n"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert proc.returncode == EXIT_BAD_INPUT, proc.stderr
    assert "pip install 'ltlmanip[plot]'" in proc.stderr and "Traceback" not in proc.stderr


def test_a_two_robot_plan_exports_per_robot_and_combined(tmp_path):
    from _two_arms import pick_and_place_plan, two_arm_scene

    path = tmp_path / "arms.json"
    write_plan(pick_and_place_plan(two_arm_scene()), path)
    runner = CliRunner()
    per_robot = runner.invoke(cli, ["export", str(path), "--per", "robot", "-o", "-"])
    assert per_robot.exit_code == EXIT_OK, per_robot.output
    doc = json.loads(per_robot.stdout)
    assert list(doc) == ["left", "right"] and doc["left"]["joint_names"][0] == "panda_joint1"
    whole = tmp_path / "whole.json"
    result = runner.invoke(cli, ["export", str(path), "--whole", "-o", str(whole)])
    assert result.exit_code == EXIT_OK and "whole plan" in result.output
    assert json.loads(whole.read_text())["joint_names"][7] == "right/panda_joint1"
    clash = runner.invoke(cli, ["export", str(path), "--whole", "--per", "robot", "-o", "-"])
    assert clash.exit_code == EXIT_BAD_INPUT and "--whole is --per plan" in clash.output
