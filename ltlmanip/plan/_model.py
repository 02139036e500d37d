"""A full plan as plain frozen data: actions with joint trajectories, word, statistics.

``plan.json`` (``docs/plan-format.md``) is this structure serialised by
:mod:`ltlmanip.plan._json`; the viewer, ``validate`` and batch runs read it back.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field
from typing import Literal, get_args

from ltlmanip.synergy import IterationStats
from ltlmanip.world import SOLE_ROBOT, Config

PLAN_FORMAT = "ltlmanip-plan"
PLAN_VERSION = 3
"""Version 3: several robots; each action names its robot and joint step. Version 2:
trajectory points carry velocities and accelerations. Versions 1 and 2 are still read."""
READABLE_VERSIONS = (1, 2, 3)
"""Plan format versions :func:`~ltlmanip.plan.load_plan` reads."""

ActionKind = Literal["move", "hold", "grasp", "place"]
ACTION_KINDS: tuple[str, ...] = get_args(ActionKind)


class PlanStatus(enum.Enum):
    COMPLETE = "complete"
    """Every segment of the final guide has a validated trajectory."""
    PARTIAL = "partial"
    """The time limit ran out; the actions hold the segments solved so far."""
    TASK_ONLY = "task_only"
    """Only the guide was computed (``--task-only``); actions carry no trajectories."""


@dataclass(frozen=True)
class Trajectory:
    """A timed joint-space trajectory: points of (time, positions, velocities, accelerations).

    Between two consecutive points the motion is the quintic polynomial that
    matches both points' positions, velocities and accelerations (what ROS's
    ``joint_trajectory_controller`` executes); ``ltlmanip plan`` writes points
    for which this polynomial is exactly the planned trajectory. Plans read
    from format version 1 have no velocities or accelerations (empty tuples):
    they are piecewise linear at constant speed per waypoint pair.
    """

    joint_names: tuple[str, ...]
    positions: tuple[Config, ...]
    """Positions (rad or m). Shape: (n_points, n_joints)."""
    times: tuple[float, ...]
    """Seconds from the start of this trajectory, one per point, increasing. Shape: (n_points,)."""
    velocities: tuple[Config, ...] = ()
    """Joint velocities (rad/s or m/s). Shape: (n_points, n_joints); () for version-1 plans."""
    accelerations: tuple[Config, ...] = ()
    """Joint accelerations (rad/s² or m/s²). Shape: (n_points, n_joints); () for version-1 plans."""

    @property
    def duration(self) -> float:
        return self.times[-1] if self.times else 0.0

    @property
    def timed(self) -> bool:
        """True if every point carries velocities and accelerations (format version 2)."""
        n = len(self.positions)
        return n > 0 and len(self.velocities) == n and len(self.accelerations) == n


@dataclass(frozen=True)
class PlanAction:
    """One action of the plan."""

    kind: ActionKind
    obj: str | None
    """Object grasped/placed/held (None for a move with an empty gripper)."""
    location: str | None
    """Grasp/place location, or the location the move/hold ends at (None if it ends nowhere)."""
    source: str | None
    """Where a move/hold starts (a location, or None for the robot's start)."""
    trajectory: Trajectory | None
    """Joint trajectory; None only for task-only plans."""
    placements: tuple[tuple[str, str], ...] = ()
    """(object, location) of every object resting somewhere during this action."""
    grasp: str | None = None
    """Name of the object's grasp used by a grasp/place/hold (None: the object's first grasp)."""
    robot: str = SOLE_ROBOT
    """The robot that does it."""
    step: int | None = None
    """Joint step it belongs to (several robots): the actions of one step start together,
    and the next step starts when the slowest of them ends; a robot with no action in a
    step stays at rest. None (one robot): each action is a step of its own."""


@dataclass(frozen=True)
class Totals:
    """Run totals as the thesis' Table 5.1 reports them."""

    dfa_size: int
    """|Aφ|: DFA states without the rejecting sink."""
    generated: int
    """|P| summed over iterations."""
    task_time: float
    motion_time: float
    iterations: int
    wall_time: float
    timing_time: float = 0.0
    """Seconds spent time-parameterising and re-checking the trajectories (in ``wall_time``)."""


@dataclass(frozen=True)
class Plan:
    """Everything ``ltlmanip plan`` produced."""

    status: PlanStatus
    inputs: dict
    """{"scene": path, "scene_sha256": hex, "spec": path, "spec_sha256": hex, "formula": text}."""
    options: dict
    """Planner options in force (abstraction, search, planner, seed, time budgets)."""
    actions: tuple[PlanAction, ...]
    word: tuple[tuple[str, ...], ...]
    """Letter (sorted true propositions) at the start and after each action."""
    dfa_run: tuple[int, ...]
    """DFA state at the start and after each action (same length as ``word``)."""
    iterations: tuple[IterationStats, ...]
    totals: Totals
    diagnostics: tuple[str, ...] = field(default=())
    """Human-readable findings: infeasible grasps, timed-out segments, ..."""
    robots: tuple[str, ...] = (SOLE_ROBOT,)
    """The scene's robots, in scene order."""

    def steps(self) -> tuple[tuple[PlanAction, ...], ...]:
        """The actions grouped by joint step, in order (one action per step for one robot)."""
        return group_steps(self.actions)

    def step_starts(self) -> tuple[float, ...]:
        """Start time (s from the plan's start) of each of :meth:`steps`, then the end."""
        t, out = 0.0, [0.0]
        for group in self.steps():
            t += max((a.trajectory.duration for a in group if a.trajectory), default=0.0)
            out.append(t)
        return tuple(out)


def group_steps(actions) -> tuple[tuple[PlanAction, ...], ...]:
    """Actions grouped by joint step, in order (an action with no step is a step alone)."""
    groups: list[list[PlanAction]] = []
    last: object = None
    for i, a in enumerate(actions):
        key = ("own", i) if a.step is None else a.step
        if not groups or key != last:
            groups.append([])
            last = key
        groups[-1].append(a)
    return tuple(tuple(g) for g in groups)
