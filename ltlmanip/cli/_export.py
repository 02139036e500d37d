"""``ltlmanip export PLAN``: a plan's timed trajectories for robot stacks."""

from __future__ import annotations

import json

import click

from ltlmanip.plan import EXPORT_FORMATS, EXPORT_UNITS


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
    "--per",
    type=click.Choice(EXPORT_UNITS),
    default="action",
    show_default=True,
    help="What one trajectory covers: an action; a robot over the whole plan; the whole plan.",
)
@click.option("--whole", is_flag=True, help="One trajectory for the whole plan (--per plan).")
@click.option("--force", is_flag=True, help="Overwrite OUTPUT if it exists.")
def export(plan_file: str, fmt: str, output: str, per: str, whole: bool, force: bool) -> None:
    """Write PLAN's trajectories as ROS JointTrajectory JSON or CSV.

    Per action (default), JSON is a list of JointTrajectory objects in the
    plan's action order, each timed from 0. --per robot writes an object of
    one JointTrajectory per robot name, each over the whole plan on one clock
    (points at rest where the robot waits); --per plan (or --whole) one
    JointTrajectory for the whole plan, over every robot's joints named
    ROBOT/JOINT when the plan has several robots. Every point carries
    positions, velocities, accelerations and time_from_start (seconds).
    Exit 2 if PLAN is unreadable, has no timed trajectories (task-only or
    version-1 plans), or OUTPUT exists without --force.
    """
    from pathlib import Path

    from ltlmanip._output import write_output
    from ltlmanip.errors import OutputExistsError
    from ltlmanip.plan import ExportUnit, joint_trajectories, load_plan, trajectory_csv

    if whole and per not in ("action", "plan"):
        raise click.BadParameter(f"--whole is --per plan, not --per {per}", param_hint="--whole")
    unit: ExportUnit = "plan" if whole else per  # type: ignore[assignment]
    if output != "-" and Path(output).exists() and not force:
        raise OutputExistsError(Path(output))
    plan = load_plan(plan_file)
    if fmt == "csv":
        text = trajectory_csv(plan, per=unit, source=plan_file)
    else:
        text = json.dumps(joint_trajectories(plan, per=unit, source=plan_file)) + "\n"
    if output == "-":
        click.echo(text, nl=False)
        return
    write_output(output, text, force=force)
    what = {"action": "one per action", "robot": "one per robot", "plan": "whole plan"}[unit]
    click.echo(f"wrote {output} ({fmt}, {what})", err=True)
