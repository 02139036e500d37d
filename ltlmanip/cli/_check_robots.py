"""What ``ltlmanip check`` says about a scene with several robots: each robot, and which
(object, location) pairs each one reaches."""

from __future__ import annotations

from collections.abc import Mapping

ALL, NONE = "all", "-"
"""Reach table cells: every object has a pre-image there, or none has."""


def robot_lines(scene) -> list[str]:
    """One line per robot: name, URDF, gripper, joints, base and start area."""
    lines = [f"robots ({len(scene.robots)}):"]
    for r in scene.robots:
        base = ", ".join(f"{v:g}" for v in r.base.xyz)
        lines.append(
            f"  {r.name}: {r.urdf.name}, ee {r.ee_link}, {len(r.joints)} joints "
            f"({', '.join(r.joints)}), approach {r.approach:g} m, base at ({base}), "
            f"starts at {scene.start_area_of(r)}"
        )
    return lines


def start_areas(scene) -> str:
    """``left starts at IL, right at IR``."""
    first, *rest = scene.robots
    parts = [f"{first.name} starts at {scene.start_area_of(first)}"]
    parts += [f"{r.name} at {scene.start_area_of(r)}" for r in rest]
    return ", ".join(parts)


def reach_table(scene, reached: Mapping[str, Mapping[str, frozenset[str]]]) -> list[str]:
    """The reach table: a row per location, a column per robot (``all``, ``-`` or the objects
    it has a pre-image for there), and who reaches it (``left only``, ``both``, ...).

    ``reached[robot][location]``: the objects whose grasp/place pre-image ``robot`` has at
    ``location``.
    """
    names = list(scene.robot_names)
    objects = frozenset(o.name for o in scene.objects)
    width = max(len("location"), *(len(loc.name) for loc in scene.locations))
    cells = {
        (r, loc.name): _cell(reached[r][loc.name], objects)
        for r in names
        for loc in scene.locations
    }
    widths = {r: max(len(r), *(len(cells[r, loc.name]) for loc in scene.locations)) for r in names}
    lines = [
        "reach: the objects each robot has a grasp/place pre-image for (by IK), per location:",
        "  " + "  ".join([f"{'location':<{width}}", *(f"{r:<{widths[r]}}" for r in names), "who"]),
    ]
    for loc in scene.locations:
        row = [f"{loc.name:<{width}}"] + [f"{cells[r, loc.name]:<{widths[r]}}" for r in names]
        row.append(_who([r for r in names if reached[r][loc.name]], len(names)))
        lines.append("  " + "  ".join(row))
    return lines


def _cell(objs: frozenset[str], objects: frozenset[str]) -> str:
    if not objs:
        return NONE
    return ALL if objs == objects else ", ".join(sorted(objs))


def _who(robots: list[str], n: int) -> str:
    """Who of the scene's ``n`` robots reaches a location: ``left only``, ``both``, ..."""
    if not robots:
        return "no robot"
    if n == 1:
        return robots[0]
    if len(robots) == 1:
        return f"{robots[0]} only"
    if len(robots) == n:
        return "both" if n == 2 else "all robots"
    return ", ".join(robots)
