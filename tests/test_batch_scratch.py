"""Run folders: owner-locked while their batch lives, swept once it was killed, never before."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

from ltlmanip.batch._scratch import LOCK_NAME, UNLOCKED_GRACE, RunFolder, sweep_run_folders

OWNER = """
import sys
from ltlmanip.batch._scratch import RunFolder
folder = RunFolder("r1", parent=sys.argv[1])
(folder.path / "row.json").write_text("{}")
print(folder.path, flush=True)
sys.stdin.read()
"""


def test_a_live_batch_keeps_its_folders_and_a_killed_ones_are_swept(tmp_path):
    proc = subprocess.Popen(
        [sys.executable, "-c", OWNER, str(tmp_path)],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        text=True,
    )
    theirs = Path(proc.stdout.readline().strip())  # the owner reports its folder, locked
    mine = RunFolder("r2", parent=tmp_path)
    assert (theirs / LOCK_NAME).is_file() and (mine.path / LOCK_NAME).is_file()
    assert sweep_run_folders(tmp_path) == []  # both owners alive: nothing touched
    assert theirs.is_dir() and mine.path.is_dir()
    proc.kill()
    proc.wait(timeout=60)
    assert sweep_run_folders(tmp_path) == [theirs]
    assert not theirs.exists() and mine.path.is_dir()
    mine.remove()
    assert not mine.path.exists()
    assert sweep_run_folders(tmp_path) == []


def test_folders_without_a_lock_are_swept_only_when_old(tmp_path):
    young = tmp_path / "ltlmanip-run-young"
    old = tmp_path / "ltlmanip-run-old"
    other = tmp_path / "not-ours"
    for folder in (young, old, other):
        folder.mkdir()
    past = time.time() - UNLOCKED_GRACE - 60
    os.utime(old, (past, past))
    os.utime(other, (past, past))
    assert sweep_run_folders(tmp_path) == [old]
    assert young.is_dir() and other.is_dir()
