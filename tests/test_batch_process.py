"""Runs in their own processes: real rows, a deadline enforced by killing, crashes, bad input."""

from __future__ import annotations

import os
import signal
import time

import pytest
from _batch_fixtures import small_problem, write_manifest, write_spec

from ltlmanip.api import PlanOptions, plan_files
from ltlmanip.batch import WorkerProcess, execute, load_manifest


def _runs(tmp_path, extra=""):
    small_problem(tmp_path)
    body = f'[[sweep]]\nscenes = "small.toml"\nspecs = "serve.ltl"\ntask_only = true\n{extra}'
    return load_manifest(write_manifest(tmp_path, body)).runs


def _held(tmp_path, monkeypatch, spec):
    """Make the worker of ``spec`` report that it started, then wait (docs/batch.md)."""
    hold = tmp_path / "hold"
    hold.mkdir()
    (hold / f"{spec.run_id}.hold").touch()
    monkeypatch.setenv("LTLMANIP_TEST_HOLD", str(hold))
    return hold / f"{spec.run_id}.started"


def _wait_for_file(path, proc, limit=300.0):
    """Wait for a marker the worker writes; the limit only ends a hang."""
    end = time.monotonic() + limit
    while not path.exists():
        assert proc.poll() is None, "the worker ended before it reported"
        assert time.monotonic() < end, f"no {path.name} within {limit} s"
        time.sleep(0.01)


def _wait(proc, limit=300.0):
    end = time.monotonic() + limit
    while time.monotonic() < end:
        row = proc.poll()
        if row is not None:
            return row
        time.sleep(0.02)
    proc.abandon()
    raise AssertionError("worker did not finish")


def test_a_run_row_carries_inputs_plan_statistics_time_and_memory(tmp_path):
    (spec,) = _runs(tmp_path, "time_limit = 60\n")
    row = execute(spec.to_dict())
    options = PlanOptions(search=spec.search, task_only=True)
    plan = plan_files(spec.scene_path, spec.spec_path, options)
    assert row["run_id"] == spec.run_id and row["seed"] == 0 and row["scene"] == "small.toml"
    assert row["status"] == "task_only" and row["error"] is None
    assert row["dfa_size"] == plan.totals.dfa_size
    assert row["generated"] == plan.totals.generated == sum(it.generated for it in plan.iterations)
    assert row["iterations"] == len(row["iteration_stats"]) == len(plan.iterations)
    assert row["iteration_stats"][0]["expanded"] == plan.iterations[0].expanded
    assert row["actions"] == len(plan.actions)
    assert (row["n_objects"], row["n_locations"]) == (2, 4)
    assert row["wall_time"] >= row["run_time"] >= row["plan_time"] > 0
    assert 5 < row["peak_rss_mb"] < 4000


def test_a_run_past_its_deadline_is_killed_from_outside(tmp_path, monkeypatch):
    (spec,) = _runs(tmp_path, "time_limit = 0.05\nkill_grace = 0\n")
    _held(tmp_path, monkeypatch, spec)  # the run cannot finish in time, however fast
    start = time.monotonic()
    proc = WorkerProcess(spec)
    row = _wait(proc)
    assert row["status"] == "timeout"
    assert "killed after" in row["error"] and "limit 0.05 s" in row["error"]
    assert 0.05 <= row["wall_time"] < time.monotonic() - start + 0.01
    assert row["peak_rss_mb"] >= 0
    with pytest.raises(ProcessLookupError):
        os.kill(proc.pid, 0)


def test_a_worker_killed_by_a_signal_is_a_crash_row(tmp_path, monkeypatch):
    (spec,) = _runs(tmp_path)
    started = _held(tmp_path, monkeypatch, spec)
    proc = WorkerProcess(spec)
    _wait_for_file(started, proc)  # running its run, which it cannot finish
    os.kill(proc.pid, signal.SIGKILL)
    row = _wait(proc)
    assert row["status"] == "crash"
    assert "signal SIGKILL" in row["error"]
    assert row["run_id"] == spec.run_id and "generated" not in row


def test_bad_input_is_an_error_row_and_no_plan_is_unsatisfiable(tmp_path):
    small_problem(tmp_path)
    write_spec(tmp_path, "unknown", "F ghost@cus1")
    write_spec(tmp_path, "never", "F (o0@cus1 & o0@trash)")
    body = (
        '[[sweep]]\nscenes = "small.toml"\nspecs = ["unknown.ltl", "never.ltl"]\ntask_only = true\n'
    )
    unknown, never = load_manifest(write_manifest(tmp_path, body)).runs
    row = execute(unknown.to_dict())
    assert row["status"] == "error" and "ghost" in row["error"]
    row = execute(never.to_dict())
    assert row["status"] == "unsatisfiable"
