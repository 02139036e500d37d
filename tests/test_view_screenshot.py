"""Headless Chromium lookup, and what the browser tests do without it: skip with a reason, or
fail when ``$LTLMANIP_REQUIRE_BROWSER=1`` (as ``.ci/run`` sets after installing Chromium)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from ltlmanip.view._screenshot import CHROMIUM_NAMES, BrowserMissingError, find_chromium

ROOT = Path(__file__).resolve().parent.parent
BROWSER_TEST = "tests/test_view_html.py::test_page_plays_the_plan_without_a_server"


def _path_without_chromium() -> str:
    """``$PATH`` less every directory that holds a Chromium."""
    dirs = os.environ.get("PATH", "").split(os.pathsep)
    return os.pathsep.join(
        d for d in dirs if d and not any((Path(d) / name).exists() for name in CHROMIUM_NAMES)
    )


def _run_browser_test(tmp_path: Path, **env: str) -> subprocess.CompletedProcess:
    """One real browser test in a pytest subprocess that cannot find Chromium."""
    environ = {k: v for k, v in os.environ.items() if k != "LTLMANIP_REQUIRE_BROWSER"}
    environ.update(PATH=_path_without_chromium(), **env)
    return subprocess.run(
        [sys.executable, "-m", "pytest", "-p", "no:cacheprovider", str(ROOT / BROWSER_TEST)],
        cwd=tmp_path,
        env=environ,
        capture_output=True,
        text=True,
        timeout=300,
    )


def test_find_chromium_names_what_to_install(monkeypatch):
    monkeypatch.setenv("PATH", _path_without_chromium())
    with pytest.raises(BrowserMissingError, match=r"no Chromium found on PATH .*apt-get install"):
        find_chromium()


def test_browser_tests_skip_with_a_reason_without_chromium(tmp_path):
    proc = _run_browser_test(tmp_path)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "1 skipped" in proc.stdout and "passed" not in proc.stdout, proc.stdout
    reasons = [line for line in proc.stdout.splitlines() if line.startswith("SKIPPED")]
    assert len(reasons) == 1, proc.stdout
    assert "browser test: no Chromium found on PATH" in reasons[0]
    assert "set LTLMANIP_REQUIRE_BROWSER=1 to fail instead" in reasons[0]


def test_browser_tests_fail_without_chromium_when_required(tmp_path):
    proc = _run_browser_test(tmp_path, LTLMANIP_REQUIRE_BROWSER="1")
    assert proc.returncode == 1, proc.stdout + proc.stderr
    # pytest reports a fixture's failure as an error of the test that asked for it.
    assert "1 error" in proc.stdout and "skipped" not in proc.stdout, proc.stdout
    assert "LTLMANIP_REQUIRE_BROWSER=1: no Chromium found on PATH" in proc.stdout
