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


def _exit_constants() -> set[int]:
    """The values of every ``EXIT_*`` integer constant in ``ltlmanip.errors``."""
    return {
        value
        for name, value in vars(errors).items()
        if name.startswith("EXIT_") and isinstance(value, int)
    }


def test_the_exit_code_table_holds_every_exit_constant() -> None:
    assert set(errors.EXIT_CODES) == _exit_constants()
    assert errors.exit_code_summary().startswith("0 ok, 1 internal error, 2 bad input, ")
    codes = {cls.exit_code for cls in _error_classes(errors.LtlManipError)}
    assert codes <= set(errors.EXIT_CODES), codes - set(errors.EXIT_CODES)


def _error_classes(base: type) -> list[type]:
    return [base, *(c for sub in base.__subclasses__() for c in _error_classes(sub))]


def test_help_names_every_exit_code_as_the_table_does() -> None:
    out = CliRunner().invoke(cli, ["--help"]).output
    text = " ".join(out.split())
    line = text[text.index("Exit codes:") : text.index("Options:")]
    assert f"Exit codes: {errors.exit_code_summary()} (docs/exit-codes.md)." in line


def test_readme_sentence_names_every_exit_code_as_the_table_does() -> None:
    readme = " ".join((ROOT / "README.md").read_text().split())
    sentence = readme[readme.index("exits with a documented code") :][:400]
    assert f"code: {errors.exit_code_summary()} (" in sentence


def test_docs_table_has_one_row_per_exit_code_with_the_table_s_words() -> None:
    table = (ROOT / "docs" / "exit-codes.md").read_text()
    rows = dict(re.findall(r"^\| *(\d+) *\| \*\*([^*]+)\*\*", table, re.M))
    assert {int(code): words for code, words in rows.items()} == errors.EXIT_CODES
    numbered = re.findall(r"^\| *(\d+) *\|", table, re.M)
    assert len(numbered) == len(errors.EXIT_CODES), numbered


def test_help_lists_every_command_without_importing_any() -> None:
    modules = sorted({target.split(":")[0] for target, _ in COMMANDS.values()})
    code = (
        "import sys\n"
        "from ltlmanip.cli.main import cli\n"
        "try:\n"
        "    cli.main(['--help'], standalone_mode=False)\n"
        "finally:\n"
        f"    print(sorted(m for m in {modules!r} if m in sys.modules))\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout
    assert out.strip().splitlines()[-1] == "[]"
    for name, (_, summary) in COMMANDS.items():
        assert f"  {name} " in out and summary in " ".join(out.split())


HEAVY = ("numpy", "scipy", "numba", "ompl", "fcl", "trimesh", "yourdfpy", "toppra", "viser")
"""Packages whose import costs a noticeable share of a short run (docs/benchmarks.md)."""


def test_help_imports_none_of_the_heavy_packages() -> None:
    code = (
        "import sys\n"
        "from ltlmanip.cli.main import cli\n"
        "try:\n"
        "    cli.main(['--help'], standalone_mode=False)\n"
        "finally:\n"
        f"    print(sorted(m for m in {HEAVY!r} if m in sys.modules))\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout
    assert out.strip().splitlines()[-1] == "[]"


def test_the_console_entry_ends_with_the_exit_code_and_flushed_output(tmp_path) -> None:
    # main() ends the process itself (atexit handlers run, the interpreter's teardown is
    # skipped): what it printed and its exit code must still come out, and atexit still runs
    code = (
        "import atexit, sys\n"
        "atexit.register(lambda: print('atexit ran', flush=True))\n"
        "sys.argv = ['ltlmanip', *sys.argv[1:]]\n"
        "from ltlmanip.cli.main import main\n"
        "main()\n"
    )
    ok = subprocess.run([sys.executable, "-c", code, "--version"], capture_output=True, text=True)
    assert ok.returncode == 0 and "ltlmanip" in ok.stdout and "atexit ran" in ok.stdout
    bad = subprocess.run(
        [sys.executable, "-c", code, "dfa", str(tmp_path / "missing.ltl")],
        capture_output=True,
        text=True,
    )
    assert bad.returncode == errors.EXIT_BAD_INPUT and "missing.ltl" in bad.stderr


def test_every_command_entry_is_a_click_command() -> None:
    group_ctx = click.Context(cli)
    for name in COMMANDS:
        command = cli.get_command(group_ctx, name)
        assert isinstance(command, click.Command), name
        assert command.name == name
