"""A commented scene and spec to start a new problem from (``ltlmanip new-scene``).

Built from the same pieces as the bundled scenes (:mod:`ltlmanip.scene._generate`):
a table in front of the robot, ``n_locations`` spots on it in two rows, the last
one labelled ``goal``, and ``n_objects`` cylinders on the first spots.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ltlmanip.errors import InputError
from ltlmanip.scene._generate import (
    PANDA_JOINTS,
    PANDA_START,
    _box,
    _fmt,
    _location,
    _object,
    _robot,
)
from ltlmanip.scene._starter_two_arms import two_arm_starter_scene, two_arm_starter_spec

MAX_LOCATIONS = 12
"""Most spots the starter table holds (two rows, 0.15 m or more apart)."""
MAX_ROBOTS = 2
"""Most arms a starter scene has (two: side by side at one table)."""

_PALETTE = ((0.85, 0.3, 0.2), (0.2, 0.6, 0.3), (0.2, 0.4, 0.85), (0.9, 0.7, 0.1), (0.6, 0.3, 0.7))


@dataclass(frozen=True)
class StarterRobot:
    """The ``[robot]`` of a starter scene."""

    urdf: str
    """URDF path as written in the scene file (relative to it, or absolute)."""
    joints: tuple[str, ...]
    """Planning joints, in order."""
    start: tuple[float, ...]
    """Start configuration, one value per joint (rad or m)."""
    ee_link: str = "panda_tcp"
    """Gripper frame the grasp poses are given in."""
    bundled: str | None = None
    """``panda`` or ``panda_rail`` for a bundled robot, None for the user's own URDF."""


def bundled_robot(name: str, urdf: str) -> StarterRobot:
    """The bundled ``panda`` or ``panda_rail`` with its URDF at ``urdf``."""
    if name == "panda_rail":
        return StarterRobot(
            urdf=urdf, joints=("rail_joint", *PANDA_JOINTS), start=(0.0, *PANDA_START), bundled=name
        )
    return StarterRobot(
        urdf=urdf, joints=tuple(PANDA_JOINTS), start=tuple(PANDA_START), bundled=name
    )


def _check_sizes(n_locations: int, n_objects: int, n_robots: int, robot: StarterRobot) -> None:
    if not 1 <= n_robots <= MAX_ROBOTS:
        raise InputError(f"--robots must be 1 to {MAX_ROBOTS}, got {n_robots}")
    if n_robots > 1 and robot.bundled == "panda_rail":
        raise InputError(
            f"--robots {n_robots} puts the arms side by side at one table: use --robot panda "
            "(or your own URDF); panda_rail's 3 m rail leaves no room for a second arm"
        )
    least = 3 if n_robots > 1 else 2
    if not least <= n_locations <= MAX_LOCATIONS:
        why = " (with two arms: the left end, the middle and the right end)" if least == 3 else ""
        raise InputError(f"--locations must be {least} to {MAX_LOCATIONS}{why}, got {n_locations}")
    if not 1 <= n_objects < n_locations:
        raise InputError(
            f"--objects must be 1 to {n_locations - 1} (fewer than the {n_locations} "
            f"locations, so there is room to move), got {n_objects}"
        )


def _spots(n: int, half_width: float) -> list[tuple[float, float]]:
    """``n`` spots in two rows (x = 0.42, 0.62 m) spread over y in [-half_width, half_width]."""
    cols = math.ceil(n / 2)
    ys = (
        [0.0] if cols == 1 else [-half_width + 2 * half_width * c / (cols - 1) for c in range(cols)]
    )
    return [(x, y) for y in ys for x in (0.42, 0.62)][:n]


def _robot_section(robot: StarterRobot) -> str:
    if robot.bundled is not None:
        return _robot(robot.urdf, list(robot.joints), list(robot.start))
    names = ", ".join(f'"{j}"' for j in robot.joints)
    return (
        "[robot]\n"
        f'urdf = "{robot.urdf}"\n'
        "# Guessed from the URDF: check the gripper frame, the planning joints and the start.\n"
        f'ee_link = "{robot.ee_link}"\n'
        "base = { xyz = [0.0, 0.0, 0.0], rpy = [0.0, 0.0, 0.0] }\n"
        f"joints = [{names}]\n"
        f"start = {_fmt(robot.start)}\n"
        "approach = 0.08\n"
        '# package_dirs = ["meshes"]   # where package:// mesh URIs are found\n'
        "# fixed_joints = { finger_joint = 0.04 }   # e.g. hold the gripper open\n\n"
        "[planner]\n"
        'planner = "KPIECE1"\nquery_time = 2.0\ntime_limit = 120.0\nresolution = 0.002\n'
    )


def starter_scene(
    name: str, robot: StarterRobot, *, n_locations: int, n_objects: int, n_robots: int = 1
) -> str:
    """The text of a commented starter scene (TOML) with ``n_robots`` arms; InputError for
    sizes out of range."""
    _check_sizes(n_locations, n_objects, n_robots, robot)
    if n_robots == 2:
        return two_arm_starter_scene(name, robot, n_locations=n_locations, n_objects=n_objects)
    rail = robot.bundled == "panda_rail"
    half = 1.2 if rail else 0.4
    spots = _spots(n_locations, half)
    table_y = 2 * half + 0.4
    parts = [
        f"# {name}: a starter scene written by `ltlmanip new-scene`. Edit it freely;\n"
        "# `ltlmanip check` explains any mistake. Format: docs/scene-format.md.\n"
        "# Units are metres and radians; paths are relative to this file.\n\n",
        f'name = "{name}"\n',
        f'description = "Starter scene: {n_objects} objects, {n_locations} locations"\n',
        "# Labels the spec's atoms obj@label may use (a location can carry several).\n",
        'labels = ["goal"]\n\n',
        "# The robot: its URDF, the gripper frame (ee_link) and the joints OMPL plans for.\n",
        _robot_section(robot),
        "\n# Static obstacles the motions must avoid (box, cylinder, sphere or mesh).",
        _box("table", (0.52, 0.0, -0.02), (0.6, table_y, 0.04), (0.55, 0.4, 0.25)),
        "\n# Locations: where objects can rest. pose = T_world_object of an object placed there.",
    ]
    for i, xy in enumerate(spots):
        labels = ["goal"] if i == n_locations - 1 else []
        parts.append(_location(f"L{i + 1}", xy, labels))
    parts.append(
        "\n# Objects: geometry, the location they start at, and the grasp (T_object_gripper,\n"
        "# here top-down, fingertips 2.5 cm above the centre)."
    )
    for j in range(n_objects):
        parts.append(_object(f"item{j + 1}", f"L{j + 1}", _PALETTE[j % len(_PALETTE)]))
    parts.append(
        "\n# The location graph: the gripper moves between locations through area I.\n"
        '[graph]\nstart = "I"\narea_positions = { I = [0.5, 0.0, 0.35] }\n'
    )
    return "".join(parts)


def starter_spec(scene_file: str, n_objects: int, *, n_robots: int = 1) -> str:
    """A sample co-safe LTL spec for :func:`starter_scene` (``F item1@goal`` and examples)."""
    if n_robots == 2:
        return two_arm_starter_spec(scene_file, n_objects)
    lines = [
        f"# A sample task for {scene_file}: bring item1 to the location labelled goal.",
        "# Syntax: docs/spec-language.md. Atoms are obj@label; F = eventually, & = and,",
        "# ! = not, U = until, X = next. Other tasks to try:",
    ]
    if n_objects >= 2:
        lines.append("#   F (item2@goal & F item1@goal)      item2 to the goal first, then item1")
        lines.append("#   !item2@goal U item1@goal           item1 there before item2 ever is")
    else:
        lines.append("#   F (item1@goal & F !item1@goal)     bring it there, then take it away")
    lines.append("F item1@goal")
    return "\n".join(lines) + "\n"
