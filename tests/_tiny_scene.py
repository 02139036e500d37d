"""Tiny scenes built in code (no TOML) for the abstraction and planning tests."""

from __future__ import annotations

from ltlmanip.geometry import Pose
from ltlmanip.scene import Cylinder, Location, LocationGraph, Scene, SceneObject


def tiny_scene(
    labels: list[list[str]],
    objects: list[tuple[str, int]],
    *,
    areas: tuple[str, ...] = ("I",),
    edges: tuple[tuple[str, str], ...] | None = None,
    start: str = "I",
) -> Scene:
    """Locations T1..Tn with the given labels; objects (name, 0-based initial location)."""
    locations = tuple(
        Location(f"T{i + 1}", Pose((0.5, 0.2 * i, 0.06)), frozenset(labs))
        for i, labs in enumerate(labels)
    )
    if edges is None:
        edges = tuple((areas[0], loc.name) for loc in locations)
    return Scene(
        name="tiny",
        description="",
        path=None,
        robot=None,
        obstacles=(),
        locations=locations,
        objects=tuple(
            SceneObject(name, Cylinder(0.03, 0.12), f"T{at + 1}", Pose()) for name, at in objects
        ),
        graph=LocationGraph(areas, edges),
        start_area=start,
    )
