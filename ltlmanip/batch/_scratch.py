"""Private run folders (``$TMPDIR/ltlmanip-run-*``) with an owner lock, and the sweep of dead ones.

The process that makes a folder holds an ``flock`` on ``.owner.lock`` inside
it until it removes the folder. A batch SIGKILLed mid-run cannot remove its
folders; the kernel drops its locks, so the next batch (or cluster task) on
that machine finds them unlocked and deletes them. A folder whose lock is held
belongs to a live batch and is never touched. The lock file is locked before
it gets its final name, so a sweep never sees it unlocked while the owner lives.
"""

from __future__ import annotations

import contextlib
import fcntl
import logging
import os
import shutil
import tempfile
import time
from pathlib import Path

log = logging.getLogger(__name__)

PREFIX = "ltlmanip-run-"
LOCK_NAME = ".owner.lock"
UNLOCKED_GRACE = 3600.0
"""Seconds after which a folder with no lock file at all (an older ltlmanip's) is swept."""


class RunFolder:
    """A fresh private folder, locked by this process until :meth:`remove`."""

    def __init__(self, tag: str, parent: str | Path | None = None):
        self.path = Path(tempfile.mkdtemp(prefix=f"{PREFIX}{tag}-", dir=parent))
        staging = self.path / f"{LOCK_NAME}.{os.getpid()}"
        self._fd = os.open(staging, os.O_CREAT | os.O_WRONLY | os.O_CLOEXEC, 0o600)
        fcntl.flock(self._fd, fcntl.LOCK_EX)
        os.write(self._fd, f"{os.getpid()}\n".encode())
        os.rename(staging, self.path / LOCK_NAME)

    def remove(self) -> None:
        """Delete the folder and everything in it, then drop the lock."""
        if self._fd < 0:
            return
        shutil.rmtree(self.path, ignore_errors=True)
        os.close(self._fd)
        self._fd = -1


def sweep_run_folders(parent: str | Path | None = None) -> list[Path]:
    """Delete the run folders under ``parent`` (default the temp dir) whose owner is gone."""
    parent = Path(parent if parent is not None else tempfile.gettempdir())
    removed: list[Path] = []
    try:
        entries = [p for p in parent.iterdir() if p.name.startswith(PREFIX)]
    except OSError:
        return removed
    for folder in entries:
        if _sweep_one(folder):
            removed.append(folder)
    if removed:
        log.info("removed %d run folders left by killed batches in %s", len(removed), parent)
    return removed


def _sweep_one(folder: Path) -> bool:
    try:
        fd = os.open(folder / LOCK_NAME, os.O_RDONLY | os.O_CLOEXEC)
    except FileNotFoundError:
        return _sweep_unlocked(folder)
    except OSError:  # not a folder of ours, or not readable: leave it
        return False
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:  # held: its batch is alive
            return False
        shutil.rmtree(folder, ignore_errors=True)
        return True
    finally:
        os.close(fd)


def _sweep_unlocked(folder: Path) -> bool:
    with contextlib.suppress(OSError):
        if folder.is_dir() and time.time() - folder.stat().st_mtime > UNLOCKED_GRACE:
            shutil.rmtree(folder, ignore_errors=True)
            return True
    return False
