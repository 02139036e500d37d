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
