"""``ltlmanip export-pddl`` through click's CliRunner."""

from __future__ import annotations

from pathlib import Path

from click.testing import CliRunner

from ltlmanip.cli.main import cli

ROOT = Path(__file__).resolve().parents[1]
SCENE, SPEC = str(ROOT / "scenes" / "serving.toml"), str(ROOT / "specs" / "serving_phi4.ltl")


def test_writes_both_files_and_refuses_to_overwrite(tmp_path):
    out = tmp_path / "pddl"
    first = CliRunner().invoke(cli, ["export-pddl", SCENE, SPEC, "-o", str(out)])
    assert first.exit_code == 0, first.output
    assert (out / "domain.pddl").exists() and (out / "problem.pddl").exists()
    assert "manip abstraction" in first.output
    again = CliRunner().invoke(cli, ["export-pddl", SCENE, SPEC, "-o", str(out)])
    assert again.exit_code == 2 and "--force" in again.output
    naive = CliRunner().invoke(
        cli, ["export-pddl", SCENE, SPEC, "-o", str(out), "--force", "--abstraction", "naive"]
    )
    assert naive.exit_code == 0 and "(:action hold" not in (out / "domain.pddl").read_text()


def test_bad_spec_names_the_problem(tmp_path):
    spec = tmp_path / "bad.ltl"
    spec.write_text("F drink1@cus1\n")
    result = CliRunner().invoke(cli, ["export-pddl", SCENE, str(spec), "-o", str(tmp_path)])
    assert result.exit_code == 2 and "drink1" in result.output
    assert not (tmp_path / "domain.pddl").exists()
