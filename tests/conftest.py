"""Isolation for the whole suite: no test reads or writes the current directory or the home.

- The self-collision cache goes to a session temp dir through ``$LTLMANIP_CACHE_DIR`` (set
  before any test module is imported, so subprocesses inherit it too).
- Hypothesis keeps its examples in memory and its caches in that temp dir, not in
  ``./.hypothesis``.
- Every test runs in its own empty working directory, and fails if it leaves anything there:
  a test that reads a relative path (``scenes/...``, ``plan.json``) or writes one shows at once,
  whichever directory pytest was started from.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path

import pytest
from hypothesis import settings
from hypothesis.configuration import set_hypothesis_home_dir
from hypothesis.database import InMemoryExampleDatabase

_CACHE_DIR: str | None = None


def pytest_configure(config: pytest.Config) -> None:
    global _CACHE_DIR
    _CACHE_DIR = tempfile.mkdtemp(prefix="ltlmanip-test-cache-")
    os.environ["LTLMANIP_CACHE_DIR"] = _CACHE_DIR
    # Hypothesis fixed ./.hypothesis at import (its charmap cache lands there): move it.
    set_hypothesis_home_dir(os.path.join(_CACHE_DIR, "hypothesis"))
    settings.register_profile("ltlmanip", database=InMemoryExampleDatabase())
    settings.load_profile("ltlmanip")


def pytest_unconfigure(config: pytest.Config) -> None:
    if _CACHE_DIR is not None:
        shutil.rmtree(_CACHE_DIR, ignore_errors=True)


@pytest.fixture(autouse=True)
def _empty_cwd(tmp_path_factory: pytest.TempPathFactory, monkeypatch: pytest.MonkeyPatch):
    """Run the test in a fresh empty directory; fail it if it wrote anything there."""
    cwd = tmp_path_factory.mktemp("cwd")
    monkeypatch.chdir(cwd)
    yield cwd
    left = sorted(p.name for p in Path(cwd).iterdir())
    assert not left, f"the test wrote {left} into the current directory"
