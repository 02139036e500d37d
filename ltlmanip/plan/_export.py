"""A plan's trajectories for robot stacks: ROS ``trajectory_msgs/JointTrajectory`` and CSV.

Three units (``per``): each action's trajectory on its own time (``time_from_start``
from 0); each robot's motion over the whole plan (:func:`ltlmanip.plan._clock.robot_tracks`:
its actions at their steps' starts, points at rest where it waits); or the whole plan as
one trajectory (one robot: its track; several: every robot's joints side by side, named
``robot/joint``, sampled at the union of their point times).
"""

from __future__ import annotations

import csv
import io
from typing import Literal, get_args

from ltlmanip.plan._clock import RobotTrack, combined, robot_tracks, timed_trajectories
from ltlmanip.plan._model import Plan

ExportFormat = Literal["joint-trajectory", "csv"]
EXPORT_FORMATS: tuple[str, ...] = get_args(ExportFormat)
ExportUnit = Literal["action", "robot", "plan"]
EXPORT_UNITS: tuple[str, ...] = get_args(ExportUnit)
"""What one exported trajectory covers: an action, a robot's whole plan, the whole plan."""


def _unit(per: ExportUnit, whole: bool) -> ExportUnit:
    return "plan" if whole else per


def _several(plan: Plan) -> bool:
    return len(plan.robots) > 1


def _doc(names, t, q, v, a) -> dict:
    """A JointTrajectory: joint names and its points."""
    points = [
        {
            "positions": [float(x) for x in qi],
            "velocities": [float(x) for x in vi],
            "accelerations": [float(x) for x in ai],
            "time_from_start": float(ti),
        }
        for ti, qi, vi, ai in zip(t, q, v, a, strict=True)
    ]
    return {"joint_names": list(names), "points": points}


def _track_doc(tr: RobotTrack) -> dict:
    p = tr.points
    return _doc(tr.joint_names, p.t, p.q, p.v, p.a)


def prefixed_names(tracks: tuple[RobotTrack, ...]) -> list[str]:
    """``robot/joint`` of every track's joints, in track order (the combined trajectory's)."""
    return [f"{tr.robot}/{j}" for tr in tracks for j in tr.joint_names]


def joint_trajectories(
    plan: Plan, *, per: ExportUnit = "action", whole: bool = False, source: str = "<plan>"
):
    """JointTrajectory dicts: a list of one per action (``per="action"``); a dict of one per
    robot by robot name (``"robot"``); or one dict (``"plan"``, or ``whole``)."""
    unit = _unit(per, whole)
    if unit == "action":
        return [
            _doc(t.joint_names, t.times, t.positions, t.velocities, t.accelerations)
            for t in timed_trajectories(plan, source=source)
        ]
    tracks = robot_tracks(plan, source=source)
    if unit == "robot":
        return {tr.robot: _track_doc(tr) for tr in tracks}
    if not _several(plan):
        return _track_doc(tracks[0])
    p = combined(tracks)
    return _doc(prefixed_names(tracks), p.t, p.q, p.v, p.a)


def trajectory_csv(
    plan: Plan, *, per: ExportUnit = "action", whole: bool = False, source: str = "<plan>"
) -> str:
    """One row per point: the action (and, with several robots, the robot) it belongs to,
    its kind, time_from_start, then positions, velocities and accelerations of every joint
    (columns ``position_<joint>`` ...; a joint another robot lacks is left empty). The
    whole plan of several robots: step, time_from_start, then every ``robot/joint``."""
    unit = _unit(per, whole)
    if unit == "plan" and _several(plan):
        return _combined_csv(plan, source)
    several = _several(plan) or unit == "robot"
    trajs = timed_trajectories(plan, source=source)
    names = list(dict.fromkeys(j for t in trajs for j in t.joint_names))
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    lead = ["action", "robot", "kind"] if several else ["action", "kind"]
    writer.writerow(
        [*lead, "time_from_start"]
        + [f"{what}_{j}" for what in ("position", "velocity", "acceleration") for j in names]
    )
    for i, robot, t, joints, q, v, a in _rows(plan, unit, source):
        kind = plan.actions[i - 1].kind
        cells = [i, robot, kind] if several else [i, kind]
        at = dict(zip(joints, range(len(joints)), strict=True))
        row = [repr(float(x[at[j]])) if j in at else "" for x in (q, v, a) for j in names]
        writer.writerow([*cells, repr(float(t)), *row])
    return buf.getvalue()


def _rows(plan: Plan, unit: ExportUnit, source: str):
    """(action number, robot, time_from_start, joint names, positions, velocities,
    accelerations) of every point, per action or per robot (one robot's whole plan)."""
    if unit == "action":
        trajs = timed_trajectories(plan, source=source)
        for i, (action, traj) in enumerate(zip(plan.actions, trajs, strict=True), start=1):
            points = zip(
                traj.times, traj.positions, traj.velocities, traj.accelerations, strict=True
            )
            for t, q, v, a in points:
                yield i, action.robot, t, traj.joint_names, q, v, a
        return
    for tr in robot_tracks(plan, source=source):
        p = tr.points
        for k, i in enumerate(tr.actions):
            yield i, tr.robot, p.t[k], tr.joint_names, p.q[k], p.v[k], p.a[k]


def _combined_csv(plan: Plan, source: str) -> str:
    tracks = robot_tracks(plan, source=source)
    names = prefixed_names(tracks)
    p = combined(tracks)
    starts = plan.step_starts()
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(
        ["step", "time_from_start"]
        + [f"{what}_{j}" for what in ("position", "velocity", "acceleration") for j in names]
    )
    step = 0
    for k, t in enumerate(p.t):
        while step + 2 < len(starts) and t >= starts[step + 1]:
            step += 1
        values = [repr(float(x)) for x in (*p.q[k], *p.v[k], *p.a[k])]
        writer.writerow([step + 1, repr(float(t)), *values])
    return buf.getvalue()
