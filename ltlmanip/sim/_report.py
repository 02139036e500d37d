"""What a physics replay found: tracking per action, unplanned contacts, where objects end."""

from __future__ import annotations

import enum
from dataclasses import dataclass

from ltlmanip.scene import SOLE_ROBOT
from ltlmanip.sim._settings import SimSettings


class PhysicsStatus(enum.Enum):
    PASSED = "passed"
    """Tracking within tolerance, no unplanned contact, every object where the plan puts it."""
    FAILED = "failed"
    """At least one of those does not hold; ``findings`` says which."""


@dataclass(frozen=True)
class ActionTrack:
    """How the simulated robot followed one action's trajectory."""

    index: int
    """1-based action number, as ``validate`` counts."""
    kind: str
    """move, hold, grasp or place."""
    obj: str | None
    location: str | None
    start: float
    """Simulation time (s) at which the action starts."""
    duration: float
    """Seconds of the action's trajectory."""
    max_error: float
    """Largest distance (m) between the planned and the simulated TCP during the action."""
    contacts: int
    """Unplanned contacts that began during the action."""
    missed: bool = False
    """A grasp whose object was not where the gripper would hold it: nothing was welded."""
    robot: str = SOLE_ROBOT
    """The robot that did it."""


@dataclass(frozen=True)
class Contact:
    """One unplanned contact: a pair of bodies touching over an interval of one action."""

    action: int
    """1-based action during which the contact began (with several robots: the action of
    the robot on the ``first`` side, else of the other one, else the step's first)."""
    first: str
    """The robot side: ``link NAME`` or ``held OBJECT`` (link names carry the robot's
    prefix with several robots: ``link left/panda_link7``)."""
    second: str
    """What it touched: ``obstacle NAME``, ``object NAME``, ``held OBJECT`` or, for a
    contact between robots, ``link NAME`` of the other robot."""
    start: float
    """Simulation time (s) of the first step in contact."""
    end: float
    """Simulation time (s) of the last step in contact."""
    depth: float
    """Largest penetration (m) MuJoCo reported for the pair."""
    robots: tuple[str, ...] = (SOLE_ROBOT,)
    """The robots in the contact: the ``first`` side's, then the other one's for a contact
    between two robots."""

    @property
    def between_robots(self) -> bool:
        """Two robots touch (their links, or an object one of them holds)."""
        return len(self.robots) > 1


@dataclass(frozen=True)
class ObjectEnd:
    """Where an object ends compared with where the plan's last world state puts it."""

    name: str
    location: str | None
    """Planned resting location (None: the plan ends holding it)."""
    planned: tuple[float, float, float]
    """Planned position (m, world frame) of the object's frame."""
    simulated: tuple[float, float, float]
    """Simulated position (m) after the settling time."""
    error: float
    """Distance (m) between the two."""
    tilt: float
    """Angle (rad) between the planned and the simulated object z axes."""
    fell: bool = False
    """It ended below every obstacle: it fell off the scene (which has no floor)."""


@dataclass(frozen=True)
class PhysicsReport:
    """The outcome of :func:`ltlmanip.sim.replay_plan`."""

    status: PhysicsStatus
    actions: tuple[ActionTrack, ...]
    contacts: tuple[Contact, ...]
    objects: tuple[ObjectEnd, ...]
    findings: tuple[str, ...]
    """Human-readable reasons for a failure (empty when passed)."""
    settings: SimSettings
    sim_time: float
    """Simulated seconds (the plan plus the settling time)."""
    steps: int
    """MuJoCo steps taken."""
    build_time: float
    """Wall seconds to build the MuJoCo model."""
    simulate_time: float
    """Wall seconds of simulation."""
    engine: str = ""
    """Simulator and version, e.g. ``MuJoCo 3.3.0``."""

    @property
    def ok(self) -> bool:
        return self.status is PhysicsStatus.PASSED

    @property
    def max_tracking_error(self) -> float:
        """Largest TCP tracking error (m) over the whole plan."""
        return max((a.max_error for a in self.actions), default=0.0)
