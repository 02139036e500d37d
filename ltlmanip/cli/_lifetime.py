"""The ``ltlmanip`` process's housekeeping around the garbage collector and its exit.

Loading numba's kernels builds over a hundred thousand long-lived objects (its typing
and lowering registries), none of them garbage. Python's collector would walk all of them at
every full collection, a few times while they are built and again at the interpreter's
teardown, a noticeable share of a short ``plan`` (docs/benchmarks.md). The CLI owns its
process, so it decides: no collection while the long-lived state is built
(:func:`long_lived`), that state frozen out of later collections, and an exit that
skips the teardown (:func:`end`). The library itself never touches the collector, nor
does a command run in someone else's process (click's ``CliRunner``, a test): only
:func:`ltlmanip.cli.main.main` marks its run with a :class:`ProcessOwner`.

The console program also gives numpy's BLAS a single thread unless the user chose a
number (:func:`single_threaded_blas`): OpenBLAS starts a thread per core when numpy is
imported, for matrix products far larger than any ltlmanip computes.
"""

from __future__ import annotations

import atexit
import contextlib
import gc
import os
import sys
import threading
from collections.abc import Iterator
from typing import NoReturn

import click


class ProcessOwner:
    """The root context's ``obj`` of a run of the console program, which owns its process."""


def owns_process() -> bool:
    """Whether the running command is the console program's (see :class:`ProcessOwner`)."""
    ctx = click.get_current_context(silent=True)
    return ctx is not None and isinstance(ctx.find_root().obj, ProcessOwner)


@contextlib.contextmanager
def long_lived() -> Iterator[None]:
    """No garbage collection inside the block; what exists after it is frozen (kept out
    of every later collection, as state that lives until the process ends). Outside the
    console program (:func:`owns_process`), the collector is left alone."""
    if not owns_process():
        yield
        return
    was = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        gc.freeze()
        if was:
            gc.enable()


BLAS_THREADS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")
"""Environment variables by which a user chooses the BLAS's thread count."""


def single_threaded_blas() -> None:
    """One BLAS thread for this process (and the processes it starts), set before numpy is
    imported; a count the user set in any of :data:`BLAS_THREADS` is kept. Only the
    console program calls this, first thing (it owns its process)."""
    if "numpy" in sys.modules or any(name in os.environ for name in BLAS_THREADS):
        return
    os.environ["OPENBLAS_NUM_THREADS"] = "1"


def end(code: int) -> NoReturn:
    """Exit with ``code``, skipping the interpreter's teardown when no other thread runs.

    The atexit handlers still run (closing backends, removing temporary files, flushing
    logs) and the standard streams are flushed; what is skipped is the garbage
    collection over every remaining object (and OMPL's bindings' count of what it
    left). Other threads (a viewer's server) get the ordinary exit, which waits for
    them, with the frozen objects given back to the collector first; so does a process
    under a profiler or debugger (``python -m cProfile -o ...`` writes its file after
    the program returns).
    """
    if threading.active_count() > 1 or sys.getprofile() or sys.gettrace():
        gc.unfreeze()
        sys.exit(code)
    atexit._run_exitfuncs()
    for stream in (sys.stdout, sys.stderr):
        with contextlib.suppress(OSError, ValueError):  # a closed pipe: nothing to say there
            stream.flush()
    os._exit(code)
