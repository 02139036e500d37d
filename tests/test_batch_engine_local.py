"""The local engine, and a batch really killed half-way then resumed: no lost or duplicate rows,
and the killed batch's run folders swept by the next one."""

from __future__ import annotations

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


def _start_batch(manifest: Path) -> subprocess.Popen:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.Popen(
        [sys.executable, "-m", "ltlmanip", "batch", str(manifest), "-j", "1"],
        cwd=manifest.parent,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


def _wait_for_rows(path: Path, n: int, proc: subprocess.Popen, limit: float = 60.0) -> None:
    end = time.monotonic() + limit
    while time.monotonic() < end:
        if path.exists() and path.read_text().count("\n") >= n:
            return
        assert proc.poll() is None, "the batch ended before it could be interrupted"
        time.sleep(0.02)
    raise AssertionError(f"no {n} rows within {limit} s")


def _workers(folder: Path) -> dict[int, Path]:
    """Live worker processes of the batch in ``folder``: pid -> the row file it will write."""
    found = {}
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            argv = (entry / "cmdline").read_bytes().decode(errors="replace").split("\0")
            state = (entry / "stat").read_text().split(") ")[-1][:1]
            if "ltlmanip.batch._child" not in argv or state == "Z":
                continue
            spec_file, row_file = argv[argv.index("ltlmanip.batch._child") + 1 :][:2]
            if str(folder) in Path(spec_file).read_text():
                found[int(entry.name)] = Path(row_file)
        except OSError:
            continue
    return found


def _rerun_and_check(manifest: Path, before: list[dict]) -> None:
    m = load_manifest(manifest)
    done = subprocess.run(
        [sys.executable, "-m", "ltlmanip", "batch", str(manifest), "-j", "2", "--no-progress"],
        cwd=manifest.parent,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
        capture_output=True,
        text=True,
        timeout=120,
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
    proc = _start_batch(manifest)
    _wait_for_rows(out, 2, proc)
    end = time.monotonic() + 10
    # a worker still starting up (no row file yet), so it cannot finish by itself at once
    while not (running := {p: f for p, f in _workers(tmp_path).items() if not f.exists()}):
        assert time.monotonic() < end, "no worker running to orphan"
        time.sleep(0.005)
    proc.kill()
    proc.communicate(timeout=30)
    before = read_rows(out)
    assert 2 <= len(before) < 8
    end = time.monotonic() + 10
    while _workers(tmp_path) and time.monotonic() < end:
        time.sleep(0.05)
    assert not _workers(tmp_path), "orphaned worker outlived the batch"
    # had the worker survived its parent, it would have finished its run and written its row
    assert not any(f.exists() for f in running.values()), "a worker ran on after the batch died"
    leftovers = [row_file.parent for row_file in running.values()]
    assert all(folder.is_dir() for folder in leftovers)  # the killed batch could not clean up
    _rerun_and_check(manifest, before)
    assert not any(folder.exists() for folder in leftovers)  # swept at the next batch's start


@pytest.mark.slow
def test_sigint_half_way_exits_130_and_rerun_finishes_the_rest(tmp_path):
    manifest = small_manifest(tmp_path, runs=4)
    out = tmp_path / "res.jsonl"
    proc = _start_batch(manifest)
    _wait_for_rows(out, 2, proc)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == 130, err
    assert "interrupted" in err
    before = read_rows(out)
    assert 2 <= len(before) < 8
    _rerun_and_check(manifest, before)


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
