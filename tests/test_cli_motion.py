"""``ltlmanip motion`` through click's CliRunner and as a subprocess."""

import json
import subprocess
import sys

import pytest
from _motion_scene import ROOT
from click.testing import CliRunner

from ltlmanip.cli.main import cli

SERVING = str(ROOT / "scenes" / "serving.toml")


@pytest.mark.slow
def test_motion_held_object_json():
    res = CliRunner().invoke(
        cli,
        [
            "motion",
            SERVING,
            "--from",
            "can@T4",
            "--to",
            "can@T3",
            "--held",
            "can",
            "--time",
            "10",
            "--json",
        ],
    )
    assert res.exit_code == 0, res.output
    out = json.loads(res.output)
    assert out["status"] == "solved" and out["recheck"] == "ok" and len(out["path"]) >= 2
    assert len(out["joints"]) == 7


@pytest.mark.parametrize(
    ("args", "msg"),
    [
        (["--to", "cna@T3"], "unknown object 'cna' (did you mean 'can'?)"),
        (["--to", "can@T9"], "unknown location 'T9'"),
        (["--to", "can"], "expected 'start' or OBJECT@LOCATION"),
        (["--to", "can@T3", "--held", "mug"], "unknown object 'mug'"),
    ],
)
def test_motion_bad_input(args, msg):
    res = CliRunner().invoke(cli, ["motion", SERVING, *args])
    assert res.exit_code == 2
    assert msg in res.output


@pytest.mark.slow
def test_motion_subprocess_no_leak_warnings():
    proc = subprocess.run(
        [sys.executable, "-m", "ltlmanip", "motion", SERVING, "--to", "snack@T2", "--time", "10"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith("solved:") and "dense re-validation: ok" in proc.stdout
    assert "leak" not in proc.stderr.lower() and "nanobind" not in proc.stderr.lower()


def test_one_robot_of_two_moves_with_the_other_parked():
    from pathlib import Path

    from click.testing import CliRunner

    from ltlmanip.cli.main import cli
    from ltlmanip.errors import EXIT_BAD_INPUT

    scene = str(Path(__file__).resolve().parent.parent / "scenes" / "serving_two_arms.toml")
    runner = CliRunner()
    ok = runner.invoke(cli, ["motion", scene, "--to", "can@T8", "--robot", "right"])
    assert ok.exit_code == 0 and "dense re-validation: ok" in ok.output, ok.output
    far = runner.invoke(cli, ["motion", scene, "--to", "can@T1", "--robot", "right"])
    assert far.exit_code != 0 and "no pre-image" in far.output  # customer 1: left only
    bad = runner.invoke(cli, ["motion", scene, "--to", "can@T1", "--robot", "up"])
    assert bad.exit_code == EXIT_BAD_INPUT and "left, right" in bad.output
