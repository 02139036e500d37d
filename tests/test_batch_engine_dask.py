"""The Dask engine on a real local cluster (scheduler + worker processes on 127.0.0.1)."""

from __future__ import annotations

import distributed  # in the 'test' extra: a missing install fails, not skips
import pytest
from _batch_fixtures import small_problem, write_manifest, write_scene
from click.testing import CliRunner

from ltlmanip.batch import DaskEngine, LocalEngine, load_manifest, read_rows, row_content, run_batch
from ltlmanip.cli.main import cli
from ltlmanip.errors import InputError

MANIFEST = """
[batch]
output = "local.jsonl"
task_only = true
time_limit = 60

[[sweep]]
name = "small"
scenes = ["small.toml", "wide.toml"]
specs = "serve.ltl"
abstractions = ["manip", "naive"]
seeds = [0, 1]
"""


@pytest.fixture(scope="module")
def cluster():
    with distributed.LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        dashboard_address=None,
    ) as c:
        yield c


@pytest.mark.slow
def test_dask_results_equal_local_results_in_content(tmp_path, cluster):
    assert cluster.scheduler_address.startswith("tcp://127.0.0.1:")
    small_problem(tmp_path)
    write_scene(tmp_path, "wide", 2, 5)
    path = write_manifest(tmp_path, MANIFEST)
    manifest = load_manifest(path)
    local = run_batch(manifest, LocalEngine(jobs=2), progress=False)
    out = tmp_path / "dask.jsonl"
    args = ["batch", str(path), "--engine", "dask", "--address", cluster.scheduler_address]
    result = CliRunner().invoke(cli, [*args, "-o", str(out), "--no-progress"])
    assert result.exit_code == 0, result.output
    dask_rows = {r["run_id"]: r for r in read_rows(out)}
    assert len(dask_rows) == len(manifest.runs) == 8
    assert [row_content(dask_rows[r["run_id"]]) for r in local.rows] == [
        row_content(r) for r in local.rows
    ]
    assert all(r["status"] == "task_only" for r in dask_rows.values())
    again = CliRunner().invoke(cli, [*args, "-o", str(out), "--no-progress"])
    assert again.exit_code == 0 and "ran 0, skipped 8" in again.output
    assert len(read_rows(out)) == 8


def test_unreachable_scheduler_is_a_clear_input_error(tmp_path):
    small_problem(tmp_path)
    path = write_manifest(tmp_path, MANIFEST.replace('"wide.toml"', '"small.toml"'))
    engine = DaskEngine("tcp://127.0.0.1:9", connect_timeout=0.5)
    with pytest.raises(InputError, match=r"cannot reach the Dask scheduler at tcp://127.0.0.1:9"):
        run_batch(load_manifest(path), engine, output=tmp_path / "x.jsonl", progress=False)
    assert read_rows(tmp_path / "x.jsonl") == []
