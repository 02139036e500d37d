"""``plan --search wastar --weight W`` and ``--max-memory`` through the real CLI."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from _rearrangement import eventually_spec, rearrangement_scene
from click.testing import CliRunner

from ltlmanip.cli.main import cli
from ltlmanip.errors import EXIT_MEMORY
from ltlmanip.planning import parse_bytes

ROOT = Path(__file__).resolve().parents[1]
SERVING = str(ROOT / "scenes" / "serving.toml")
PHI4 = str(ROOT / "specs" / "serving_phi4.ltl")


def _plan(*args: str):
    return CliRunner().invoke(cli, ["plan", SERVING, PHI4, "--task-only", *args])


def test_bounded_search_names_its_bound_and_stays_within_it():
    exact = _plan()
    bounded = _plan("--search", "wastar", "--weight", "1.25")
    assert exact.exit_code == 0 and bounded.exit_code == 0, bounded.output
    assert "(manip, wastar W=1.25); checked" in bounded.output
    cost = lambda out: float(out.split("cost ")[1].split(";")[0])  # noqa: E731
    assert cost(exact.output) <= cost(bounded.output) <= 1.25 * cost(exact.output)


def test_weight_without_wastar_is_a_usage_error():
    result = _plan("--weight", "2")
    assert result.exit_code == 2 and "--weight needs --search wastar" in result.output


@pytest.mark.parametrize("bad", ["12x", "0", "-1G", "lots"])
def test_bad_memory_sizes_are_usage_errors(bad):
    result = _plan("--max-memory", bad)
    assert result.exit_code == 2 and "--max-memory" in result.output


def test_parse_bytes():
    assert parse_bytes("4G") == parse_bytes("4GiB") == 4 * 1024**3
    assert parse_bytes("512m") == 512 * 1024**2 and parse_bytes("1000") == 1000


def test_a_search_past_its_budget_exits_7_with_the_problem_size(tmp_path):
    """A real process: Dijkstra on the serving table with a 1 MiB budget stops cleanly."""
    proc = subprocess.run(
        [sys.executable, "-m", "ltlmanip.cli.main", "plan", SERVING, PHI4, "--task-only",
         "--search", "dijkstra", "--max-memory", "1M"],
        capture_output=True, text=True, cwd=tmp_path, timeout=120,
    )  # fmt: skip
    assert proc.returncode == EXIT_MEMORY, proc.stderr
    assert "memory budget of 1 MiB" in proc.stderr
    assert "3 objects, 6 locations" in proc.stderr and "Traceback" not in proc.stderr


def test_a_heuristic_past_the_budget_exits_7_before_the_search_starts():
    result = _plan("--max-memory", "100K")
    assert result.exit_code == EXIT_MEMORY, result.output
    assert "astar's heuristic stopped at the search's memory budget of 100 KiB" in result.output
    assert "Traceback" not in result.output


def test_greedy_search_prints_a_lower_bound_below_its_cost():
    exact = _plan()
    greedy = _plan("--search", "gbfs")
    assert greedy.exit_code == 0, greedy.output
    cost = lambda out: float(out.split("cost ")[1].split(";")[0])  # noqa: E731
    bound = float(greedy.output.split("minimum >= ")[1].split(")")[0])
    assert bound <= cost(exact.output) <= cost(greedy.output)
    assert "(manip, gbfs, minimum >= " in greedy.output


def test_help_says_when_to_use_each_search():
    text = CliRunner().invoke(cli, ["plan", "--help"]).output
    assert "gbfs" in text and "satisficing" in text and "wastar" in text


def test_gbfs_plans_a_spec_whose_minimal_dfa_is_too_large(tmp_path):
    """Each of 16 objects eventually on its bin: 2^16 minimal states, stepped lazily; gbfs
    orders by the residual bound with its cycle term and plans (one cycle: the minimum
    4k + 3), with the bound at the start printed: the same, so the guide is proven minimal."""
    scene, spec = tmp_path / "k16.toml", tmp_path / "each16.ltl"
    scene.write_text(rearrangement_scene(16))
    spec.write_text(eventually_spec(16))
    result = CliRunner().invoke(
        cli, ["plan", str(scene), str(spec), "--task-only", "--search", "gbfs"]
    )
    assert result.exit_code == 0, result.output
    last = result.output.splitlines()[-1]
    assert "cost 67;" in last and "(manip, gbfs, minimum >= 67); checked" in last
