"""The local engine, and a batch really killed half-way then resumed: no lost or duplicate rows,
and the killed batch's run folders swept by the next one."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from _batch_fixtures import small_manifest

from ltlmanip.batch import LocalEngine, load_manifest, read_rows, row_content, run_batch
from ltlmanip.plan import load_plan

ROOT = Path(__file__).resolve().parents[1]


def _start_batch(manifest: Path, hold: Path) -> subprocess.Popen:
    """The batch as a user starts it, with the test hook that holds chosen runs."""
    env = {**os.environ, "PYTHONPATH": str(ROOT), "LTLMANIP_TEST_HOLD": str(hold)}
    return subprocess.Popen(
        [sys.executable, "-m", "ltlmanip", "batch", str(manifest), "-j", "1", "--no-progress"],
        cwd=manifest.parent,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=_ctrl_c_as_at_a_terminal,
    )


def _ctrl_c_as_at_a_terminal() -> None:
    """SIGINT back to its default in the batch, as a terminal's Ctrl-C finds it.

    A suite started in the background of a non-interactive shell (``cmd &``, as CI
    runners may) inherits SIGINT ignored, and Python then installs no KeyboardInterrupt
    handler: the batch would rightly ignore the test's SIGINT, as ``nohup`` intends.
    """
    signal.signal(signal.SIGINT, signal.default_int_handler)


def _hold_all_but_two(manifest: Path, tmp_path: Path) -> tuple[Path, Path]:
    """Hold every run after the first two (-j 1 runs them in manifest order); returns the
    hold folder and the marker the first held run writes once it has started."""
    hold = tmp_path / "hold"
    hold.mkdir()
    runs = load_manifest(manifest).runs
    for run in runs[2:]:
        (hold / f"{run.run_id}.hold").touch()
    return hold, hold / f"{runs[2].run_id}.started"


def _wait_until(state, proc: subprocess.Popen, what: str, limit: float = 300.0) -> None:
    """Wait for a state the batch reports (a file it writes); the limit only ends a hang."""
    end = time.monotonic() + limit
    while not state():
        assert proc.poll() is None, f"the batch ended before {what}: {proc.communicate()}"
        assert time.monotonic() < end, f"not {what} within {limit} s"
        time.sleep(0.01)


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().split(") ")[-1][:1]
    except OSError:
        return False
    return state != "Z"


def _rerun_and_check(manifest: Path, before: list[dict]) -> None:
    m = load_manifest(manifest)
    done = subprocess.run(
        [sys.executable, "-m", "ltlmanip", "batch", str(manifest), "-j", "2", "--no-progress"],
        cwd=manifest.parent,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
        capture_output=True,
        text=True,
        timeout=600,  # only ends a hang
    )
    assert done.returncode == 0, done.stderr
    assert f"skipped {len(before)} already done" in done.stderr
    rows = read_rows(m.output)
    ids = [r["run_id"] for r in rows]
    assert sorted(ids) == sorted(r.run_id for r in m.runs)  # none lost, none twice
    assert rows[: len(before)] == before  # finished rows are kept untouched
    assert all(r["status"] == "task_only" for r in rows)


@pytest.mark.slow
def test_sigkill_half_way_then_rerun_finishes_the_rest(tmp_path):
    manifest = small_manifest(tmp_path, runs=4)
    out = tmp_path / "res.jsonl"
    hold, started = _hold_all_but_two(manifest, tmp_path)
    proc = _start_batch(manifest, hold)
    _wait_until(started.exists, proc, "the third run started")
    worker = json.loads(started.read_text())
    assert _alive(worker["pid"])
    proc.kill()
    proc.communicate(timeout=60)
    before = read_rows(out)
    assert len(before) == 2
    # the held worker never finishes by itself: only its parent's death can end it
    end = time.monotonic() + 60
    while _alive(worker["pid"]):
        if time.monotonic() > end:
            os.kill(worker["pid"], signal.SIGKILL)
            raise AssertionError("orphaned worker outlived the batch")
        time.sleep(0.01)
    assert not Path(worker["row_file"]).exists(), "a worker ran on after the batch died"
    leftover = Path(worker["row_file"]).parent
    assert leftover.is_dir()  # the killed batch could not clean up
    _rerun_and_check(manifest, before)
    assert not leftover.exists()  # swept at the next batch's start


@pytest.mark.slow
def test_sigint_half_way_exits_130_and_rerun_finishes_the_rest(tmp_path):
    manifest = small_manifest(tmp_path, runs=4)
    out = tmp_path / "res.jsonl"
    hold, started = _hold_all_but_two(manifest, tmp_path)
    proc = _start_batch(manifest, hold)
    _wait_until(started.exists, proc, "the third run started")
    worker = json.loads(started.read_text())
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "interrupted" in err
    assert len(read_rows(out)) == 2
    assert not _alive(worker["pid"]), "the interrupted batch left its worker running"
    before = read_rows(out)
    _rerun_and_check(manifest, before)


def test_the_test_hook_holds_a_worker_until_released(tmp_path):
    """The hold hook itself: the run waits while its .hold file exists, then finishes."""
    manifest = small_manifest(tmp_path, runs=1)
    run = load_manifest(manifest).runs[0]
    hold = tmp_path / "hold"
    hold.mkdir()
    (hold / f"{run.run_id}.hold").touch()
    proc = _start_batch(manifest, hold)
    _wait_until((hold / f"{run.run_id}.started").exists, proc, "the run started")
    assert proc.poll() is None and read_rows(tmp_path / "res.jsonl") == []
    (hold / f"{run.run_id}.hold").unlink()
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 0, err
    assert len(read_rows(tmp_path / "res.jsonl")) == 2


@pytest.mark.slow
def test_jobs_do_not_change_results(tmp_path):
    manifest = load_manifest(small_manifest(tmp_path, runs=2))
    one = run_batch(manifest, LocalEngine(jobs=1), output=tmp_path / "a.jsonl", progress=False)
    two = run_batch(manifest, LocalEngine(jobs=2), output=tmp_path / "b.jsonl", progress=False)
    assert one.ran == two.ran == 4 and one.skipped == 0
    assert [row_content(r) for r in one.rows] == [row_content(r) for r in two.rows]
    again = run_batch(manifest, LocalEngine(jobs=2), output=tmp_path / "b.jsonl", progress=False)
    assert again.ran == 0 and again.skipped == 4 and again.rows == two.rows


def test_plans_come_back_to_the_manifests_plans_folder(tmp_path):
    path = small_manifest(tmp_path, runs=1)
    path.write_text(path.read_text().replace("[batch]\n", '[batch]\nplans = "out/plans"\n'))
    manifest = load_manifest(path)
    assert manifest.plans == tmp_path / "out" / "plans"
    outcome = run_batch(manifest, LocalEngine(jobs=2), progress=False)
    files = sorted(manifest.plans.iterdir())
    assert [f.name for f in files] == sorted(f"{r.run_id}.json" for r in manifest.runs)
    for row in outcome.rows:
        plan = load_plan(manifest.plans / f"{row['run_id']}.json")
        assert plan.status.value == row["status"] == "task_only"
        assert plan.inputs["scene_sha256"] == row["scene_sha256"]
        assert len(plan.actions) == row["actions"]
    assert all("_plan" not in r for r in read_rows(manifest.output))  # not in the results file
