"""The robots of a scene file: one ``[robot]`` or several ``[[robots]]`` entries.

``[robot]`` is the one robot called :data:`SOLE_ROBOT`; each ``[[robots]]``
entry takes the same keys plus a ``name`` and an optional ``start_area``
(checked against the location graph by :func:`check_start_areas`, once the
graph is read).
"""

from __future__ import annotations

from pathlib import Path

from ltlmanip.errors import UnknownNameError
from ltlmanip.geometry import Pose
from ltlmanip.scene._fields import Table, resolve_file
from ltlmanip.scene._model import SOLE_ROBOT, RobotSpec

MAX_APPROACH = 2.0
"""Largest ``robot.approach`` (m): no arm backs off a grasp by more than a few metres."""

NAME_CHARACTERS = "letters, digits, _ or -"
"""What a robot name is made of (as a grasp name)."""


def read_robots(top: Table, check_files: bool) -> tuple[RobotSpec, ...]:
    """The scene's robots: ``(robot,)`` for ``[robot]``, every ``[[robots]]`` entry in order,
    ``()`` for a task-only scene. SceneError for both sections, an empty list, a bad or
    duplicate name."""
    if top.has("robot") and top.has("robots"):
        raise top.error(
            "robots",
            "give either [robot] (one robot) or [[robots]] entries (several robots), not both",
        )
    if top.has("robot"):
        return (_robot(top.table("robot"), check_files),)
    top.raw("robot", None)
    if not top.has("robots"):
        top.raw("robots", None)
        return ()
    tables = top.tables("robots")
    if not tables:
        raise top.error(
            "robots",
            'must list at least one robot: [[robots]] entries with a name, e.g. name = "left" '
            "(or omit it, and [robot], for a task-only scene)",
        )
    robots: list[RobotSpec] = []
    for t in tables:
        name = _name(t)
        for earlier in robots:
            if earlier.name == name:
                raise t.error("name", f"duplicate robot name {name!r} (names must be unique)")
        start_area = t.string("start_area") if t.has("start_area") else None
        t.raw("start_area", None)
        robots.append(_robot(t, check_files, name=name, start_area=start_area))
    return tuple(robots)


def check_start_areas(file: Path, robots: tuple[RobotSpec, ...], nodes: list[str]) -> None:
    """UnknownNameError for a ``[[robots]]`` entry whose ``start_area`` is no graph node."""
    for i, robot in enumerate(robots):
        if robot.start_area is not None and robot.start_area not in nodes:
            raise UnknownNameError(
                "graph node",
                robot.start_area,
                nodes,
                where=f"{file}: robots[{i}].start_area",
            )


def _name(t: Table) -> str:
    value = t.raw("name")
    if not isinstance(value, str) or not value:
        raise t.error(
            "name", f'must be a non-empty string of {NAME_CHARACTERS}, e.g. "left", got {value!r}'
        )
    if not value.replace("_", "").replace("-", "").isalnum() or not value.isascii():
        raise t.error("name", f"robot name {value!r} must be {NAME_CHARACTERS}")
    return value


def _robot(
    t: Table, check_files: bool, *, name: str = SOLE_ROBOT, start_area: str | None = None
) -> RobotSpec:
    urdf = resolve_file(t, "urdf", check_files)
    joints = t.strings("joints")
    if not joints:
        raise t.error("joints", "name at least one planning joint")
    if len(set(joints)) != len(joints):
        raise t.error("joints", f"duplicate joint names in {list(joints)}")
    start = t.vector("start", len(joints), [0.0] * len(joints))
    fixed = t.table("fixed_joints", {})
    fixed_values = {k: fixed.number(k) for k in list(fixed.data)}
    fixed.done()
    dirs = tuple((t.file.parent / d).resolve() for d in t.strings("package_dirs", []))
    spec = RobotSpec(
        urdf=urdf,
        base=t.pose("base", Pose()),
        ee_link=t.string("ee_link"),
        joints=joints,
        start=start,
        approach=t.number("approach", 0.08, positive=True, at_most=MAX_APPROACH, unit=" m"),
        package_dirs=dirs,
        fixed_joints=fixed_values,
        **_limits(t, joints),
        name=name,
        start_area=start_area,
    )
    t.done()
    return spec


def _limits(t: Table, joints: tuple[str, ...]) -> dict:
    """``acceleration_limits``, ``velocity_scale``, ``acceleration_scale`` of a robot.

    Joints without a value or a default are refused when a backend is built
    (task-only commands need no limits).
    """
    out: dict = {}
    if t.has("acceleration_limits"):
        limits = t.vector("acceleration_limits", len(joints))
        if not all(v > 0 for v in limits):
            raise t.error("acceleration_limits", f"must all be > 0, got {list(limits)}")
        out["acceleration_limits"] = limits
    for key in ("velocity_scale", "acceleration_scale"):
        value = t.number(key, 0.5, positive=True)
        if value > 1:
            raise t.error(key, f"must be in (0, 1], got {value}")
        out[key] = value
    return out
