"""``ltlmanip`` click group.

Commands live one per module in this package and are imported lazily (so
``ltlmanip dfa`` does not pay for importing OMPL or viser). Add a command by
adding its ``"name": ("module:function", "one line of help")`` entry to
:data:`COMMANDS`.
"""

from __future__ import annotations

import importlib
import logging
import os

import click

from ltlmanip import __version__
from ltlmanip.cli._lifetime import ProcessOwner, end, long_lived, single_threaded_blas
from ltlmanip.errors import EXIT_INTERNAL, EXIT_INTERRUPTED, LtlManipError, exit_code_summary

COMMANDS: dict[str, tuple[str, str]] = {
    "batch": ("ltlmanip.cli._batch:batch", "Run a manifest of benchmark sweeps (docs/batch.md)."),
    "check": ("ltlmanip.cli._check:check", "Validate a scene (and a spec against it)."),
    "compare": (
        "ltlmanip.cli._compare:compare",
        "Plan a spec with each abstraction, side by side.",
    ),
    "dfa": ("ltlmanip.cli._dfa:dfa", "Build a spec's minimal DFA (text, JSON or Graphviz)."),
    "export": ("ltlmanip.cli._export:export", "Write a plan's trajectories as ROS JSON or CSV."),
    "export-pddl": (
        "ltlmanip.cli._export_pddl:export_pddl_command",
        "Write scene x spec as a PDDL domain and problem.",
    ),
    "motion": ("ltlmanip.cli._motion:motion", "Plan one motion, to debug the continuous side."),
    "new-scene": ("ltlmanip.cli._new_scene:new_scene", "Write a commented starter scene and spec."),
    "plan": ("ltlmanip.cli._plan:plan", "Plan a spec in a scene and write the plan (main job)."),
    "plot": (
        "ltlmanip.cli._plot:plot",
        "Plot a plan's joint positions, velocities, accelerations.",
    ),
    "validate": ("ltlmanip.cli._validate:validate", "Check a plan independently of the planner."),
    "view": ("ltlmanip.cli._view:view", "Show a scene (and a plan) in the browser."),
}
"""Command name -> (``module:attribute`` of its click command, one line for ``--help``)."""


class LazyGroup(click.Group):
    """A group whose commands are imported only when used (``--help`` imports none)."""

    def list_commands(self, ctx: click.Context) -> list[str]:
        return sorted(COMMANDS)

    def get_command(self, ctx: click.Context, cmd_name: str) -> click.Command | None:
        found = COMMANDS.get(cmd_name)
        if found is None:
            return None
        module_name, attr = found[0].split(":")
        with long_lived():  # modules live until the process ends: no collection among them
            return getattr(importlib.import_module(module_name), attr)

    def format_commands(self, ctx: click.Context, formatter: click.HelpFormatter) -> None:
        """The command list from :data:`COMMANDS`, without importing the commands (some
        import OMPL, viser or Dask, which ``ltlmanip --help`` has no use for)."""
        with formatter.section("Commands"):
            formatter.write_dl([(name, COMMANDS[name][1]) for name in self.list_commands(ctx)])

    def invoke(self, ctx: click.Context):
        """Run the command; an ltlmanip error becomes its message and exit code."""
        try:
            return super().invoke(ctx)
        except LtlManipError as err:
            click.echo(f"error: {err}", err=True)
            ctx.exit(err.exit_code)


HELP = (
    "Plan robot manipulation for tasks written in co-safe LTL.\n\n"
    f"Exit codes: {exit_code_summary()} (docs/exit-codes.md)."
)
"""The group's ``--help`` text; its exit codes come from :data:`ltlmanip.errors.EXIT_CODES`."""


@click.group(cls=LazyGroup, help=HELP, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="ltlmanip")
def cli() -> None:
    """The ``ltlmanip`` group (its help is :data:`HELP`)."""
    logging.basicConfig(level=logging.WARNING, format="%(levelname)s %(name)s: %(message)s")


def main() -> None:
    """Console-script entry: one BLAS thread, run the group, map ltlmanip errors to exit
    codes, end the process (see :mod:`ltlmanip.cli._lifetime`)."""
    single_threaded_blas()
    end(_run())


def _run() -> int:
    """Run the group on ``sys.argv``; the exit code."""
    try:
        # returns the code of a ctx.exit(code); the root context's obj marks the run
        code = cli.main(standalone_mode=False, obj=ProcessOwner())
        return code if isinstance(code, int) else 0
    except LtlManipError as err:
        click.echo(f"error: {err}", err=True)
        return err.exit_code
    except click.exceptions.Abort:
        click.echo("interrupted", err=True)
        return EXIT_INTERRUPTED
    except click.ClickException as err:
        err.show()
        return err.exit_code
    except click.exceptions.Exit as err:
        return err.exit_code
    except KeyboardInterrupt:
        click.echo("interrupted", err=True)
        return EXIT_INTERRUPTED
    except Exception as err:  # a bug, not a user mistake: say so, briefly
        logging.getLogger("ltlmanip").debug("internal error", exc_info=True)
        click.echo(
            f"internal error: {type(err).__name__}: {err}\n"
            "this is a bug in ltlmanip; rerun with LTLMANIP_DEBUG=1 for a traceback",
            err=True,
        )
        if os.environ.get("LTLMANIP_DEBUG"):
            raise
        return EXIT_INTERNAL


if __name__ == "__main__":
    main()
