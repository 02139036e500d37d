"""A plan on one clock: each robot's motion over the whole plan, and every robot's at once.

Every action of a step starts at the step's start (:meth:`Plan.step_starts`). A robot at
rest (its action has ended and the step has not, or the step has no action of it) stays
where its last action ended, at rest: between two points at rest at the same position
the quintic stands still, so a robot's whole-plan motion is its actions' points shifted
to their steps' starts, plus a point at rest at the start or the end of the plan where
its actions do not reach them. Sampling several robots at the union of their point times
changes none of them: a quintic split at a time of its interval, with the position,
velocity and acceleration there, is the same quintic on each part.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ltlmanip.errors import PlanFileError
from ltlmanip.plan._model import Plan, Trajectory
from ltlmanip.trajectory import Points, evaluate

SAME_TIME = 1e-9
"""Seconds within which two point times are one."""


@dataclass(frozen=True)
class RobotTrack:
    """One robot's motion over the whole plan, on the plan's clock."""

    robot: str
    joint_names: tuple[str, ...]
    """Its planning joints, as its trajectories name them."""
    points: Points
    """Seconds from the plan's start; positions, velocities, accelerations over its joints."""
    actions: tuple[int, ...]
    """1-based number of the action each point belongs to (a point at rest before the first
    or after the last action: that action). Shape: (n_points,)."""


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


def robot_tracks(plan: Plan, *, source: str = "<plan>") -> tuple[RobotTrack, ...]:
    """The motion of every robot with an action in the plan, in ``plan.robots`` order (a
    robot without any has no track: the plan does not record where it stands)."""
    timed_trajectories(plan, source=source)  # refuse untimed plans first
    starts = plan.step_starts()
    end = starts[-1]
    rows: dict[str, list[tuple[int, float, tuple, tuple, tuple]]] = {}
    names: dict[str, tuple[str, ...]] = {}
    number = 1
    for k, group in enumerate(plan.steps()):
        for action in group:
            traj = action.trajectory
            assert traj is not None  # timed_trajectories checked
            own = rows.setdefault(action.robot, [])
            names.setdefault(action.robot, traj.joint_names)
            points = zip(
                traj.times, traj.positions, traj.velocities, traj.accelerations, strict=True
            )
            for t, q, v, a in points:
                t = starts[k] + t
                if own and t <= own[-1][1] + SAME_TIME:
                    continue  # where the previous action ended, at rest
                if not own and t > SAME_TIME:  # at rest from the plan's start
                    own.append((number, 0.0, q, _zero(q), _zero(q)))
                own.append((number, t, q, v, a))
            number += 1
    tracks = []
    for robot in [r for r in plan.robots if r in rows] + [r for r in rows if r not in plan.robots]:
        own = rows[robot]
        last = own[-1]
        if last[1] < end - SAME_TIME:  # at rest until the plan's end
            own.append((last[0], end, last[2], _zero(last[2]), _zero(last[2])))
        n, t, q, v, a = zip(*own, strict=True)
        tracks.append(RobotTrack(robot, names[robot], Points.of(t, q, v, a), tuple(n)))
    return tuple(tracks)


def combined(tracks: tuple[RobotTrack, ...]) -> Points:
    """Every track sampled at the union of their point times, joints side by side in track
    order. Shape of each array: (n_times, total joints)."""
    times = np.concatenate([tr.points.t for tr in tracks])
    times = np.sort(times)
    keep = np.append(True, np.diff(times) > SAME_TIME)
    times = times[keep]
    parts = [state_at(tr.points, times) for tr in tracks]
    return Points(
        times,
        np.hstack([p.q for p in parts]),
        np.hstack([p.v for p in parts]),
        np.hstack([p.a for p in parts]),
    )


def state_at(p: Points, times: np.ndarray) -> Points:
    """Positions, velocities and accelerations of ``p`` at ``times`` (at rest at its first
    point before it, at its last after it)."""
    if len(p) < 2:
        zero = np.zeros((len(times), p.q.shape[1]))
        return Points(times, np.repeat(p.q[:1], len(times), axis=0), zero, zero.copy())
    clipped = np.clip(times, p.t[0], p.t[-1])
    interval = np.clip(np.searchsorted(p.t, clipped, side="right") - 1, 0, len(p) - 2)
    h = p.t[interval + 1] - p.t[interval]
    at = evaluate(p, interval, np.clip((clipped - p.t[interval]) / h, 0.0, 1.0))
    outside = (times < p.t[0]) | (times > p.t[-1])
    at.v[outside], at.a[outside] = 0.0, 0.0
    knot = np.clip(np.searchsorted(p.t, times), 0, len(p) - 1)
    exact = p.t[knot] == times  # a point of ``p``: its own numbers, not the polynomial's
    for mine, theirs in ((at.q, p.q), (at.v, p.v), (at.a, p.a)):
        mine[exact] = theirs[knot[exact]]
    return Points(times, at.q, at.v, at.a)


def _zero(q) -> tuple[float, ...]:
    return tuple(0.0 for _ in q)
