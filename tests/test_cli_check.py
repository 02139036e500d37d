"""``ltlmanip check SCENE [SPEC]``."""

from __future__ import annotations

from pathlib import Path

from click.testing import CliRunner

from ltlmanip.cli.main import cli
from ltlmanip.errors import EXIT_BAD_INPUT

ROOT = Path(__file__).resolve().parent.parent


def test_scene_summary():
    result = CliRunner().invoke(cli, ["check", str(ROOT / "scenes" / "serving.toml")])
    assert result.exit_code == 0, result.output
    out = result.output
    assert "objects (3): can@T4, snack@T5, tipjar@T6" in out
    assert "T3       labels: trash" in out
    assert "robot starts at I" in out
    assert "reachable manip abstraction: about 2,730 nodes" in out  # 13 * P(7, 3)
    assert "reachable naive abstraction: about 1,261 nodes" in out  # 6 * P(7, 3) + 1
    assert "|Aφ|" not in out


def test_with_spec_prints_the_dfa_size():
    args = ["check", str(ROOT / "scenes" / "bar_k4.toml"), str(ROOT / "specs" / "bar_phi3_k4.ltl")]
    result = CliRunner().invoke(cli, args)
    assert result.exit_code == 0, result.output
    assert "|Aφ| = 16 DFA states" in result.output


def test_bad_scene_is_exit_2_with_key_path(tmp_path):
    text = (
        (ROOT / "scenes" / "serving.toml").read_text().replace('initial = "T4"', 'initial = "T44"')
    )
    text = text.replace('"robots/panda.urdf"', f'"{ROOT / "scenes" / "robots" / "panda.urdf"}"')
    bad = tmp_path / "bad.toml"
    bad.write_text(text)
    result = CliRunner().invoke(cli, ["check", str(bad)])
    assert result.exit_code == EXIT_BAD_INPUT
    assert "objects[0].initial: unknown location 'T44'" in result.output
    assert "Traceback" not in result.output


def test_spec_with_unknown_label(tmp_path):
    spec = tmp_path / "s.ltl"
    spec.write_text("F can@trsh\n")
    result = CliRunner().invoke(cli, ["check", str(ROOT / "scenes" / "serving.toml"), str(spec)])
    assert result.exit_code == EXIT_BAD_INPUT and "trash" in result.output
