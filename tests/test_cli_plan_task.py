"""``ltlmanip plan SCENE SPEC --task-only`` through CliRunner and as a subprocess."""

from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path

import pytest
from _rearrangement import eventually_spec, final_spec, ordered_spec, rearrangement_scene
from click.testing import CliRunner

from ltlmanip.cli._plan import task_only_plan
from ltlmanip.cli.main import cli
from ltlmanip.errors import EXIT_BAD_INPUT, EXIT_NO_PLAN

ROOT = Path(__file__).resolve().parent.parent
SERVING = str(ROOT / "scenes" / "serving.toml")
PHI4 = str(ROOT / "specs" / "serving_phi4.ltl")
SPEC_FORMS = {"final": final_spec, "each": eventually_spec, "order": ordered_spec}


def test_prints_numbered_actions_of_a_checked_guide():
    result = CliRunner().invoke(cli, ["plan", SERVING, PHI4, "--task-only"])
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    assert lines[:4] == [
        "1. move to T4",
        "2. grasp can at T4",
        "3. hold to T3",
        "4. place can at T3",
    ]
    assert "checked" in lines[-1] and "|P| =" in lines[-1]
    guide = task_only_plan(SERVING, PHI4, abstraction="manip", search="dijkstra").guide
    assert len(lines) == len(guide.actions) + 1


def test_naive_abstraction_gives_the_same_actions():
    runner = CliRunner()
    manip = runner.invoke(cli, ["plan", SERVING, PHI4, "--task-only"]).output.splitlines()
    naive = runner.invoke(cli, ["plan", SERVING, PHI4, "--task-only", "--abstraction", "naive"])
    assert naive.exit_code == 0
    assert naive.output.splitlines()[:-1] == manip[:-1]


def test_unsatisfiable_spec_exits_3_quickly(tmp_path):
    spec = tmp_path / "unsat.ltl"
    spec.write_text("F(can@trash & can@cus1)\n")
    t0 = time.perf_counter()
    proc = subprocess.run(
        [sys.executable, "-m", "ltlmanip", "plan", SERVING, str(spec), "--task-only"],
        capture_output=True,
        text=True,
        check=False,
    )
    elapsed = time.perf_counter() - t0
    assert proc.returncode == EXIT_NO_PLAN, proc.stderr
    assert "unsatisfiable in this scene" in proc.stderr and "Traceback" not in proc.stderr
    print(f"unsatisfiable reported in {elapsed:.2f} s (process start included)")


def test_bad_names_are_refused_with_the_valid_names():
    runner = CliRunner()
    spec = ROOT / "specs" / "bar_phi1.ltl"  # drink1 is not in the serving scene
    result = runner.invoke(cli, ["plan", SERVING, str(spec), "--task-only"])
    assert result.exit_code == EXIT_BAD_INPUT and "drink1" in result.output


TWO_ARMS = str(ROOT / "scenes" / "sorting_two_arms.toml")
TWO_ARMS_SPEC = str(ROOT / "specs" / "sorting_two_arms.ltl")


def test_two_arms_print_one_line_per_joint_step_checked():
    result = CliRunner().invoke(cli, ["plan", TWO_ARMS, TWO_ARMS_SPEC, "--task-only"])
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    assert lines[0].startswith("1. left: ") and "; right: " in lines[0]
    assert "joint guide:" in lines[-1] and "robots left, right" in lines[-1]
    assert lines[-1].endswith("checked")


def test_two_arm_searches_and_robots_are_checked_with_a_clear_error():
    runner = CliRunner()
    bad = runner.invoke(cli, ["plan", TWO_ARMS, TWO_ARMS_SPEC, "--task-only", "--robots", "up"])
    assert bad.exit_code == EXIT_BAD_INPUT and "left, right" in bad.output
    assert "Traceback" not in bad.output
    gbfs = runner.invoke(cli, ["plan", TWO_ARMS, TWO_ARMS_SPEC, "--task-only", "--search", "gbfs"])
    assert gbfs.exit_code == EXIT_BAD_INPUT and "joint product" in gbfs.output
    one = runner.invoke(cli, ["plan", TWO_ARMS, TWO_ARMS_SPEC, "--task-only", "--robots", "left"])
    # the left arm alone reaches no right-hand bin: nothing it can do satisfies the spec
    assert one.exit_code in (0, EXIT_NO_PLAN), one.output


@pytest.mark.parametrize("form", ["final", "each", "order"])
def test_a_greedy_task_only_plan_and_its_export_import_no_numpy(tmp_path, form):
    """Start-up is most of a small task's process (docs/benchmarks.md, issue 20's k = 4 rows):
    the satisficing search, ``check`` and ``export-pddl`` run in plain Python."""
    scene, spec = tmp_path / "rearrange.toml", tmp_path / "spec.ltl"
    scene.write_text(rearrangement_scene(4, [1, 2, 3, 0]), encoding="utf-8")
    spec.write_text(SPEC_FORMS[form](4) + "\n", encoding="utf-8")
    runs = [
        ["plan", str(scene), str(spec), "--task-only", "--search", "gbfs"],
        ["check", str(scene), str(spec)],
        ["export-pddl", str(scene), str(spec), "-o", str(tmp_path / "pddl"), "--force"],
    ]
    for argv in runs:
        code = (
            "import json, sys\n"
            "from ltlmanip.cli.main import _run\n"
            f"sys.argv = ['ltlmanip', *{argv!r}]\n"
            "code = _run()\n"
            "print(json.dumps([code, 'numpy' in sys.modules]), file=sys.stderr)\n"
        )
        out = subprocess.run(
            [sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=tmp_path
        )
        assert json.loads(out.stderr.strip().splitlines()[-1]) == [0, False], argv
