"""The Dask engine on a real cluster: `dask scheduler` and `dask worker` processes on 127.0.0.1.

The workers run in folders of their own and never see the client's files:
the runs' inputs travel with the tasks. Workers, the client and the
scheduler are SIGKILLed mid-batch at states they report.
"""

from __future__ import annotations

import contextlib
import json
import os
import signal
import subprocess
import sys
import threading
from pathlib import Path

import pytest
from _batch_fixtures import mesh_problem, small_problem, write_manifest, write_scene
from _dask_cluster import LIMIT, Cluster, children_in, wait_for

from ltlmanip.batch import DaskEngine, LocalEngine, load_manifest, read_rows, row_content, run_batch
from ltlmanip.errors import EXIT_CLUSTER_LOST, InputError

ROOT = Path(__file__).resolve().parents[1]

MANIFEST = """
[batch]
output = "local.jsonl"
time_limit = 60

[[sweep]]
name = "small"
scenes = ["small.toml", "wide.toml"]
specs = "serve.ltl"
abstractions = ["manip", "naive"]
task_only = true
runs = {runs}

[[sweep]]
name = "mesh"
scenes = "scenes/meshbot.toml"
specs = "carry.ltl"
"""


def _problems(folder: Path, runs: int = 1, mesh: bool = True) -> Path:
    """Task-only runs of two small scenes x both abstractions, and with ``mesh`` instead of the
    second scene one full run of the mesh robot."""
    small_problem(folder)
    body = MANIFEST.format(runs=runs)
    if mesh:
        mesh_problem(folder)
        return write_manifest(folder, body.replace('["small.toml", "wide.toml"]', '"small.toml"'))
    write_scene(folder, "wide", 2, 5)
    return write_manifest(folder, body[: body.index('[[sweep]]\nname = "mesh"')])


@pytest.fixture
def cluster(tmp_path):
    made = []

    def make(**kwargs) -> Cluster:
        made.append(Cluster(tmp_path / "cluster", **kwargs))
        return made[-1]

    yield make
    for c in made:
        c.close()


def _client(manifest: Path, address: str, out: Path, cwd: Path, *more: str) -> subprocess.Popen:
    cmd = [sys.executable, "-m", "ltlmanip", "batch", str(manifest), "--engine", "dask"]
    cmd += ["--address", address, "-o", str(out), "--no-progress", *more]
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.Popen(cmd, cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE)


def _finish(proc: subprocess.Popen) -> tuple[int, str]:
    _, err = proc.communicate(timeout=LIMIT)
    return proc.returncode, err.decode()


def _ids(manifest: Path) -> list[str]:
    return sorted(r.run_id for r in load_manifest(manifest).runs)


def _lines(path: Path) -> int:
    return path.read_text().count("\n") if path.exists() else 0


@pytest.mark.slow
def test_workers_without_the_files_give_the_local_engine_rows(tmp_path, cluster, monkeypatch):
    monkeypatch.setenv("LTLMANIP_CACHE_DIR", str(tmp_path / "cache"))  # the mesh run's
    client_dir = tmp_path / "client"
    client_dir.mkdir()
    manifest = _problems(client_dir)
    manifest.write_text(manifest.read_text().replace("[batch]\n", '[batch]\nplans = "plans"\n'))
    c = cluster()
    out = tmp_path / "dask.jsonl"
    proc = _client(manifest, c.address, out, client_dir)
    local = run_batch(load_manifest(manifest), LocalEngine(jobs=2), progress=False)  # meanwhile
    assert {r["status"] for r in local.rows} == {"task_only", "unsatisfiable"}
    assert "no IK solution" in local.rows[-1]["error"]  # the mesh robot was loaded
    n = len(local.rows)
    wait_for(lambda: len(c.run_keys()) == n, "all runs submitted")  # no worker yet: none ran
    client_dir.rename(tmp_path / "gone")  # the files exist nowhere under their names now
    gone = tmp_path / "gone" / "plans"
    homes = c.add_workers("a", "b")
    code, err = _finish(proc)
    assert code == 0, err
    rows = {r["run_id"]: r for r in read_rows(out)}
    assert len(rows) == n
    assert [row_content(rows[r["run_id"]]) for r in local.rows] == [
        row_content(r) for r in local.rows
    ]
    assert all(r["attempts"] == 1 and r["worker_losses"] == [] for r in rows.values())
    plans = sorted((client_dir / "plans").iterdir())  # written by the client, from bytes
    assert [p.name for p in plans] == sorted(f"{i}.json" for i, r in rows.items() if "actions" in r)
    for plan in plans:
        here, there = json.loads(plan.read_text()), json.loads((gone / plan.name).read_text())
        assert here["inputs"]["scene"].startswith(str(client_dir))  # the client's paths
        for key in ("status", "inputs", "options", "actions", "word", "dfa_run"):
            assert here[key] == there[key]
    for home in homes:  # each run's private folder is gone with it
        assert not [p for p in home.iterdir() if p.name.startswith("ltlmanip-run-")]


class _Batch(threading.Thread):
    def __init__(self, manifest: Path, address: str, out: Path):
        super().__init__(daemon=True)
        self.args, self.error = (load_manifest(manifest), DaskEngine(address)), None
        self.out = out

    def run(self) -> None:
        try:
            run_batch(*self.args, output=self.out, progress=False)
        except BaseException as err:  # reported by the test
            self.error = err


def _in_thread(manifest: Path, address: str, out: Path) -> _Batch:
    batch = _Batch(manifest, address, out)
    batch.start()
    return batch


def _catch_running(home: Path) -> tuple[int, str]:
    """A run on the worker living in ``home``, stopped before it could finish: (pid, run id)."""

    def stopped():
        for pid, folder in children_in(home).items():
            os.kill(pid, signal.SIGSTOP)
            if not (folder / "row.json").exists():  # it cannot finish now
                return pid, json.loads((folder / "spec.json").read_text())["run_id"]
            os.kill(pid, signal.SIGCONT)
        return None

    return wait_for(stopped, "a run caught running", poll=0.002)


@pytest.mark.slow
@pytest.mark.parametrize("allowed_failures", [3, 0])
def test_a_worker_killed_mid_run(tmp_path, cluster, allowed_failures):
    manifest = _problems(tmp_path, runs=1, mesh=False)
    c = cluster(allowed_failures=allowed_failures)
    out = tmp_path / "dask.jsonl"
    batch = _in_thread(manifest, c.address, out)  # this test is about the worker: the client
    home_a, _ = c.add_workers("a", "b")  # is this process (the CLI's start-up is tested above)
    stopped, victim = _catch_running(home_a)
    lost = c.worker_names()["a"]
    c.kill(c.workers["a"])
    with contextlib.suppress(ProcessLookupError):  # had it been stopped before it asked to die
        os.kill(stopped, signal.SIGCONT)  # with its parent, it now sees the parent gone and exits
    batch.join(timeout=LIMIT)
    assert not batch.is_alive() and batch.error is None, batch.error
    rows = read_rows(out)
    assert sorted(r["run_id"] for r in rows) == _ids(manifest)
    row = next(r for r in rows if r["run_id"] == victim)
    if allowed_failures:  # run again elsewhere, and not a failure of the run
        assert row["status"] == "task_only" and row["attempts"] == 2
        assert row["worker_losses"] == [lost] and row["host"]
    else:  # the scheduler blames the run for its worker's death
        assert row["status"] == "crash" and row["attempts"] == 1 and row["worker_losses"] == [lost]
        assert "its Dask worker died each of the 1 times it ran this run" in row["error"]
    others = [r for r in rows if r["run_id"] != victim]
    assert all(r["status"] == "task_only" and r["attempts"] == 1 for r in others)
    # the killed worker's run folder stays until the next run on that machine sweeps it
    assert [p for p in home_a.iterdir() if p.name.startswith("ltlmanip-run-")]


@pytest.mark.slow
def test_client_killed_half_way_then_rerun_finishes_the_rest(tmp_path, cluster):
    manifest = _problems(tmp_path, runs=1, mesh=False)
    c = cluster()
    out = tmp_path / "dask.jsonl"
    proc = _client(manifest, c.address, out, tmp_path)
    c.add_workers("a", "b")
    wait_for(lambda: _lines(out) >= 1 or proc.poll() is not None, "a row")
    assert proc.poll() is None, "the batch ended before it could be killed"
    proc.kill()
    proc.wait(timeout=LIMIT)
    before = read_rows(out)
    assert 1 <= len(before) < 4
    # the same batch again (in this process: the CLI client's start-up is timed once above)
    again = run_batch(load_manifest(manifest), DaskEngine(c.address), output=out, progress=False)
    assert (again.skipped, again.ran) == (len(before), 4 - len(before))
    rows = read_rows(out)
    assert sorted(r["run_id"] for r in rows) == _ids(manifest)
    assert rows[: len(before)] == before


@pytest.mark.slow
def test_scheduler_killed_mid_batch_is_a_clear_error_and_rows_are_kept(tmp_path, cluster):
    manifest = _problems(tmp_path, runs=1, mesh=False)
    c = cluster()
    out = tmp_path / "dask.jsonl"
    proc = _client(manifest, c.address, out, tmp_path, "--connect-timeout", "1")
    c.add_workers("a")
    wait_for(lambda: _lines(out) >= 1 or proc.poll() is not None, "a row")
    c.kill(c.scheduler)
    code, err = _finish(proc)
    assert code == EXIT_CLUSTER_LOST == 8, err
    assert f"error: lost the Dask scheduler at {c.address} mid-batch" in err
    assert "Traceback" not in err, err
    rows = read_rows(out)
    assert 1 <= len(rows) < 4 and len({r["run_id"] for r in rows}) == len(rows)


def test_unreachable_scheduler_is_a_clear_input_error(tmp_path):
    small_problem(tmp_path)
    body = MANIFEST.format(runs=1).replace('"wide.toml"', '"small.toml"')
    path = write_manifest(tmp_path, body[: body.index('[[sweep]]\nname = "mesh"')])
    engine = DaskEngine("tcp://127.0.0.1:9", connect_timeout=0.5)
    with pytest.raises(InputError, match=r"cannot reach the Dask scheduler at tcp://127.0.0.1:9"):
        run_batch(load_manifest(path), engine, output=tmp_path / "x.jsonl", progress=False)
    assert read_rows(tmp_path / "x.jsonl") == []
