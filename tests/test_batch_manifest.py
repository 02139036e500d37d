"""Manifest loading: expansion, stable ids, and errors that name file, key and valid values."""

from __future__ import annotations

import pytest
from _batch_fixtures import small_problem, write_manifest, write_scene

from ltlmanip.api import PlanOptions
from ltlmanip.batch import load_manifest, run_id
from ltlmanip.errors import ManifestError


@pytest.fixture
def problem(tmp_path):
    return small_problem(tmp_path)


def _manifest(tmp_path, body):
    return write_manifest(tmp_path, body)


def test_cartesian_expansion_counts_and_inherits_defaults(tmp_path, problem):
    write_scene(tmp_path, "other", 2, 5)
    path = _manifest(
        tmp_path,
        """
[batch]
output = "out/res.jsonl"
runs = 3
task_only = true
time_limit = 30

[[sweep]]
name = "a"
scenes = ["small.toml", "other.toml"]
specs = "serve.ltl"
abstractions = ["manip", "naive"]

[[sweep]]
name = "b"
scenes = "small.toml"
specs = "serve.ltl"
seeds = [7, 9]
time_limit = 5
""",
    )
    m = load_manifest(path)
    assert m.output == (tmp_path / "out" / "res.jsonl").resolve()
    a = [r for r in m.runs if r.sweep == "a"]
    b = [r for r in m.runs if r.sweep == "b"]
    assert len(a) == 2 * 2 * 3
    assert {(r.scene, r.abstraction, r.seed) for r in a} == {
        (s, ab, seed)
        for s in ("small.toml", "other.toml")
        for ab in ("manip", "naive")
        for seed in range(3)
    }
    assert [r.seed for r in b] == [7, 9]
    assert all(r.task_only and r.time_limit == 5.0 for r in b)
    assert all(r.time_limit == 30.0 and r.planner is None for r in a)
    assert all(r.search == PlanOptions.search and r.abstraction in ("manip", "naive") for r in a)
    assert all(r.scene_path == str((tmp_path / r.scene).resolve()) for r in m.runs)
    assert len({r.run_id for r in m.runs}) == len(m.runs)


def test_run_ids_are_stable_and_independent_of_location_and_sweep_name(tmp_path, problem):
    body = '[[sweep]]\nname = "{n}"\nscenes = "small.toml"\nspecs = "serve.ltl"\nruns = 2\n'
    first = load_manifest(_manifest(tmp_path, body.format(n="x")))
    again = load_manifest(_manifest(tmp_path, body.format(n="renamed")))
    assert [r.run_id for r in first.runs] == [r.run_id for r in again.runs]
    other = tmp_path / "elsewhere"
    other.mkdir()
    small_problem(other)
    moved = load_manifest(write_manifest(other, body.format(n="x")))
    assert [r.run_id for r in moved.runs] == [r.run_id for r in first.runs]
    inputs = {k: getattr(first.runs[0], k) for k in ("scene", "spec", "abstraction", "search")}
    inputs |= {"planner": None, "seed": 0, "task_only": False}
    inputs |= {"time_limit": None, "query_time": None}
    assert first.runs[0].run_id == run_id(inputs)
    assert first.runs[0].run_id != first.runs[1].run_id


def test_duplicate_runs_across_sweeps_are_expanded_once(tmp_path, problem):
    sweep = '[[sweep]]\nscenes = "small.toml"\nspecs = "serve.ltl"\nruns = 2\n'
    m = load_manifest(_manifest(tmp_path, sweep + sweep))
    assert len(m.runs) == 2
    assert {r.sweep for r in m.runs} == {"sweep0"}


@pytest.mark.parametrize(
    ("body", "expected"),
    [
        ("[[sweep]]\nscenes = 'small.toml'\nspecs = 'serve.ltl'\nabstractions = ['manipp']\n",
         ["sweep[0].abstractions[0]", "did you mean 'manip'", "manip, naive"]),
        ("[[sweep]]\nscenes = 'small.toml'\nspecs = 'serve.ltl'\nsearches = ['dijkstr']\n",
         ["sweep[0].searches[0]", "unknown search 'dijkstr'", "dijkstra"]),
        ("[[sweep]]\nscenes = 'nope.toml'\nspecs = 'serve.ltl'\n",
         ["sweep[0].scenes", "no such file 'nope.toml'"]),
        ("[[sweep]]\nscene = 'small.toml'\nspecs = 'serve.ltl'\n",
         ["sweep[0].scene", "did you mean 'scenes'", "valid keys:"]),
        ("[[sweep]]\nspecs = 'serve.ltl'\n", ["sweep[0].scenes", "missing"]),
        ("[[sweep]]\nscenes = 'small.toml'\nspecs = 'serve.ltl'\nruns = 0\n",
         ["sweep[0].runs", "integer >= 1"]),
        ("[[sweep]]\nscenes = 'small.toml'\nspecs = 'serve.ltl'\nseeds = [1, -2]\n",
         ["sweep[0].seeds", "integers >= 0"]),
        ("[[sweep]]\nscenes = 'small.toml'\nspecs = 'serve.ltl'\nseeds = [1]\nruns = 2\n",
         ["sweep[0]", "not both"]),
        ("[[sweep]]\nscenes = 'small.toml'\nspecs = 'serve.ltl'\ntime_limit = 'long'\n",
         ["sweep[0].time_limit", "number of seconds"]),
        ("[[sweep]]\nscenes = 'small.toml'\nspecs = 'serve.ltl'\ntask_only = 1\n",
         ["sweep[0].task_only", "true or false"]),
        ("[batch]\nouput = 'x.jsonl'\n[[sweep]]\nscenes = 'small.toml'\nspecs = 'serve.ltl'\n",
         ["batch.ouput", "did you mean 'output'"]),
        ("[batch]\nruns = 2\n", ["sweep", "at least one [[sweep]]"]),
        ("[batch]\nplans = 3\n[[sweep]]\nscenes = 'small.toml'\nspecs = 'serve.ltl'\n",
         ["batch.plans", "folder path"]),
        ("[batch]\nruns = 2\nseeds = [1]\n[[sweep]]\nscenes = 'small.toml'\nspecs = 'serve.ltl'\n",
         ["batch: give either 'seeds' or 'runs', not both"]),
        ("[[sweep]]\nscenes = [1,\n]\nx = = 2\n", ["invalid TOML", "line 4, column 5"]),
    ],
)  # fmt: skip
def test_errors_name_file_key_and_choices(tmp_path, problem, body, expected):
    path = _manifest(tmp_path, body)
    with pytest.raises(ManifestError) as err:
        load_manifest(path)
    message = str(err.value)
    assert message.startswith(str(path))
    for fragment in expected:
        assert fragment in message


def test_missing_manifest_file(tmp_path):
    with pytest.raises(ManifestError, match="no such manifest file"):
        load_manifest(tmp_path / "absent.toml")


def test_a_manifest_that_is_not_utf8_names_the_byte_and_line(tmp_path):
    path = tmp_path / "m.toml"
    path.write_bytes(b'# runs\nname = "caf\xe9"\n')
    where = r"byte 0xe9 on line 2 \(offset 18\) is not UTF-8 text"
    with pytest.raises(ManifestError, match=rf"m.toml.*{where}; a manifest is a TOML file"):
        load_manifest(path)
