"""``ltlmanip batch`` via click's CliRunner: run, resume, summaries, plots, --fail-on, errors."""

from __future__ import annotations

import csv
import json

import pytest
from _batch_fixtures import small_manifest, write_spec
from click.testing import CliRunner

from ltlmanip.batch import load_manifest, read_rows
from ltlmanip.cli.main import cli


@pytest.fixture
def manifest(tmp_path):
    return small_manifest(tmp_path)


def _invoke(*args):
    return CliRunner().invoke(cli, ["batch", *map(str, args)])


@pytest.mark.slow
def test_run_summarise_resume_and_write_every_format(tmp_path, manifest):
    outs = [tmp_path / f"s.{ext}" for ext in ("csv", "json", "md", "txt")]
    extra = [a for p in outs for a in ("--summary-out", p)]
    result = _invoke(manifest, "-j", "2", "--no-progress", *extra)
    assert result.exit_code == 0, result.output
    assert "ran 4, skipped 0 already done" in result.output
    rows = read_rows(tmp_path / "res.jsonl")
    assert sorted(r["run_id"] for r in rows) == sorted(
        r.run_id for r in load_manifest(manifest).runs
    )
    assert len(list(csv.DictReader(outs[0].open()))) == 2
    assert [g["key"]["abstraction"] for g in json.loads(outs[1].read_text())["groups"]] == [
        "manip",
        "naive",
    ]
    assert outs[2].read_text().startswith("| sweep |")
    assert "task_only=2" in outs[3].read_text()
    again = _invoke(manifest, "--no-progress")
    assert again.exit_code == 0 and "ran 0, skipped 4 already done" in again.output
    assert len(read_rows(tmp_path / "res.jsonl")) == 4
    summary = _invoke("--summary", tmp_path / "res.jsonl", "--format", "csv")
    assert summary.exit_code == 0
    assert summary.output.splitlines()[0].startswith("sweep,scene,spec,abstraction")
    png = tmp_path / "scaling.png"  # matplotlib is in the 'test' extra
    plotted = _invoke("--summary", tmp_path / "res.jsonl", "--plot", png)
    assert plotted.exit_code == 0, plotted.output
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    restart = _invoke(manifest, "--restart", "--no-progress", "-o", tmp_path / "res.jsonl")
    assert "ran 4, skipped 0" in restart.output and len(read_rows(tmp_path / "res.jsonl")) == 4


def test_plain_progress_lines_have_counts_elapsed_and_eta(tmp_path):
    result = _invoke(small_manifest(tmp_path, runs=1))
    lines = [line for line in result.output.splitlines() if line.startswith("[")]
    assert [line.split("]")[0] for line in lines] == ["[1/2", "[2/2"]
    assert all("elapsed" in line and "eta" in line for line in lines)
    assert "task_only=2" in lines[-1] and lines[-1].endswith("eta 00:00")


def test_dry_run_lists_runs_without_running(tmp_path, manifest):
    result = _invoke(manifest, "--dry-run")
    assert result.exit_code == 0
    assert result.output.count("  todo  ") == 4 and "4 runs, 0 done" in result.output
    assert not (tmp_path / "res.jsonl").exists()


@pytest.mark.slow
def test_fail_on_error_exits_6_and_names_the_run(tmp_path):
    write_spec(tmp_path, "bad", "F ghost@cus1")
    path = small_manifest(tmp_path, runs=1, specs='["serve.ltl", "bad.ltl"]')
    ok = _invoke(path, "--no-progress")
    assert ok.exit_code == 0 and "error=1" in ok.output
    failed = _invoke("--summary", tmp_path / "res.jsonl", "--fail-on", "error")
    assert failed.exit_code == 6
    assert "batch failed (2 findings)" in failed.output and "ghost" in failed.output
    assert _invoke("--summary", tmp_path / "res.jsonl", "--fail-on", "timeout").exit_code == 0


@pytest.mark.slow
def test_fail_on_regression_against_a_baseline(tmp_path, manifest):
    assert _invoke(manifest, "--no-progress").exit_code == 0
    results = tmp_path / "res.jsonl"
    base = tmp_path / "base.json"
    base.write_text(_invoke("--summary", results, "--format", "json").output)
    same = _invoke("--summary", results, "--fail-on", "regression", "--baseline", base)
    assert same.exit_code == 0, same.output
    doc = json.loads(base.read_text())
    doc["groups"][0]["metrics"]["generated"]["mean"] /= 2  # the baseline was twice as good
    base.write_text(json.dumps(doc))
    worse = _invoke("--summary", results, "--fail-on", "regression", "--baseline", base)
    assert worse.exit_code == 6
    assert "regression: small (manip, astar): generated mean" in worse.output
    loose = ["--fail-on", "regression", "--baseline", base, "--ratio", "2.5"]
    assert _invoke("--summary", results, *loose).exit_code == 0


@pytest.mark.parametrize(
    ("args", "message"),
    [
        ([], "give either a MANIFEST"),
        (["--fail-on", "regression", "--summary", "x.jsonl"], "needs --baseline"),
        (["--address", "tcp://127.0.0.1:1", "m.toml"], "--address is for --engine dask"),
        (["nope.toml"], "nope.toml: no such manifest file"),
        (["--summary", "nope.jsonl"], "nope.jsonl: no such results file"),
    ],
)
def test_bad_usage_is_exit_2_with_a_message(tmp_path, monkeypatch, args, message):
    monkeypatch.chdir(tmp_path)
    result = _invoke(*args)
    assert result.exit_code == 2
    assert message in result.output
