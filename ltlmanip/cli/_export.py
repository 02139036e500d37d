"""``ltlmanip export PLAN``: a plan's timed trajectories for robot stacks."""

from __future__ import annotations

import json

import click

from ltlmanip.plan import EXPORT_FORMATS


@click.command("export")
@click.argument("plan_file", metavar="PLAN", type=click.Path(dir_okay=False))
@click.option(
    "--format",
    "fmt",
    type=click.Choice(EXPORT_FORMATS),
    default="joint-trajectory",
    show_default=True,
    help="joint-trajectory: ROS trajectory_msgs/JointTrajectory as JSON; csv: one row per point.",
)
@click.option(
    "-o",
    "--output",
    required=True,
    type=click.Path(dir_okay=False),
    help="File to write ('-' for standard output).",
)
@click.option(
    "--whole", is_flag=True, help="One trajectory for the whole plan (default: one per action)."
)
@click.option("--force", is_flag=True, help="Overwrite OUTPUT if it exists.")
def export(plan_file: str, fmt: str, output: str, whole: bool, force: bool) -> None:
    """Write PLAN's trajectories as ROS JointTrajectory JSON or CSV.

    Per action (default), JSON is a list of JointTrajectory objects in the
    plan's action order, each timed from 0; --whole writes one object for the
    whole plan. Every point carries positions, velocities, accelerations and
    time_from_start (seconds). Exit 2 if PLAN is unreadable, has no timed
    trajectories (task-only or version-1 plans), or OUTPUT exists without --force.
    """
    from pathlib import Path

    from ltlmanip._output import write_output
    from ltlmanip.errors import OutputExistsError
    from ltlmanip.plan import joint_trajectories, load_plan, trajectory_csv

    if output != "-" and Path(output).exists() and not force:
        raise OutputExistsError(Path(output))
    plan = load_plan(plan_file)
    if fmt == "csv":
        text = trajectory_csv(plan, whole=whole, source=plan_file)
    else:
        text = json.dumps(joint_trajectories(plan, whole=whole, source=plan_file)) + "\n"
    if output == "-":
        click.echo(text, nl=False)
        return
    write_output(output, text, force=force)
    click.echo(f"wrote {output} ({fmt}{', whole plan' if whole else ', one per action'})", err=True)
