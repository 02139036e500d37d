"""A compiled MuJoCo model of a scene, with the indices the replay needs."""

from __future__ import annotations

import enum
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np


class GeomKind(enum.IntEnum):
    """What a MuJoCo geom stands for (``SimModel.geom_kind``)."""

    ARM = 0
    """A robot link not rigidly attached to the end effector."""
    GRIPPER = 1
    """A robot link on the end effector's rigid body (as ``collision`` defines the gripper)."""
    OBSTACLE = 2
    """A static obstacle of the scene."""
    OBJECT = 3
    """A manipulable object (a free body)."""


Role = Literal["arm", "gripper", "env", "held"]

ENV_BIT = 2
"""Collision bit of obstacles and resting objects."""
MAX_ROBOTS = 7
"""Robots one model can hold: each takes four of MuJoCo's 32 collision bits."""


def _robot_bits(robot: int) -> tuple[int, int, int]:
    """(arm, gripper, held) collision bits of the scene's ``robot``-th robot."""
    return 1 << (4 * robot), 1 << (4 * robot + 2), 1 << (4 * robot + 3)


def contact_bits(role: Role, robot: int = 0, n_robots: int = 1) -> tuple[int, int]:
    """(contype, conaffinity) of a geom of ``role`` belonging to the ``robot``-th robot.

    A robot's links never touch each other (FCL checks self-collision) but touch every
    other robot's links and held objects; a held object never touches the gripper it is
    welded to. With one robot these are the bits 1 (arm), 2 (env), 4 (gripper), 8 (held).
    An object switches between ``env`` and ``held`` (``robot``: its holder).
    """
    others = 0
    for j in range(n_robots):
        if j != robot:
            others |= sum(_robot_bits(j))
    arm, gripper, held = _robot_bits(robot)
    if role == "env":
        return ENV_BIT, ENV_BIT | sum(sum(_robot_bits(j)[:2]) for j in range(n_robots))
    if role == "held":
        return held, arm | ENV_BIT | others
    return (arm if role == "arm" else gripper), ENV_BIT | others


@dataclass(frozen=True)
class SimObject:
    """One manipulable object in the MuJoCo model."""

    name: str
    body: int
    """MuJoCo body id."""
    qpos: int
    """Address of its free joint in ``qpos`` (position 3, then quaternion w, x, y, z)."""
    geoms: tuple[int, ...]
    """Its geom ids."""
    welds: dict[str, int]
    """Robot name -> id of the (inactive) weld equality tying it to that robot's
    end-effector body."""


@dataclass(frozen=True, eq=False)
class SimRobot:
    """One robot in the MuJoCo model: the indices that drive and read it."""

    name: str
    """The scene's robot name (``RobotSpec.name``)."""
    prefix: str
    """Prefix of its MuJoCo element names: ``""`` for a one-robot scene, else ``name/``."""
    joint_names: tuple[str, ...]
    """Planning joints, in configuration order (unprefixed, as plans name them)."""
    qpos: np.ndarray
    """``qpos`` address of each planning joint. Shape: (n_joints,)."""
    dof: np.ndarray
    """``qvel`` address of each planning joint. Shape: (n_joints,)."""
    position_actuators: np.ndarray
    """Actuator id tracking each joint's planned position. Shape: (n_joints,)."""
    velocity_actuators: np.ndarray
    """Actuator id tracking each joint's planned velocity. Shape: (n_joints,)."""
    tcp_site: int
    """Site at the end-effector link's origin (the planner's TCP)."""
    ee_body: int
    """Body of the end-effector link (welds attach here)."""


@dataclass(frozen=True, eq=False)
class SimModel:
    """The scene compiled for MuJoCo; ``model`` is a ``mujoco.MjModel``.

    ``joint_names``, ``qpos``, ... ``ee_body`` are the first robot's (the only one of a
    one-robot scene); :attr:`robots` has every robot's.
    """

    model: Any
    """The compiled ``mujoco.MjModel`` (the replay mutates weld data and collision bits)."""
    robots: tuple[SimRobot, ...]
    """Every robot, in scene order."""
    objects: dict[str, SimObject]
    geom_kind: np.ndarray
    """:class:`GeomKind` of every geom. Shape: (n_geoms,)."""
    geom_label: tuple[str, ...]
    """Link (prefixed as in the model), obstacle or object name of every geom."""
    geom_robot: np.ndarray
    """Index in :attr:`robots` of the robot each geom belongs to; -1 for the scene's.
    Shape: (n_geoms,)."""
    obstacle_geoms: dict[str, tuple[int, ...]]
    """Geom ids of each obstacle."""

    def robot_named(self, name: str) -> SimRobot:
        """The robot called ``name``; KeyError if there is none."""
        for r in self.robots:
            if r.name == name:
                return r
        raise KeyError(name)

    @property
    def joint_names(self) -> tuple[str, ...]:
        return self.robots[0].joint_names

    @property
    def qpos(self) -> np.ndarray:
        return self.robots[0].qpos

    @property
    def dof(self) -> np.ndarray:
        return self.robots[0].dof

    @property
    def position_actuators(self) -> np.ndarray:
        return self.robots[0].position_actuators

    @property
    def velocity_actuators(self) -> np.ndarray:
        return self.robots[0].velocity_actuators

    @property
    def tcp_site(self) -> int:
        return self.robots[0].tcp_site

    @property
    def ee_body(self) -> int:
        return self.robots[0].ee_body
