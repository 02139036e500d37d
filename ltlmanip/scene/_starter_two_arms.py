"""The starter scene with two arms (``ltlmanip new-scene --robots 2``).

Two arms, ``left`` at y = +0.4 m and ``right`` at y = -0.4 m, stand at one
long table. Its spots form three zones: the left end (the left arm's only),
a shared middle (both arms reach it) and the right end (the right arm's
only). Spots are numbered from the left end to the right end; the objects start
on the first ones and the last one is labelled ``goal``, so the sample task
hands ``item1`` over through the middle.
"""

from __future__ import annotations

from ltlmanip.scene._generate import _box, _fmt, _location, _object
from ltlmanip.scene._generate_two_arms import AREA_HEIGHT, _robot_entry

ARM_Y = 0.4
"""|y| (m) of each arm's base; the left arm is at +y."""

_END_ROWS = (0.42, 0.60)
"""x (m) of the two rows of spots at each end."""
_END_Y, _END_STEP = 0.5, 0.16
"""|y| (m) of an end's innermost spots, and the step outwards to the next pair."""
_MIDDLE = {
    1: [(0.45, 0.0)],
    2: [(0.40, 0.09), (0.40, -0.09)],
    3: [(0.40, 0.16), (0.48, 0.0), (0.40, -0.16)],
}
"""Spots of the shared middle, by how many there are."""

_PALETTE = ((0.85, 0.3, 0.2), (0.2, 0.6, 0.3), (0.2, 0.4, 0.85), (0.9, 0.7, 0.1), (0.6, 0.3, 0.7))


def zone_sizes(n_locations: int) -> tuple[int, int, int]:
    """(left end, middle, right end) spots of a two-arm starter table with ``n_locations``."""
    middle = 1 if n_locations <= 5 else 2 if n_locations <= 8 else 3
    left = (n_locations - middle + 1) // 2
    return left, middle, n_locations - middle - left


def _end(n: int, sign: int) -> list[tuple[float, float]]:
    """``n`` spots at one end (``sign`` +1: left, -1: right), in pairs from the middle out."""
    return [(_END_ROWS[i % 2], sign * (_END_Y + _END_STEP * (i // 2))) for i in range(n)]


def two_arm_spots(n_locations: int) -> list[tuple[float, float]]:
    """The (x, y) of every spot along the table from its left end to its right end."""
    left, middle, right = zone_sizes(n_locations)
    return _end(left, 1)[::-1] + _MIDDLE[middle] + _end(right, -1)


def _entries(robot) -> str:
    out = []
    for name, y, area in (("left", ARM_Y, "IL"), ("right", -ARM_Y, "IR")):
        kwargs = {"urdf": robot.urdf}
        if robot.bundled is None:
            kwargs |= {"ee_link": robot.ee_link, "joints": robot.joints, "start": robot.start}
            kwargs["fixed"] = ""
        out.append(_robot_entry(name, y, area, **kwargs))
    guess = (
        "# Guessed from the URDF: check the gripper frame, the planning joints, the start and\n"
        "# where the bases stand (each arm should reach the middle and its own end).\n"
        if robot.bundled is None
        else ""
    )
    return guess + "".join(out)


def two_arm_starter_scene(name: str, robot, *, n_locations: int, n_objects: int) -> str:
    """The text of the two-arm starter scene (sizes already checked)."""
    spots = two_arm_spots(n_locations)
    left, middle, _ = zone_sizes(n_locations)
    names = [f"L{i + 1}" for i in range(n_locations)]
    left_names, right_names = names[: left + middle], names[left:]
    parts = [
        f"# {name}: a starter scene with two arms, written by `ltlmanip new-scene --robots 2`.\n"
        "# Edit it freely; `ltlmanip check` explains any mistake and shows which arm reaches\n"
        "# which location. Format: docs/scene-format.md. Units are metres and radians;\n"
        "# paths are relative to this file.\n\n",
        f'name = "{name}"\n',
        f'description = "Starter scene with two arms: {n_objects} objects, {n_locations} '
        'locations"\n',
        'labels = ["goal"]\n\n',
        "# The robots: one [[robots]] entry each, with a unique name, the keys a [robot] has,\n"
        "# and the graph node it starts at (start_area). left stands at +y, right at -y.\n",
        _entries(robot),
        '[planner]\nplanner = "KPIECE1"\nquery_time = 2.0\ntime_limit = 120.0\n'
        "resolution = 0.002\n",
        "\n# Static obstacles the motions must avoid (box, cylinder, sphere or mesh).",
        _box("table", (0.52, 0.0, -0.02), (0.6, 2.0, 0.04), (0.55, 0.4, 0.25)),
        f"\n# Locations: {', '.join(names[:left])} at the left end (the left arm's), "
        f"{', '.join(names[left : left + middle])} in the middle\n# (both arms'), the rest at "
        "the right end (the right arm's). pose = T_world_object.",
    ]
    for i, xy in enumerate(spots):
        parts.append(_location(names[i], xy, ["goal"] if i == n_locations - 1 else []))
    parts.append(
        "\n# Objects: geometry, the location they start at, and the grasp (T_object_gripper,\n"
        "# here top-down, fingertips 2.5 cm above the centre)."
    )
    for j in range(n_objects):
        parts.append(_object(f"item{j + 1}", names[j], _PALETTE[j % len(_PALETTE)]))
    edges = [f'["IL", "{n}"]' for n in left_names] + [f'["IR", "{n}"]' for n in right_names]
    parts.append(
        "\n# The location graph: each arm's start area joined to the locations it reaches.\n"
        '[graph]\nareas = ["IL", "IR"]\n'
        f"edges = [{', '.join(edges)}]\n"
        'start = "IL"\n'
        f"area_positions = {{ IL = {_fmt((0.45, ARM_Y, AREA_HEIGHT))}, "
        f"IR = {_fmt((0.45, -ARM_Y, AREA_HEIGHT))} }}\n"
    )
    return "".join(parts)


def two_arm_starter_spec(scene_file: str, n_objects: int) -> str:
    """A sample spec for :func:`two_arm_starter_scene`: item1 from the left end to the goal."""
    lines = [
        f"# A sample task for {scene_file}: bring item1 to the location labelled goal.",
        "# item1 starts at the left end and the goal is at the right end: the left arm",
        "# puts it down in the middle and the right arm takes it on from there.",
        "# Syntax: docs/spec-language.md. Atoms are obj@label; F = eventually, & = and,",
        "# ! = not, U = until, X = next. Other tasks to try:",
    ]
    if n_objects >= 2:
        lines.append("#   F (item2@goal & F item1@goal)      item2 to the goal first, then item1")
    else:
        lines.append("#   F (item1@goal & F !item1@goal)     bring it there, then take it away")
    lines.append("F item1@goal")
    return "\n".join(lines) + "\n"
