"""The console program's garbage-collector policy and exit (``cli/_lifetime.py``): the
collector is touched only in a run the console program owns; the exit waits for threads."""

from __future__ import annotations

import gc
import threading

import click
import pytest

from ltlmanip.cli._lifetime import ProcessOwner, end, long_lived, owns_process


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
