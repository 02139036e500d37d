"""Ctrl-C ends a command within a bounded time, even if a shutdown step hangs.

A live viewer stops its server in a ``finally`` when Ctrl-C arrives; on a loaded
machine, or with a browser callback stuck, that teardown (and the interpreter's
join of third-party worker threads at exit) can take arbitrarily long. Inside
:func:`bounded_interrupt`, the first Ctrl-C raises KeyboardInterrupt as usual
and also starts a watchdog: if the process has not exited ``grace`` seconds
later, it says so and exits with code 130 at once.
"""

from __future__ import annotations

import contextlib
import os
import signal
import sys
import threading
from collections.abc import Iterator

from ltlmanip.errors import EXIT_INTERRUPTED

GRACE = 10.0
"""Seconds an interrupted command may take to shut down before it is ended."""


def _exit_after(grace: float) -> None:
    threading.Event().wait(grace)
    sys.stderr.write(f"interrupted; shutdown did not finish within {grace:g} s, exiting\n")
    sys.stderr.flush()
    os._exit(EXIT_INTERRUPTED)


@contextlib.contextmanager
def bounded_interrupt(grace: float = GRACE) -> Iterator[None]:
    """Within the block, Ctrl-C (SIGINT) ends the process at most ``grace`` s later."""
    if threading.current_thread() is not threading.main_thread():
        yield  # signal handlers can only be set from the main thread
        return
    started = threading.Event()

    def on_sigint(signum, frame):
        if not started.is_set():
            started.set()
            threading.Thread(
                target=_exit_after, args=(grace,), name="ltlmanip-exit-watchdog", daemon=True
            ).start()
        signal.default_int_handler(signum, frame)

    previous = signal.signal(signal.SIGINT, on_sigint)
    try:
        yield
    finally:
        # Still bounded after the block: a hang may be in the interpreter's exit.
        if not started.is_set():
            signal.signal(signal.SIGINT, previous)
