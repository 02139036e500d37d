"""Tiny scenes with several robots, built in code, for the joint abstraction and search.

The robots are task-only stand-ins: the abstraction reads their names and
start areas, never their URDF, so a dummy path does.
"""

from __future__ import annotations

import random
from dataclasses import replace
from pathlib import Path

from _random_problems import random_scene
from _tiny_scene import tiny_scene

from ltlmanip.geometry import Pose
from ltlmanip.scene import RobotSpec, Scene


def dummy_robot(name: str, start_area: str | None = None) -> RobotSpec:
    """A robot the task planner can name (its URDF is never loaded)."""
    return RobotSpec(
        urdf=Path("/nonexistent/dummy.urdf"),
        base=Pose(),
        ee_link="ee",
        joints=(),
        start=(),
        name=name,
        start_area=start_area,
    )


def with_robots(scene: Scene, *robots: tuple[str, str | None]) -> Scene:
    """``scene`` with robots (name, start area or None for the scene's start)."""
    specs = tuple(dummy_robot(name, start) for name, start in robots)
    return replace(scene, robot=specs[0], robots=specs)


def two_arm_scene(
    labels: list[list[str]],
    objects: list[tuple[str, int]],
    *,
    starts: tuple[str | None, str | None] = (None, None),
    **kw,
) -> Scene:
    """:func:`tiny_scene` with robots ``left`` and ``right`` (start areas ``starts``)."""
    scene = tiny_scene(labels, objects, **kw)
    return with_robots(scene, ("left", starts[0]), ("right", starts[1]))


def random_two_arm_scene(rng: random.Random) -> Scene:
    """A random small scene (``random_scene``) with two robots: the first at the scene's
    start, the second at another area (when there is one, or when the start is a location)
    or there too."""
    scene = random_scene(rng)
    areas = scene.graph.areas
    second = areas[-1] if len(areas) > 1 and rng.random() < 0.5 else None
    if scene.start_area not in areas:
        second = rng.choice(areas)
    return with_robots(scene, ("left", None), ("right", second))
