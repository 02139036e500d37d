"""``ltlmanip`` click group.

Commands live one per module in this package and are imported lazily (so
``ltlmanip dfa`` does not pay for importing OMPL or viser). Add a command by
adding its ``"name": "module:function"`` entry to :data:`COMMANDS`.
"""

from __future__ import annotations

import importlib
import logging
import os
import sys

import click

from ltlmanip import __version__
from ltlmanip.errors import EXIT_INTERNAL, EXIT_INTERRUPTED, LtlManipError

COMMANDS: dict[str, str] = {
    "dfa": "ltlmanip.cli._dfa:dfa",
    "export-pddl": "ltlmanip.cli._export_pddl:export_pddl_command",
    "validate": "ltlmanip.cli._validate:validate",
    "view": "ltlmanip.cli._view:view",
    "batch": "ltlmanip.cli._batch:batch",
    "check": "ltlmanip.cli._check:check",
    "compare": "ltlmanip.cli._compare:compare",
    "plan": "ltlmanip.cli._plan:plan",
    "motion": "ltlmanip.cli._motion:motion",
    "export": "ltlmanip.cli._export:export",
    "plot": "ltlmanip.cli._plot:plot",
    "new-scene": "ltlmanip.cli._new_scene:new_scene",
}
"""Command name -> ``module:attribute`` of its click command."""


class LazyGroup(click.Group):
    """A group whose commands are imported only when used."""

    def list_commands(self, ctx: click.Context) -> list[str]:
        return sorted(COMMANDS)

    def get_command(self, ctx: click.Context, cmd_name: str) -> click.Command | None:
        target = COMMANDS.get(cmd_name)
        if target is None:
            return None
        module_name, attr = target.split(":")
        return getattr(importlib.import_module(module_name), attr)

    def invoke(self, ctx: click.Context):
        """Run the command; an ltlmanip error becomes its message and exit code."""
        try:
            return super().invoke(ctx)
        except LtlManipError as err:
            click.echo(f"error: {err}", err=True)
            ctx.exit(err.exit_code)


@click.group(cls=LazyGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="ltlmanip")
def cli() -> None:
    """Plan robot manipulation for tasks written in co-safe LTL.

    Exit codes: 0 ok, 1 internal error, 2 bad input, 3 no plan exists,
    4 timed out, 5 plan failed validation, 6 batch failed, 7 search memory
    budget reached, 8 Dask cluster lost, 130 interrupted (docs/exit-codes.md).
    """
    logging.basicConfig(level=logging.WARNING, format="%(levelname)s %(name)s: %(message)s")


def main() -> None:
    """Console-script entry: run the group, map ltlmanip errors to exit codes."""
    try:
        code = cli.main(standalone_mode=False)  # returns the code of a ctx.exit(code)
        sys.exit(code if isinstance(code, int) else 0)
    except LtlManipError as err:
        click.echo(f"error: {err}", err=True)
        sys.exit(err.exit_code)
    except click.exceptions.Abort:
        click.echo("interrupted", err=True)
        sys.exit(EXIT_INTERRUPTED)
    except click.ClickException as err:
        err.show()
        sys.exit(err.exit_code)
    except click.exceptions.Exit as err:
        sys.exit(err.exit_code)
    except KeyboardInterrupt:
        click.echo("interrupted", err=True)
        sys.exit(EXIT_INTERRUPTED)
    except Exception as err:  # a bug, not a user mistake: say so, briefly
        logging.getLogger("ltlmanip").debug("internal error", exc_info=True)
        click.echo(
            f"internal error: {type(err).__name__}: {err}\n"
            "this is a bug in ltlmanip; rerun with LTLMANIP_DEBUG=1 for a traceback",
            err=True,
        )
        if os.environ.get("LTLMANIP_DEBUG"):
            raise
        sys.exit(EXIT_INTERNAL)


if __name__ == "__main__":
    main()
