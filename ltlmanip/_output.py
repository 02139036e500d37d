"""Writing a user's output file: never over an existing one unless asked, never half-written."""

from __future__ import annotations

import os
from pathlib import Path

from ltlmanip.errors import OutputDirectoryError, OutputExistsError


def check_output(path: str | Path, *, force: bool = False, alternative: str | None = None) -> Path:
    """Raise now if ``path`` could not be written later: it exists (without ``force``), or
    its directory does not. Commands call this after reading their inputs and before the
    long computation, so a user learns about the output last and never after waiting.

    ``alternative`` completes the "pass --force" hint (e.g. ``"-o OTHER.json"``).
    """
    path = Path(path)
    if path.exists() and not force:
        raise OutputExistsError(path, alternative=alternative)
    if not path.parent.is_dir():
        raise OutputDirectoryError(path)
    return path


def write_output(path: str | Path, text: str, *, force: bool = False) -> Path:
    """Write ``text`` to ``path`` atomically (temp file + rename) with umask permissions.

    Raises :class:`OutputExistsError` if ``path`` exists and ``force`` is false.
    """
    path = Path(path)
    if path.exists() and not force:
        raise OutputExistsError(path)
    import tempfile  # start-up cost (shutil, random): paid only when a file is written

    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as fh:
            fh.write(text)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path
