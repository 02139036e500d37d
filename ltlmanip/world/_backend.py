"""What the synergy loop and the validator need from the continuous side: data and a Protocol.

Neither (both pure) imports OMPL, FCL or yourdfpy: they talk to a
:class:`MotionBackend`, which :mod:`ltlmanip.motion` implements with them.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol

from ltlmanip.geometry import Pose
from ltlmanip.world._state import Config, WorldState

if TYPE_CHECKING:
    import numpy as np


class PreimageStatus(enum.Enum):
    OK = "ok"
    INFEASIBLE = "infeasible"


@dataclass(frozen=True)
class Preimage:
    """The grasp/place controller of one (object, location) pair."""

    obj: str
    location: str
    status: PreimageStatus
    config: Config | None
    """Pre-image: gripper at the grasp pose raised by the approach distance."""
    contact: Config | None
    """Gripper at the grasp pose itself."""
    approach: tuple[Config, ...] = ()
    """Checked straight path from ``config`` to ``contact`` (both included)."""
    reason: str = ""
    """Why the pair is infeasible (empty when OK)."""
    grasp: str | None = None
    """Name of the object's grasp this controller uses (None: the first grasp)."""

    @classmethod
    def infeasible(cls, obj: str, location: str, reason: str, grasp: str | None = None):
        """The pair has no controller, for ``reason``."""
        return cls(
            obj=obj,
            location=location,
            status=PreimageStatus.INFEASIBLE,
            config=None,
            contact=None,
            reason=reason,
            grasp=grasp,
        )


@dataclass(frozen=True)
class MotionQuery:
    """Plan from ``start`` to ``goal`` with the world as given."""

    start: Config
    goal: Config
    world: WorldState

    @property
    def key(self) -> tuple:
        """What determines the query; the cache and resumable planners are keyed by it."""
        return (
            tuple(round(v, 9) for v in self.start),
            tuple(round(v, 9) for v in self.goal),
            self.world,
        )


class MotionStatus(enum.Enum):
    SOLVED = "solved"
    TIMEOUT = "timeout"
    INVALID = "invalid"
    """Start or goal is in collision / out of limits; planning cannot succeed."""


@dataclass(frozen=True)
class MotionResult:
    """Outcome of one (possibly resumed) motion query attempt."""

    status: MotionStatus
    path: tuple[Config, ...]
    """Waypoints from start to goal, densely re-validated (empty unless SOLVED)."""
    time: float
    """Seconds spent in this attempt."""
    total_time: float
    """Seconds spent on this query over all attempts (resumes included)."""
    tree_size: int = 0
    """Planner states after the attempt (0 if not reported)."""
    message: str = ""


@dataclass(frozen=True)
class RobotContact:
    """Where two robots moving at once first meet, or come closer than the clearance."""

    sample: int
    """Index of the first such sample of the two equally long, equally timed batches."""
    parts: tuple[str, str]
    """The parts that meet, this robot's first: ``robot/link`` or ``robot/holds object``."""
    message: str
    """E.g. ``left/panda_link7 and right/holds snack collide at sample 17``."""


class MotionBackend(Protocol):
    """Grasp/place pre-images and motion queries for one scene."""

    joint_names: tuple[str, ...]
    start_config: Config
    velocity_limits: tuple[float, ...]
    """Per planning joint, from the URDF (rad/s or m/s)."""
    joint_limits: tuple[tuple[float, float], ...]
    """(lower, upper) per planning joint, from the URDF."""
    clearance: float
    """Metres kept between the robot (and what it holds) and everything else in free
    motion; grasp/place approaches are checked for contact only."""

    @property
    def acceleration_limits(self) -> tuple[float, ...]:
        """Per planning joint, from the scene or its defaults (rad/s² or m/s²), unscaled."""
        ...

    def ee_pose(self, config: Config) -> Pose:
        """``T_world_ee`` of the end-effector link at ``config`` (forward kinematics)."""
        ...

    def ee_poses(self, configs) -> np.ndarray:
        """``T_world_ee`` at each row of ``configs`` (shape (m, n_joints)), in one batch.
        Shape: (m, 4, 4)."""
        ...

    def grasps(self, obj: str) -> tuple[str, ...]:
        """Names of ``obj``'s grasps, in the scene's order of preference."""
        ...

    def preimage(self, obj: str, location: str, grasp: str | None = None) -> Preimage:
        """Controller of grasping/placing ``obj`` at ``location`` with ``grasp`` (cached).

        ``grasp`` None: the first grasp that has a controller there, or INFEASIBLE
        with every grasp's reason when none has (the pair is then infeasible
        whatever the other objects do: pre-images ignore them).
        """
        ...

    def plan(
        self, query: MotionQuery, budget: float, *, resume: bool = True, reuse: bool = True
    ) -> MotionResult:
        """Plan for at most ``budget`` seconds.

        ``resume``: a repeated timed-out query grows its old tree (False: starts
        afresh). ``reuse``: a query solved before returns its path (False: plans again).
        """
        ...

    def check_path(
        self,
        path: tuple[Config, ...],
        world: WorldState,
        *,
        touches: str | None = None,
        support: str | None = None,
        clearance: float | None = None,
        reference: bool = False,
    ) -> str | None:
        """Dense independent re-validation; None if valid, else what failed and where.

        A grasp/place controller may let the gripper ``touches`` the object at rest
        it grasps/releases, and the held object touch the ``support`` of the
        location it is lifted from / set down at. ``clearance`` is the margin kept
        (None: :attr:`clearance` in free motion, 0 with ``touches`` or ``support``);
        ``reference`` checks with FCL alone, sharing none of the planner's broad phase.
        """
        ...

    def first_invalid(
        self,
        configs,
        world: WorldState,
        *,
        touches: str | None = None,
        support: str | None = None,
        clearance: float | None = None,
        reference: bool = False,
    ) -> int | None:
        """Index of the first invalid of densely sampled ``configs`` (shape (m, n_joints)),
        or None; the keywords as for :meth:`check_path`."""
        ...

    def close(self) -> None:
        """Release planner objects (silences nanobind leak warnings at exit)."""
        ...


class MultiRobotBackend(MotionBackend, Protocol):
    """A :class:`MotionBackend` of one robot of a scene with several.

    Its checks see the scene's other robots as static bodies wherever a world
    state's ``others`` put them (and, in every check, the robots it was built
    with parked). It also checks its robot against another one *moving*, both
    trajectories sampled at the same instants.
    """

    robot_name: str
    """The robot this backend moves (``RobotSpec.name``)."""
    other_robots: tuple[str, ...]
    """The scene's other robots, in scene order."""

    def first_robot_contact(
        self,
        configs,
        other: str,
        other_configs,
        *,
        held: tuple[str, str | None] | None = None,
        held_other: tuple[str, str | None] | None = None,
        clearance: float | None = None,
        reference: bool = True,
    ) -> RobotContact | None:
        """The first sample at which this robot at ``configs[i]`` (shape (m, n_joints)) and
        robot ``other`` at ``other_configs[i]`` (shape (m, its n_joints)) meet, or None.

        ``held`` and ``held_other`` are what each holds, as (object, grasp name; None: the
        object's first grasp), or None. ``clearance`` (m) is the margin kept between the
        two (None: :attr:`clearance`). ``reference`` checks with FCL behind one bounding
        sphere per part only (False: the planner's fitted spheres too); FCL judges either
        way.
        """
        ...
