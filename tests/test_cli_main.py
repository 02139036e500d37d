"""The group: its --help (every command, no command imported), and every exit code named in
--help, the README and docs/exit-codes.md."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import click
from click.testing import CliRunner

from ltlmanip import errors
from ltlmanip.cli.main import COMMANDS, cli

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


def test_help_lists_every_command_without_importing_any() -> None:
    code = (
        "import sys\n"
        "from ltlmanip.cli.main import cli\n"
        "try:\n"
        "    cli.main(['--help'], standalone_mode=False)\n"
        "finally:\n"
        "    print(sorted(m for m in sys.modules if m.startswith('ltlmanip.cli._')))\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout
    assert out.strip().splitlines()[-1] == "[]"
    for name, (_, summary) in COMMANDS.items():
        assert f"  {name} " in out and summary in " ".join(out.split())


def test_every_command_entry_is_a_click_command() -> None:
    group_ctx = click.Context(cli)
    for name in COMMANDS:
        command = cli.get_command(group_ctx, name)
        assert isinstance(command, click.Command), name
        assert command.name == name
