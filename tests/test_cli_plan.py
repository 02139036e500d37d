"""``ltlmanip plan`` as a user runs it: real planning, plan files, validation, refusals."""

from __future__ import annotations

import gc
import json
import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

from ltlmanip.cli.main import cli
from ltlmanip.errors import EXIT_BAD_INPUT, EXIT_INVALID_PLAN, EXIT_OK, EXIT_TIMEOUT

ROOT = Path(__file__).resolve().parent.parent
SERVING = str(ROOT / "scenes" / "serving.toml")


@pytest.fixture
def spec(tmp_path):
    path = tmp_path / "trash.ltl"
    path.write_text("# trash the can\nF can@trash\n")
    return str(path)


@pytest.mark.slow
def test_plan_writes_a_valid_plan_and_refuses_to_overwrite_it(tmp_path, spec):
    out = tmp_path / "plan.json"
    runner = CliRunner()
    result = runner.invoke(cli, ["plan", SERVING, spec, "-o", str(out)])
    assert result.exit_code == EXIT_OK, result.output
    assert "validated" in result.output
    doc = json.loads(out.read_text())
    assert doc["format"] == "ltlmanip-plan" and doc["status"] == "complete"
    assert [a["kind"] for a in doc["actions"]] == ["move", "grasp", "hold", "place"]
    assert doc["totals"]["dfa_size"] == 2 and doc["inputs"]["spec_sha256"]
    assert gc.get_freeze_count() == 0  # only the console program freezes its objects
    before = out.read_bytes()
    again = runner.invoke(cli, ["plan", SERVING, spec, "-o", str(out)])
    assert again.exit_code == EXIT_BAD_INPUT and "--force" in again.output
    assert out.read_bytes() == before
    # the validate command agrees, as a real subprocess, without loading numba or scipy
    # (FK in numpy: the same numbers, without their start-up)
    code = (
        "import atexit, sys\n"
        "heavy = ('numba', 'scipy')\n"
        "atexit.register(lambda: print(sorted(m for m in heavy if m in sys.modules)))\n"
        "sys.argv = ['ltlmanip', *sys.argv[1:]]\n"
        "from ltlmanip.cli.main import main\n"
        "main()\n"
    )
    proc = subprocess.run(
        [sys.executable, "-c", code, "validate", SERVING, spec, str(out)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == EXIT_OK, proc.stderr
    assert "valid" in proc.stdout
    assert proc.stdout.strip().splitlines()[-1] == "[]", proc.stdout


@pytest.mark.slow
def test_a_plan_process_times_its_paths_without_scipy_linalg(tmp_path):
    """numba's BLAS probe (ltlmanip/_numba.py) and the timing's banded solve
    (trajectory/_band.py) would each import all of scipy.linalg."""
    code = (
        "import atexit, json, sys\n"
        "probe = ('scipy.linalg', 'scipy.optimize', 'scipy.interpolate', "
        "'ltlmanip.trajectory._band')\n"
        "atexit.register(lambda: print(json.dumps([m for m in probe if m in sys.modules])))\n"
        "sys.argv = ['ltlmanip', *sys.argv[1:]]\n"
        "from ltlmanip.cli.main import main\n"
        "main()\n"
    )
    out = tmp_path / "plan.json"
    spec = str(ROOT / "specs" / "serving_phi4.ltl")
    proc = subprocess.run(
        [sys.executable, "-c", code, "plan", SERVING, spec, "-o", str(out), "-q"],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert proc.returncode == EXIT_OK, proc.stderr
    assert json.loads(proc.stdout.strip().splitlines()[-1]) == ["ltlmanip.trajectory._band"]


@pytest.mark.slow
def test_validate_catches_a_tampered_plan(tmp_path, spec):
    out = tmp_path / "plan.json"
    assert CliRunner().invoke(cli, ["plan", SERVING, spec, "-o", str(out), "-q"]).exit_code == 0
    doc = json.loads(out.read_text())
    hold = next(a for a in doc["actions"] if a["kind"] == "hold")
    hold["trajectory"]["points"][-1]["positions"][0] += 0.3  # break continuity with the place
    doc["word"][-1] = []  # and claim a different word
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(doc))
    result = CliRunner().invoke(cli, ["validate", SERVING, spec, str(bad)])
    assert result.exit_code == EXIT_INVALID_PLAN
    assert "starts" in result.output and "word" in result.output


def test_bad_options_are_refused_before_planning(tmp_path, spec):
    runner = CliRunner()
    result = runner.invoke(
        cli, ["plan", SERVING, spec, "-o", str(tmp_path / "p.json"), "--planner", "RRTConect"]
    )
    assert result.exit_code == EXIT_BAD_INPUT and "RRTConnect" in result.output
    result = runner.invoke(cli, ["plan", SERVING, spec, "--time-limit", "-1"])
    assert result.exit_code == 2
    missing = runner.invoke(cli, ["plan", str(tmp_path / "nope.toml"), spec])
    assert missing.exit_code == EXIT_BAD_INPUT and "nope.toml" in missing.output
    assert "Traceback" not in missing.output


def test_inputs_are_checked_before_the_output(tmp_path, spec, monkeypatch):
    """The README's first command run twice: a missing input is named before the existing
    plan.json, and the refusal says how to go on (--force or -o)."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "plan.json").write_text("{}")
    runner = CliRunner()
    missing_scene = runner.invoke(cli, ["plan", str(tmp_path / "nope.toml"), spec])
    assert missing_scene.exit_code == EXIT_BAD_INPUT
    assert "nope.toml: no such scene file" in missing_scene.output
    missing_spec = runner.invoke(cli, ["plan", SERVING, str(tmp_path / "nope.ltl")])
    assert missing_spec.exit_code == EXIT_BAD_INPUT and "nope.ltl" in missing_spec.output
    exists = runner.invoke(cli, ["plan", SERVING, spec])
    assert exists.exit_code == EXIT_BAD_INPUT
    assert exists.output == (
        "error: plan.json exists; pass --force to overwrite it, "
        "or -o OTHER.json to write it elsewhere\n"
    )
    html = runner.invoke(cli, ["plan", SERVING, spec, "-o", "p.json", "--html", "plan.json"])
    assert html.exit_code == EXIT_BAD_INPUT and "--html OTHER.html" in html.output
    assert (tmp_path / "plan.json").read_text() == "{}" and not (tmp_path / "p.json").exists()


def test_an_output_directory_that_does_not_exist_is_refused_before_planning(tmp_path, spec):
    out = tmp_path / "no" / "such" / "plan.json"
    result = CliRunner().invoke(cli, ["plan", SERVING, spec, "-o", str(out)])
    assert result.exit_code == EXIT_BAD_INPUT
    assert f"directory {out.parent} does not exist" in result.output
    assert "iteration" not in result.output  # nothing was planned


def test_validate_rejects_a_file_that_is_not_a_plan(tmp_path, spec):
    junk = tmp_path / "junk.json"
    junk.write_text('{"hello": 1}')
    result = CliRunner().invoke(cli, ["validate", SERVING, spec, str(junk)])
    assert result.exit_code == EXIT_BAD_INPUT and "not an ltlmanip plan" in result.output


@pytest.mark.slow
def test_time_limit_writes_the_partial_plan_and_exits_4(tmp_path):
    from _caged_scene import write_caged_scene

    scene = write_caged_scene(tmp_path)
    (tmp_path / "a.ltl").write_text("F can@pocket\n")  # only the walled-off location will do
    out = tmp_path / "plan.json"
    cmd = [
        sys.executable,
        "-m",
        "ltlmanip",
        "plan",
        str(scene),
        str(tmp_path / "a.ltl"),
        "-o",
        str(out),
        "--time-limit",
        "0.05",  # shorter than the pre-images and the first queries take
        "--seed",
        "0",
    ]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=300)  # fresh OMPL seed
    assert proc.returncode == EXIT_TIMEOUT, proc.stderr
    assert "partial plan" in proc.stderr and "Traceback" not in proc.stderr
    doc = json.loads(out.read_text())
    assert doc["status"] == "partial" and doc["iterations"]
    assert any("time limit" in d for d in doc["diagnostics"])


def test_validate_rejects_an_unknown_action_kind_clearly(tmp_path, spec):
    doc = {
        "format": "ltlmanip-plan",
        "version": 1,
        "status": "task_only",
        "inputs": {},
        "options": {},
        "word": [[]],
        "dfa_run": [0],
        "iterations": [],
        "diagnostics": [],
        "totals": {
            "dfa_size": 2,
            "generated": 0,
            "task_time": 0,
            "motion_time": 0,
            "iterations": 0,
            "wall_time": 0,
        },
        "actions": [
            {"kind": "fly", "object": None, "location": "T1", "source": None, "trajectory": None}
        ],
    }
    bad = tmp_path / "fly.json"
    bad.write_text(json.dumps(doc))
    result = CliRunner().invoke(cli, ["validate", SERVING, spec, str(bad)])
    assert result.exit_code == EXIT_BAD_INPUT and "'fly'" in result.output
    assert "Traceback" not in result.output


@pytest.mark.slow
def test_validate_checks_the_timed_trajectory_and_reads_version_1_plans(tmp_path, spec):
    out = tmp_path / "plan.json"
    assert CliRunner().invoke(cli, ["plan", SERVING, spec, "-o", str(out), "-q"]).exit_code == 0
    doc = json.loads(out.read_text())
    assert doc["version"] == 3 and doc["options"]["limits"]["velocity"][0] == 2.175 * 0.5
    move = doc["actions"][0]["trajectory"]["points"]
    fast = json.loads(json.dumps(doc))
    for p in fast["actions"][0]["trajectory"]["points"]:
        p["time"] /= 2  # twice as fast: velocities and accelerations no longer match the limits
        p["velocities"] = [2 * v for v in p["velocities"]]
        p["accelerations"] = [4 * a for a in p["accelerations"]]
    bad = tmp_path / "fast.json"
    bad.write_text(json.dumps(fast))
    result = CliRunner().invoke(cli, ["validate", SERVING, spec, str(bad)])
    assert result.exit_code == EXIT_INVALID_PLAN
    assert "velocity" in result.output and "exceeds its limit" in result.output
    # a version-1 file (waypoints and times only) is read, and refused for its missing rates
    old = json.loads(json.dumps(doc))
    old["version"] = 1
    for action in old["actions"]:
        points = action["trajectory"].pop("points")
        action["trajectory"].update(
            positions=[p["positions"] for p in points], times=[p["time"] for p in points]
        )
    v1 = tmp_path / "v1.json"
    v1.write_text(json.dumps(old))
    result = CliRunner().invoke(cli, ["validate", SERVING, spec, str(v1)])
    assert result.exit_code == EXIT_INVALID_PLAN and "plan format version 1" in result.output
    assert "collision" not in result.output  # its paths are still checked, and pass
    export = CliRunner().invoke(cli, ["export", str(v1), "-o", str(tmp_path / "x.json")])
    assert export.exit_code == EXIT_BAD_INPUT and "version 1" in export.output
    assert len(move) > 2
