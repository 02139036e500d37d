"""User output files: refused when present, written whole, with the user's umask."""

from __future__ import annotations

import os
import stat

import pytest

from ltlmanip._output import write_output
from ltlmanip.errors import OutputExistsError


def test_refuses_an_existing_file_unless_forced(tmp_path):
    path = tmp_path / "plan.json"
    path.write_text("mine")
    with pytest.raises(OutputExistsError, match="--force"):
        write_output(path, "new")
    assert path.read_text() == "mine"
    write_output(path, "new", force=True)
    assert path.read_text() == "new"


def test_permissions_follow_the_umask_and_no_temp_file_is_left(tmp_path):
    old = os.umask(0o022)
    try:
        path = write_output(tmp_path / "out.html", "<html/>")
    finally:
        os.umask(old)
    assert stat.S_IMODE(path.stat().st_mode) == 0o644
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.html"]
