"""What a node and a step of the joint (several-robot) abstraction stand for.

:class:`JointState` is a decoded node: where each object is (a location,
or held by a robot, written :func:`held_by`) and where each acting robot
is and what it holds. :class:`JointStep` is what one step of a guide does:
one :class:`RobotAction` per robot that does not wait.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

RobotActionKind = Literal["move", "hold", "grasp", "place"]


def held_by(robot: str) -> str:
    """The 'location' of an object held by ``robot`` ('@left'), like :data:`GRIPPER` for
    one robot."""
    return f"@{robot}"


@dataclass(frozen=True)
class RobotPosition:
    """One robot in a joint node."""

    robot: str
    """The robot's name (``RobotSpec.name``)."""
    at: str
    """Where its end effector is: a location name, or its start area (never re-entered)."""
    held: str | None
    """The object it holds, or None."""


@dataclass(frozen=True)
class JointState:
    """A decoded joint-abstraction node."""

    objects: tuple[str, ...]
    """Location of each object, in scene order: a location name or :func:`held_by` of the
    robot holding it."""
    robots: tuple[RobotPosition, ...]
    """Each acting robot, in the abstraction's robot order."""

    def robot(self, name: str) -> RobotPosition:
        """The position of the robot called ``name`` (KeyError if it does not act)."""
        for pos in self.robots:
            if pos.robot == name:
                return pos
        raise KeyError(name)


@dataclass(frozen=True)
class RobotAction:
    """One robot's macro action in a joint step (waits are not listed)."""

    robot: str
    """Name of the robot acting."""
    kind: RobotActionKind
    """``move`` (empty gripper) or ``hold`` (carrying) to a location; ``grasp`` or ``place``
    where the robot is."""
    obj: str | None
    """Object grasped, held or placed (None for a move)."""
    source: str | None
    """Where a move or hold starts (a location or the start area); None for grasp/place."""
    location: str
    """Where a move or hold ends, or where a grasp or place happens."""
    cost: float
    """The action's initial cost (its share of the step's time)."""


@dataclass(frozen=True)
class JointStep:
    """What one transition of a joint guide does."""

    transition: tuple[int, int]
    """The abstraction transition (u, v), a key of the weight table."""
    actions: tuple[RobotAction, ...]
    """One action per robot that does not wait, in robot order."""
    cost: float
    """The step's initial weight: the max (makespan) or the sum of the actions' costs."""


@dataclass(frozen=True)
class Stance:
    """Where one robot rests between steps, as far as its configuration goes: at the
    pre-image of ``obj`` at ``at`` (holding it or not), or at its start (``at`` None)."""

    robot: str
    at: str | None
    """A location, or None for the robot's start configuration."""
    obj: str | None = None
    """The object whose pre-image the robot is at (None at the start)."""
    holding: bool = False
    """The robot holds ``obj`` (it hangs below the gripper) or has just let it go / is about
    to grasp it (it rests at ``at``)."""
