"""``ltlmanip dfa`` through click's CliRunner and as a real subprocess."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

from ltlmanip.cli.main import cli

ROOT = Path(__file__).resolve().parents[1]


def run(*args: str):
    return CliRunner().invoke(cli, ["dfa", *args])


def test_text_format():
    result = run("--formula", "F (a@x & F b@y) & F c@z")
    assert result.exit_code == 0, result.output
    assert result.output.startswith("states: 6 (|Aφ|")
    assert "propositions: a@x b@y c@z" in result.output
    assert "  0 -> 5  a@x & b@y & c@z" in result.output


def test_json_format():
    result = run("--formula", "a@x U b@y", "--format", "json")
    assert result.exit_code == 0
    doc = json.loads(result.output)
    assert doc["states"] == 2 and doc["propositions"] == ["a@x", "b@y"]
    assert {"from", "to", "guard"} == set(doc["transitions"][0])


def test_dot_format():
    result = run("--formula", "X a@x", "--format", "dot")
    assert result.exit_code == 0 and result.output.startswith("digraph dfa {")


def test_spec_file_with_comments(tmp_path):
    spec = tmp_path / "two.ltl"
    spec.write_text("# both\nF a@x &\n  F b@x  # and b\n")
    result = run(str(spec))
    assert result.exit_code == 0 and "states: 4" in result.output


def test_not_cosafe_exits_2_with_explanation():
    result = run("--formula", "G a@x")
    assert result.exit_code == 2
    assert "'G a@x' is not co-safe" in result.output
    assert "a finite plan cannot witness it" in result.output


@pytest.mark.parametrize(("op", "column"), [("&", 9), ("&&", 10)])
def test_syntax_error_exits_2_with_caret(op, column):
    formula = f"F (a@x {op}"
    result = run("--formula", formula)
    assert result.exit_code == 2
    lines = result.output.splitlines()
    assert lines[0].startswith(f"error: --formula:1:{column}: expected a formula after '{op}'")
    assert lines[1] == "  " + formula and lines[2] == "  " + " " * (column - 1) + "^"


@pytest.mark.parametrize("args", [[], ["x.ltl", "--formula", "F a@x"]])
def test_exactly_one_source(args):
    result = run(*args)
    assert result.exit_code == 2 and "exactly one of SPEC" in result.output


def test_missing_spec_file(tmp_path):
    result = run(str(tmp_path / "none.ltl"))
    assert result.exit_code == 2 and "spec file not found" in result.output


def test_scene_names_are_checked():
    scene = str(ROOT / "scenes" / "serving.toml")
    ok = run("--formula", "F can@trash", "--scene", scene)
    assert ok.exit_code == 0, ok.output
    bad = run("--formula", "F can@trsh", "--scene", scene)
    assert bad.exit_code == 2
    assert "unknown label 'trsh' (did you mean 'trash'?); valid labels: cus1, cus2, trash" in (
        bad.output
    )


def test_subprocess_exit_codes():
    def proc(*args):
        return subprocess.run(
            [sys.executable, "-m", "ltlmanip", "dfa", *args],
            capture_output=True,
            text=True,
            timeout=60,
        )

    ok = proc("--formula", "F a@x", "--format", "json")
    assert ok.returncode == 0 and json.loads(ok.stdout)["states"] == 2
    bad = proc("--formula", "F (a@x &")
    assert bad.returncode == 2
    assert bad.stderr.splitlines()[2] == "  " + " " * 8 + "^"
    assert "Traceback" not in bad.stderr
    g = proc("--formula", "G a@x")
    assert g.returncode == 2 and "not co-safe" in g.stderr


@pytest.mark.parametrize(
    ("spot", "canonical"),
    [
        ("F a@x && X b@x", "F a@x & X b@x"),
        ("[]!c@x => <>(a@x /\\ X[!] b@x) || 0", "G !c@x -> F (a@x & X b@x) | false"),
        ("FXa@x", "F X a@x"),
    ],
)
def test_spot_spellings_give_the_canonical_dfa(spot, canonical):
    result, expected = run("--formula", spot), run("--formula", canonical)
    assert result.exit_code == 0, result.output
    assert result.output == expected.output


def test_strong_release_is_co_safe():
    result = run("--formula", "a@x M b@y", "--format", "json")
    assert result.exit_code == 0, result.output
    doc = json.loads(result.output)
    expected = json.loads(run("--formula", "b@y U (a@x & b@y)", "--format", "json").output)
    assert doc["transitions"] == expected["transitions"] and doc["states"] == 2
    assert doc["formula"] == "b@y U (a@x & b@y)"


def test_release_with_false_is_refused_like_globally():
    result = run("--formula", "F a@x & false R b@y")
    assert result.exit_code == 2
    assert "--formula:1:15: 'false R b@y' is not co-safe ('false R ψ' is 'G ψ'" in result.output
    assert "a finite plan cannot witness it" in result.output


DEEP = "F(" * 10_000 + "can@trash" + ")" * 10_000
WIDE = " & ".join(["F can@trash"] * 10_000)


@pytest.mark.parametrize("text", [DEEP, WIDE, "(" * 10_000 + "can@trash" + ")" * 10_000])
def test_specs_generated_by_programs_do_not_hit_the_recursion_limit(tmp_path, text):
    """Nesting 10,000 deep and 10,000 conjuncts, through the real CLI (subprocess)."""
    spec = tmp_path / "big.ltl"
    spec.write_text(text + "\n")
    for argv in (["dfa", str(spec)], ["check", str(ROOT / "scenes/serving.toml"), str(spec)]):
        proc = subprocess.run(
            [sys.executable, "-m", "ltlmanip.cli.main", *argv],
            capture_output=True,
            text=True,
            check=False,
        )
        assert proc.returncode == 0, proc.stderr
        assert "2 (|Aφ|" in proc.stdout or "|Aφ| = 2 DFA states" in proc.stdout


def test_deep_chain_of_distinct_eventualities():
    text = "F(" + " & F(".join(f"a{i}@x" for i in range(1, 31)) + ")" * 30
    result = run("--formula", text)
    assert result.exit_code == 0, result.output
    assert result.output.startswith("states: 31 (|Aφ|")


def test_size_budget_stops_with_the_memory_exit_code():
    spec = " & ".join(f"F o{i}@b{i}" for i in range(1, 17))  # 2^16 minimal states
    result = run("--formula", spec)
    assert result.exit_code == 7
    assert "size budget" in result.output and "--max-size" in result.output
    assert "Traceback" not in result.output
    small = run("--formula", "F a@x & F b@x", "--max-size", "10")
    assert small.exit_code == 7 and "4 states with 9 guard cubes" in small.output
    assert run("--formula", "F a@x & F b@x", "--max-size", "13").exit_code == 0
