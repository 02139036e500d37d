"""Importing a module of numba kernels that are cached on disk (``cache=True``).

Every kernel module (``robot/_kernels.py``, ``collision/_sphere_kernel.py``,
``trajectory/_band.py``) is imported through :func:`import_compiled` when its first
kernel is needed, so numba is imported only by a process that runs one. Imports no
ltlmanip package, and numba only where a kernel module is imported.
"""

from __future__ import annotations

import logging
import types

log = logging.getLogger(__name__)


def import_compiled(name: str) -> types.ModuleType:
    """Import the module ``name`` of numba kernels cached on disk.

    numba caches compiled kernels beside the module, or where that is read-only in the
    user's cache directory (or ``$NUMBA_CACHE_DIR``). Where none of these is writable,
    numba refuses to import the module; its kernels are then cached in a scratch
    directory for this process alone (removed at exit, with a warning).
    """
    import importlib

    try:
        return importlib.import_module(name)
    except RuntimeError as err:
        if "no locator available" not in str(err):
            raise
    _cache_in_scratch(name)
    return importlib.import_module(name)


_scratch: list[str] = []


def _cache_in_scratch(name: str) -> None:
    """Point numba's cache at a scratch directory removed at exit (once per process)."""
    import atexit
    import shutil
    import tempfile

    import numba

    if not _scratch:
        _scratch.append(tempfile.mkdtemp(prefix="ltlmanip-numba-"))
        atexit.register(shutil.rmtree, _scratch[0], ignore_errors=True)
    log.warning(
        "numba has nowhere to cache the compiled kernels of %s (neither the package's "
        "__pycache__ nor the user cache directory is writable): compiling them for this "
        "run alone, up to half a minute; set NUMBA_CACHE_DIR to a writable directory to "
        "compile them once",
        name,
    )
    # numba.config's settings are read from the environment at import, so mypy sees none
    numba.config.CACHE_DIR = _scratch[0]  # type: ignore[attr-defined]
