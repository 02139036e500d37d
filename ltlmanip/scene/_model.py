"""The scene as plain frozen data: what the TOML loader produces and the core reads.

Nothing here knows TOML, URDF parsing, FCL or OMPL. Paths are absolute
(resolved against the scene file by the loader).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

from ltlmanip.geometry import Pose


@dataclass(frozen=True)
class Box:
    """An axis-aligned box centred on its pose."""

    size: tuple[float, float, float]
    """Full edge lengths (x, y, z) in metres."""


@dataclass(frozen=True)
class Cylinder:
    """A cylinder along its pose's z axis, centred on the pose."""

    radius: float
    """Radius in metres."""
    length: float
    """Length along z in metres."""


@dataclass(frozen=True)
class Sphere:
    """A sphere centred on its pose."""

    radius: float
    """Radius in metres."""


@dataclass(frozen=True)
class Mesh:
    """A triangle mesh file (STL, OBJ, DAE, ... anything trimesh reads)."""

    path: Path
    """Absolute path of the mesh file."""
    scale: tuple[float, float, float] = (1.0, 1.0, 1.0)
    """Per-axis scale applied to the mesh vertices."""


Geometry = Box | Cylinder | Sphere | Mesh


@dataclass(frozen=True)
class Obstacle:
    """A static, non-manipulable obstacle."""

    name: str
    geometry: Geometry
    pose: Pose
    """``T_world_obstacle``."""
    color: tuple[float, float, float] = (0.6, 0.6, 0.6)
    """RGB in [0, 1], for the viewer."""


@dataclass(frozen=True)
class Location:
    """A location of interest: a place an object can rest, with labels."""

    name: str
    pose: Pose
    """``T_world_object`` of an object placed here (the object's frame, not the gripper's)."""
    labels: frozenset[str]
    """Labels carried by this location (may be empty)."""


SINGLE_GRASP = "grasp"
"""Name of an object's grasp given by the single ``grasp`` key."""


@dataclass(frozen=True)
class Grasp:
    """One way of holding an object."""

    name: str
    """Unique among the object's grasps; plans record it (``"grasp"`` for a single grasp)."""
    pose: Pose
    """``T_object_gripper``: the end-effector frame relative to the object when grasped."""
    retreat: Literal["up", "back"] = "up"
    """Where the pre-image lies from the grasp pose, ``RobotSpec.approach`` metres away:
    'up' along world z (top grasps); 'back' along the gripper's -z and 2 cm up (side grasps)."""


RETREATS: tuple[str, ...] = ("up", "back")
"""Valid ``Grasp.retreat`` values."""


@dataclass(frozen=True)
class SceneObject:
    """A manipulable object."""

    name: str
    geometry: Geometry
    initial: str
    """Name of the location the object starts at."""
    grasps: tuple[Grasp, ...]
    """The object's grasps in order of preference (at least one, names unique)."""
    color: tuple[float, float, float] = (0.8, 0.3, 0.2)
    """RGB in [0, 1], for the viewer."""

    def __post_init__(self) -> None:
        # Code that builds scenes may pass one T_object_gripper Pose (the old single grasp).
        if isinstance(self.grasps, Pose):
            object.__setattr__(self, "grasps", (Grasp(SINGLE_GRASP, self.grasps),))
        if not self.grasps:
            raise ValueError(f"object {self.name!r} needs at least one grasp")

    @property
    def grasp(self) -> Pose:
        """``T_object_gripper`` of the first (preferred) grasp."""
        return self.grasps[0].pose

    def grasp_named(self, name: str | None) -> Grasp:
        """The grasp called ``name`` (the first grasp for None); KeyError if there is none."""
        if name is None:
            return self.grasps[0]
        for g in self.grasps:
            if g.name == name:
                return g
        raise KeyError(name)


@dataclass(frozen=True)
class LocationGraph:
    """Graph over locations of interest and intermediate areas (thesis §4.1)."""

    areas: tuple[str, ...]
    """Names of intermediate areas (default: ``("I",)``)."""
    edges: tuple[tuple[str, str], ...]
    """Undirected edges between node names (locations or areas)."""
    area_positions: dict[str, tuple[float, float, float]] = field(default_factory=dict, hash=False)
    """Optional world positions of areas, for the viewer."""


DEFAULT_ACCELERATION: dict[str, float] = {
    "panda_joint1": 15.0,
    "panda_joint2": 7.5,
    "panda_joint3": 10.0,
    "panda_joint4": 12.5,
    "panda_joint5": 15.0,
    "panda_joint6": 20.0,
    "panda_joint7": 20.0,
    "rail_joint": 1.0,
    "panda_finger_joint1": 1.0,
    "panda_finger_joint2": 1.0,
}
"""Acceleration limits (rad/s², m/s²) of the bundled robots' joints, by joint name.

The Panda's are Franka's published joint limits; the rail (a linear axis that
is not a Franka part, 0.5 m/s in its URDF) and the fingers (never planning
joints in the bundled scenes: they hold ``fixed_joints`` during motion) get
1 m/s², reaching full speed in 0.5 s.
"""


SOLE_ROBOT = "robot"
"""The name of the robot of a scene with one ``[robot]`` (several robots: ``[[robots]]``
entries name theirs)."""


@dataclass(frozen=True)
class RobotSpec:
    """A robot as the scene file names it; the URDF is loaded by an adapter."""

    urdf: Path
    """Absolute path of the URDF."""
    base: Pose
    """``T_world_base``."""
    ee_link: str
    """Name of the end-effector link; its frame is the gripper frame of grasp poses."""
    joints: tuple[str, ...]
    """Planning joints, in order; configurations are vectors over these."""
    start: tuple[float, ...]
    """Start configuration over ``joints`` (radians / metres)."""
    approach: float = 0.08
    """Pre-image offset in metres: how far the gripper is raised above a grasp pose."""
    package_dirs: tuple[Path, ...] = ()
    """Directories searched for ``package://NAME/...`` mesh URIs."""
    fixed_joints: dict[str, float] = field(default_factory=dict, hash=False)
    """Values of movable non-planning joints (e.g. fingers); default 0 or the lower limit."""
    acceleration_limits: tuple[float, ...] | None = None
    """Per planning joint (rad/s² or m/s²); None: :data:`DEFAULT_ACCELERATION` by joint name."""
    velocity_scale: float = 0.5
    """Fraction (0, 1] of the URDF velocity limits that timed trajectories use."""
    acceleration_scale: float = 0.5
    """Fraction (0, 1] of ``acceleration_limits`` that timed trajectories use."""
    name: str = SOLE_ROBOT
    """Unique among the scene's robots (``[[robots]] name``; :data:`SOLE_ROBOT` for
    ``[robot]``). Plans and the world state name robots by it."""
    start_area: str | None = None
    """Node of the location graph this robot's end effector starts at (None: the scene's
    ``[graph] start``)."""

    def joint_accelerations(self) -> tuple[float, ...]:
        """Unscaled acceleration limit of each planning joint (rad/s² or m/s²).

        Raises KeyError naming the joints that have neither a scene value nor a default.
        """
        if self.acceleration_limits is not None:
            return self.acceleration_limits
        missing = [j for j in self.joints if j not in DEFAULT_ACCELERATION]
        if missing:
            raise KeyError(", ".join(missing))
        return tuple(DEFAULT_ACCELERATION[j] for j in self.joints)


@dataclass(frozen=True)
class PlannerSettings:
    """Planner defaults a scene may set; CLI options override them."""

    planner: str = "KPIECE1"
    """OMPL geometric planner name."""
    query_time: float = 2.0
    """Seconds per motion query attempt."""
    time_limit: float = 120.0
    """Global limit in seconds for one ``plan`` run."""
    resolution: float = 0.002
    """OMPL state-validity resolution as a fraction of the space extent."""
    clearance: float = 0.005
    """Margin in metres the planner keeps between the robot (and a held object) and the
    obstacles and resting objects it may not touch; 0 allows contact-free grazing."""


@dataclass(frozen=True)
class Scene:
    """A complete scene: robot, obstacles, locations, objects and location graph."""

    name: str
    description: str
    path: Path | None
    """File the scene came from (None if built in code)."""
    robot: RobotSpec | None
    """The first robot (the only one of a ``[robot]`` scene); None for task-only scenes."""
    obstacles: tuple[Obstacle, ...]
    locations: tuple[Location, ...]
    objects: tuple[SceneObject, ...]
    graph: LocationGraph
    start_area: str
    """Node of the location graph where the end effector starts."""
    planner: PlannerSettings = PlannerSettings()
    robots: tuple[RobotSpec, ...] = ()
    """Every robot, in scene order (``[[robots]]``; ``(robot,)`` for a ``[robot]`` scene);
    filled from ``robot`` when left empty, and ``robot`` from it."""

    def __post_init__(self) -> None:
        if self.robots and self.robot is None:
            object.__setattr__(self, "robot", self.robots[0])
        elif self.robot is not None and (len(self.robots) <= 1 or self.robot == self.robots[0]):
            # one robot (a replaced one too): robots follows robot
            object.__setattr__(self, "robots", (self.robot, *self.robots[1:]))
        elif self.robot is not None:
            raise ValueError("Scene.robot must be the first of Scene.robots")

    @property
    def robot_names(self) -> tuple[str, ...]:
        return tuple(r.name for r in self.robots)

    def robot_named(self, name: str) -> RobotSpec:
        for r in self.robots:
            if r.name == name:
                return r
        raise KeyError(name)

    def one_robot(self, name: str) -> Scene:
        """This scene as robot ``name`` alone sees it: that robot, starting at its start area
        (the others are no part of it)."""
        from dataclasses import replace

        spec = self.robot_named(name)
        return replace(self, robot=spec, robots=(spec,), start_area=self.start_area_of(spec))

    def start_area_of(self, robot: RobotSpec) -> str:
        """The graph node ``robot``'s end effector starts at."""
        return robot.start_area or self.start_area

    @property
    def labels(self) -> frozenset[str]:
        """All labels carried by some location."""
        return frozenset(lab for loc in self.locations for lab in loc.labels)

    def location(self, name: str) -> Location:
        for loc in self.locations:
            if loc.name == name:
                return loc
        raise KeyError(name)

    def object(self, name: str) -> SceneObject:
        for obj in self.objects:
            if obj.name == name:
                return obj
        raise KeyError(name)

    def true_propositions(self, placements: Mapping[str, str]) -> frozenset[str]:
        """Propositions ``obj@label`` that hold with objects resting at ``placements``.

        ``placements`` maps object -> location name; held objects are left out of it.
        """
        return frozenset(
            f"{obj}@{label}"
            for obj, loc in placements.items()
            for label in self.location(loc).labels
        )
