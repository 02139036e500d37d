"""``ltlmanip view`` through click and as a subprocess, on the bundled serving scene."""

from __future__ import annotations

import os
import signal
import subprocess
import sys

import pytest
from _browser import assert_scene_drawn, page, pixels  # noqa: F401
from _view_scene import ROOT
from click.testing import CliRunner

from ltlmanip.cli.main import cli

SERVING = ROOT / "scenes" / "serving.toml"


def test_html_is_written_and_not_overwritten(tmp_path):
    out = tmp_path / "scene.html"
    runner = CliRunner()
    result = runner.invoke(cli, ["view", str(SERVING), "--html", str(out)])
    assert result.exit_code == 0, result.output
    assert f"wrote {out}" in result.output
    assert "__VISER_EMBED_DATA__" in out.read_text()

    again = runner.invoke(cli, ["view", str(SERVING), "--html", str(out)])
    assert again.exit_code == 2
    assert "exists; pass --force" in again.output
    forced = runner.invoke(cli, ["view", str(SERVING), "--html", str(out), "--force"])
    assert forced.exit_code == 0, forced.output


def test_bad_plan_file_is_a_clear_error(tmp_path):
    bad = tmp_path / "plan.json"
    bad.write_text("{not json")
    html = tmp_path / "x.html"
    result = CliRunner().invoke(cli, ["view", str(SERVING), str(bad), "--html", str(html)])
    assert result.exit_code == 2
    assert "plan.json:1:2: invalid JSON" in result.output
    assert not html.exists()


@pytest.mark.slow
def test_serve_prints_url_and_stops_on_ctrl_c(page):  # noqa: F811
    proc = subprocess.Popen(
        [sys.executable, "-m", "ltlmanip", "view", str(SERVING)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "PYTHONUNBUFFERED": "1"},
    )
    try:
        line = proc.stdout.readline()
        assert line.startswith("viewer at http://127.0.0.1:"), line
        url = line.split()[2]
        page.goto(url)
        page.wait_for("!!document.querySelector('canvas')", what="the canvas")
        assert_scene_drawn(pixels(page.settled_capture()))
    finally:
        proc.send_signal(signal.SIGINT)
        try:
            # Shutdown is bounded by the CLI (tests/test_cli_interrupt.py); this limit only
            # ends a hang of the test itself.
            _, err = proc.communicate(timeout=120)
        except subprocess.TimeoutExpired:
            proc.kill()
            raise
    assert proc.returncode == 130, err
    assert "interrupted" in err and "Traceback" not in err
