"""A plan's trajectories for robot stacks: ROS ``trajectory_msgs/JointTrajectory`` and CSV.

Per motion, each trajectory keeps its own time (``time_from_start`` from 0);
``whole`` concatenates them into one, dropping the first point of each motion
after the first (the robot is at rest there, where the previous one stopped).
"""

from __future__ import annotations

import csv
import io
from typing import Literal, get_args

from ltlmanip.errors import PlanFileError
from ltlmanip.plan._model import Plan, Trajectory

ExportFormat = Literal["joint-trajectory", "csv"]
EXPORT_FORMATS: tuple[str, ...] = get_args(ExportFormat)


def timed_trajectories(plan: Plan, *, source: str = "<plan>") -> list[Trajectory]:
    """Every action's trajectory, in order; PlanFileError if one is missing or untimed."""
    out = []
    for i, action in enumerate(plan.actions, start=1):
        traj = action.trajectory
        where = f"{source}: action {i} ({action.kind})"
        if traj is None:
            raise PlanFileError(
                f"{where} has no trajectory (a task-only plan); plan without --task-only"
            )
        if not traj.positions:
            raise PlanFileError(f"{where} has no trajectory (the plan is {plan.status.value})")
        if not traj.timed:
            raise PlanFileError(
                f"{where} has no velocities or accelerations (plan format version 1); "
                "re-plan it with this ltlmanip"
            )
        out.append(traj)
    if not out:
        raise PlanFileError(f"{source}: the plan has no actions")
    return out


def _rows(plan: Plan, whole: bool, source: str):
    """(action number, kind, time_from_start, positions, velocities, accelerations) per point."""
    offset = 0.0
    for i, (action, traj) in enumerate(
        zip(plan.actions, timed_trajectories(plan, source=source), strict=True), start=1
    ):
        points = zip(traj.times, traj.positions, traj.velocities, traj.accelerations, strict=True)
        for k, (t, q, v, a) in enumerate(points):
            if whole and k == 0 and i > 1:
                continue
            yield i, action.kind, t + offset if whole else t, q, v, a
        if whole:
            offset += traj.duration


def joint_trajectories(plan: Plan, *, whole: bool = False, source: str = "<plan>"):
    """A list of JointTrajectory dicts (one per action), or one dict if ``whole``."""
    names = list(timed_trajectories(plan, source=source)[0].joint_names)
    motions: dict[int, list] = {}
    for i, _, t, q, v, a in _rows(plan, whole, source):
        point = {
            "positions": list(q),
            "velocities": list(v),
            "accelerations": list(a),
            "time_from_start": t,
        }
        motions.setdefault(0 if whole else i, []).append(point)
    docs = [{"joint_names": names, "points": points} for _, points in sorted(motions.items())]
    return docs[0] if whole else docs


def trajectory_csv(plan: Plan, *, whole: bool = False, source: str = "<plan>") -> str:
    """One row per point: action, kind, time_from_start, then positions, velocities and
    accelerations of every joint (columns ``position_<joint>`` ...)."""
    names = timed_trajectories(plan, source=source)[0].joint_names
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(
        ["action", "kind", "time_from_start"]
        + [f"{what}_{j}" for what in ("position", "velocity", "acceleration") for j in names]
    )
    for i, kind, t, q, v, a in _rows(plan, whole, source):
        writer.writerow([i, kind, repr(t), *map(repr, q), *map(repr, v), *map(repr, a)])
    return buf.getvalue()
