"""The group's --help, the README and docs/exit-codes.md name every exit code."""

from __future__ import annotations

import re
from pathlib import Path

from click.testing import CliRunner

from ltlmanip import errors
from ltlmanip.cli.main import cli

ROOT = Path(__file__).resolve().parent.parent


def _codes() -> set[int]:
    return {value for name, value in vars(errors).items() if name.startswith("EXIT_")}


def test_help_names_every_exit_code_once() -> None:
    out = CliRunner().invoke(cli, ["--help"]).output
    text = " ".join(out.split())
    line = text[text.index("Exit codes:") : text.index("Options:")]
    assert {int(n) for n in re.findall(r"\b(\d+) [a-zA-Z]", line)} == _codes()
    assert "7 search memory budget reached" in line
    assert "8 Dask cluster lost" in line


def test_exit_code_table_and_readme_agree_with_errors() -> None:
    table = (ROOT / "docs" / "exit-codes.md").read_text()
    assert {int(n) for n in re.findall(r"^\| *(\d+) *\|", table, re.M)} == _codes()
    readme = " ".join((ROOT / "README.md").read_text().split())
    sentence = readme[readme.index("exits with a documented code") :][:400]
    named = {int(n) for n in re.findall(r"\b(\d+) [a-zA-Z]", sentence)}
    assert named == _codes()
