"""A compiled MuJoCo model of a scene, with the indices the replay needs."""

from __future__ import annotations

import enum
from dataclasses import dataclass
from typing import Any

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


class Bits(enum.IntFlag):
    """Collision bit masks: robot links never touch each other (FCL checks self-collision);
    a held object never touches the gripper it is welded to."""

    ARM = 1
    ENV = 2
    GRIPPER = 4
    HELD = 8


CONTACT_BITS: dict[str, tuple[int, int]] = {
    "arm": (Bits.ARM, Bits.ENV),
    "gripper": (Bits.GRIPPER, Bits.ENV),
    "env": (Bits.ENV, Bits.ARM | Bits.ENV | Bits.GRIPPER),
    "held": (Bits.HELD, Bits.ARM | Bits.ENV),
}
"""(contype, conaffinity) of each role; an object switches between ``env`` and ``held``."""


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
    weld: int
    """Id of the (inactive) weld equality tying it to the end-effector body."""


@dataclass(frozen=True, eq=False)
class SimModel:
    """The scene compiled for MuJoCo; ``model`` is a ``mujoco.MjModel``."""

    model: Any
    """The compiled ``mujoco.MjModel`` (the replay mutates weld data and collision bits)."""
    joint_names: tuple[str, ...]
    """Planning joints, in configuration order."""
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
    objects: dict[str, SimObject]
    geom_kind: np.ndarray
    """:class:`GeomKind` of every geom. Shape: (n_geoms,)."""
    geom_label: tuple[str, ...]
    """Link, obstacle or object name of every geom."""
    obstacle_geoms: dict[str, tuple[int, ...]]
    """Geom ids of each obstacle."""
