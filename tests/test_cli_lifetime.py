"""The console program's garbage-collector policy and exit (``cli/_lifetime.py``): the
collector is touched only in a run the console program owns; the exit waits for threads."""

from __future__ import annotations

import gc
import json
import os
import subprocess
import sys
import threading

import click
import pytest

from ltlmanip.cli._lifetime import BLAS_THREADS, ProcessOwner, end, long_lived, owns_process


@pytest.fixture
def unfrozen():
    yield
    gc.unfreeze()
    gc.enable()


def test_a_command_in_someone_elses_process_leaves_the_collector_alone(unfrozen):
    assert not owns_process()
    with click.Context(click.Command("x")), long_lived():
        assert gc.isenabled()
    assert gc.get_freeze_count() == 0 and gc.isenabled()


def test_the_console_program_builds_long_lived_state_without_collections_then_freezes_it(
    unfrozen,
):
    with click.Context(click.Command("x"), obj=ProcessOwner()):
        assert owns_process()
        with long_lived():
            assert not gc.isenabled()
            kept = [[i] for i in range(1000)]
    assert gc.isenabled() and gc.get_freeze_count() >= len(kept)


def test_the_exit_waits_for_other_threads_with_the_frozen_objects_given_back(unfrozen):
    gc.freeze()
    stop = threading.Event()
    worker = threading.Thread(target=stop.wait)
    worker.start()
    try:
        with pytest.raises(SystemExit) as exited:
            end(3)
    finally:
        stop.set()
        worker.join()
    assert exited.value.code == 3 and gc.get_freeze_count() == 0


BLAS_PROBE = (
    "import atexit, json, os, sys\n"
    "def report():\n"
    "    import numpy\n"
    "    tasks = os.listdir('/proc/self/task') if os.path.isdir('/proc/self/task') else None\n"
    "    print(json.dumps([os.environ.get('OPENBLAS_NUM_THREADS'), tasks and len(tasks)]))\n"
    "atexit.register(report)\n"
    "sys.argv = ['ltlmanip', '--version']\n"
    "from ltlmanip.cli.main import main\n"
    "main()\n"
)
"""Runs the console program; at its exit imports numpy and prints the BLAS thread setting
and the process's thread count (None where the system does not list threads)."""


def _blas_probe(**env: str) -> list:
    clean = {k: v for k, v in os.environ.items() if k not in BLAS_THREADS}
    proc = subprocess.run(
        [sys.executable, "-c", BLAS_PROBE],
        env={**clean, **env},
        capture_output=True,
        text=True,
        check=True,
    )
    return json.loads(proc.stdout.strip().splitlines()[-1])


def test_the_console_program_gives_numpys_blas_one_thread_unless_the_user_chose():
    setting, threads = _blas_probe()
    assert setting == "1"
    assert threads in (None, 1)  # numpy imported: no BLAS thread besides the main one
    assert _blas_probe(OPENBLAS_NUM_THREADS="2")[0] == "2"
    assert _blas_probe(OMP_NUM_THREADS="2")[0] is None  # the user's choice, by OpenMP


def test_the_console_program_imports_its_command_without_collections_and_freezes_it():
    """``LazyGroup.get_command`` imports the command's modules inside :func:`long_lived`:
    ``check`` itself builds nothing long-lived, so what is frozen is its modules."""
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    code = (
        "import gc, json, sys\n"
        "from ltlmanip.cli.main import _run\n"
        f"sys.argv = ['ltlmanip', 'check', {os.path.join(root, 'scenes', 'bar_k3.toml')!r}]\n"
        "code = _run()\n"
        "print(json.dumps([code, gc.isenabled(), gc.get_freeze_count()]))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    code_, enabled, frozen = json.loads(out.stdout.strip().splitlines()[-1])
    assert code_ == 0 and enabled and frozen > 10_000
