"""Ctrl-C ends a command within a bounded time even when its shutdown hangs (a real process)."""

from __future__ import annotations

import signal
import subprocess
import sys

from ltlmanip.errors import EXIT_INTERRUPTED

HANGING_SHUTDOWN = """
import threading
from ltlmanip.cli._interrupt import bounded_interrupt

with bounded_interrupt(grace={grace}):
    try:
        print("ready", flush=True)
        threading.Event().wait()
    finally:
        print("shutting down", flush=True)
        if {hang}:
            threading.Event().wait()  # a teardown that never ends
raise SystemExit(7)
"""


def _interrupt(grace: float, hang: bool) -> subprocess.CompletedProcess:
    code = HANGING_SHUTDOWN.format(grace=grace, hang=hang)
    proc = subprocess.Popen(
        [sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    assert proc.stdout.readline() == "ready\n"  # in the block, waiting: now interrupt it
    proc.send_signal(signal.SIGINT)
    try:
        out, err = proc.communicate(timeout=120)  # only ends a hang of the test itself
    finally:
        proc.kill()
    return subprocess.CompletedProcess(proc.args, proc.returncode, out, err)


def test_a_hanging_shutdown_is_ended_after_the_grace_period():
    done = _interrupt(grace=0.5, hang=True)
    assert done.stdout == "shutting down\n"
    assert done.returncode == EXIT_INTERRUPTED
    assert "shutdown did not finish within 0.5 s, exiting" in done.stderr


def test_an_orderly_shutdown_is_not_cut_short():
    done = _interrupt(grace=60, hang=False)
    assert done.stdout == "shutting down\n"
    assert "KeyboardInterrupt" in done.stderr and "did not finish" not in done.stderr
    assert done.returncode == -signal.SIGINT  # the KeyboardInterrupt propagated as usual
