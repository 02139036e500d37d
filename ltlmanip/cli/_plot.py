"""``ltlmanip plot PLAN -o joints.png``: joint trajectories over time with their limits."""

from __future__ import annotations

import click


@click.command("plot")
@click.argument("plan_file", metavar="PLAN", type=click.Path(dir_okay=False))
@click.option(
    "-o",
    "--output",
    required=True,
    type=click.Path(dir_okay=False),
    help="Figure to write; the suffix picks the format (.png, .svg, .pdf).",
)
@click.option("--force", is_flag=True, help="Overwrite OUTPUT if it exists.")
def plot(plan_file: str, output: str, force: bool) -> None:
    """Plot positions, velocities and accelerations of every joint of PLAN over time.

    One row per joint; dashed lines are the limits the plan was timed with
    (position limits, and the scaled velocity and acceleration limits).
    Needs matplotlib: pip install 'ltlmanip[plot]'. Exit 2 if PLAN is
    unreadable or untimed, or OUTPUT exists without --force.
    """
    from ltlmanip._output import check_output
    from ltlmanip.errors import InputError
    from ltlmanip.plan import load_plan, plot_joints

    path = check_output(output, force=force)
    if path.suffix.lower() not in (".png", ".svg", ".pdf"):
        raise InputError(f"{output}: unknown figure format {path.suffix!r}; use .png, .svg or .pdf")
    plan = load_plan(plan_file)
    click.echo(f"wrote {plot_joints(plan, path, source=plan_file)}", err=True)
