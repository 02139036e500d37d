"""Write the two-arm scenes (issue 22): two Pandas side by side at one long table.

Both arms stand at x = 0 facing +x, ``left`` at +y and ``right`` at -y, each
in the Panda's ready pose, with its own start area (``IL``, ``IR``) above the
table in front of it. The location graph joins each area to the locations
its arm reaches (so the graph says what each arm is for; the loop still
learns each pair's controller by IK). :func:`two_arm_scenes` and
:func:`two_arm_specs` return file name -> text; ``python -m
ltlmanip.scene._generate`` writes them with the other bundled scenes, and
``tests/test_scene_two_arms.py`` checks every reach claim below by IK.
"""

from __future__ import annotations

from ltlmanip.scene._generate import (
    HEIGHT,
    PANDA_JOINTS,
    PANDA_START,
    _box,
    _fmt,
    _object,
)
from ltlmanip.scene._generate_hard import _header, _location

WOOD = (0.55, 0.4, 0.25)
AREA_HEIGHT = 0.35
"""z (m) of a start area's position: above the table, in front of its arm."""


def _robot_entry(
    name: str,
    y: float,
    area: str,
    *,
    urdf: str = "robots/panda.urdf",
    ee_link: str = "panda_tcp",
    joints: tuple[str, ...] = tuple(PANDA_JOINTS),
    start: tuple[float, ...] = tuple(PANDA_START),
    fixed: str = "{ panda_finger_joint1 = 0.04 }",
) -> str:
    """One ``[[robots]]`` entry: an arm at (0, ``y``, 0) facing +x, starting at ``area``
    (default: the bundled Panda, in its ready pose, gripper open)."""
    names = ", ".join(f'"{j}"' for j in joints)
    return (
        f'[[robots]]\nname = "{name}"\n'
        f'urdf = "{urdf}"\n'
        f'ee_link = "{ee_link}"\n'
        f"base = {{ xyz = [0.0, {y:g}, 0.0], rpy = [0.0, 0.0, 0.0] }}\n"
        f"joints = [{names}]\n"
        f"start = {_fmt(start)}\n"
        "approach = 0.08\n"
        + (f"fixed_joints = {fixed}\n" if fixed else "")
        + f'start_area = "{area}"\n\n'
    )


_PLANNER = (
    '[planner]\nplanner = "KPIECE1"\nquery_time = 2.0\ntime_limit = 120.0\nresolution = 0.002\n'
)


def _graph(left: list[str], right: list[str], y_left: float, y_right: float) -> str:
    """``IL`` joined to the ``left`` locations, ``IR`` to the ``right`` ones; ``IL`` is the
    graph's start (each robot names its own ``start_area``)."""
    edges = [f'["IL", "{n}"]' for n in left] + [f'["IR", "{n}"]' for n in right]
    rows = ",\n  ".join(", ".join(edges[i : i + 5]) for i in range(0, len(edges), 5))
    return (
        '\n[graph]\nareas = ["IL", "IR"]\n'
        f"edges = [\n  {rows},\n]\n"
        'start = "IL"\n'
        f"area_positions = {{ IL = {_fmt((0.45, y_left, AREA_HEIGHT))}, "
        f"IR = {_fmt((0.45, y_right, AREA_HEIGHT))} }}\n"
    )


# -- serving ---------------------------------------------------------------------------------
SERVING_LEFT_Y, SERVING_RIGHT_Y = 0.2, -0.4
"""Base y (m) of the two arms at the serving table."""

SERVING_SPOTS: dict[str, tuple[float, float, list[str]]] = {
    # left end: customer 1, reached by the left arm only
    "T1": (0.40, 0.50, ["cus1"]),
    "T2": (0.56, 0.42, ["cus1"]),
    # middle: where the objects start; both arms reach it
    "T3": (0.40, 0.12, []),
    "T4": (0.56, 0.04, []),
    "T5": (0.40, -0.05, []),
    # right end: customer 2 and the trash, in front of the right arm; both reach it
    "T6": (0.56, -0.14, ["cus2"]),
    "T7": (0.42, -0.24, ["cus2"]),
    "T8": (0.56, -0.32, ["trash"]),
}
"""Location -> (x, y, labels) of the serving table, left end to right end."""

SERVING_RIGHT_REACHES = ("T3", "T4", "T5", "T6", "T7", "T8")
"""Locations the right arm reaches (the left arm reaches every one)."""


def serving_two_arms_scene() -> str:
    """The serving φ4 task on a long table with two arms.

    The left arm reaches every location, so one arm alone can do the task
    (the right one parked); customer 1 (T1, T2) is out of the right arm's
    reach. The objects start in the middle, which both reach, and customer 2
    and the trash are at the right end, which both reach too: the right arm
    serves customer 2 and trashes the can while the left serves customer 1.
    """
    text = [
        _header(
            "serving_two_arms",
            "Serving table with two arms: trash the can, serve snack and tip jar to both "
            "customers; customer 1 (T1, T2) only the left arm reaches",
            ["cus1", "cus2", "trash"],
        ),
        _robot_entry("left", SERVING_LEFT_Y, "IL"),
        _robot_entry("right", SERVING_RIGHT_Y, "IR"),
        _PLANNER,
        _box("table", (0.55, 0.0, -0.02), (0.8, 1.6, 0.04), WOOD),
    ]
    for name, (x, y, labels) in SERVING_SPOTS.items():
        text.append(_location(name, (x, y, HEIGHT / 2), labels))
    text += [_object("can", "T3"), _object("snack", "T4"), _object("tipjar", "T5")]
    text.append(
        _graph(list(SERVING_SPOTS), list(SERVING_RIGHT_REACHES), SERVING_LEFT_Y, SERVING_RIGHT_Y)
    )
    return "".join(text)


SERVING_SPEC = """\
# phi4 (thesis 5.3) on the two-arm serving table: trash the can, serve the
# snack to both customers and the tip jar to each after the snack. The same
# formula as specs/serving_phi4.ltl. Customer 1 is the left arm's only; the
# right arm can serve customer 2 and trash the can at the same time.
F( can@trash
   & F(snack@cus1 & F tipjar@cus1)
   & F(snack@cus2 & F tipjar@cus2) )
"""


# -- sorting ---------------------------------------------------------------------------------
SORTING_LEFT_Y, SORTING_RIGHT_Y = 0.4, -0.4
"""Base y (m) of the two arms at the sorting table."""

TRAY = 0.01
"""Thickness (m) of the flat tray under each bin; objects in a bin rest on it."""

SORTING_BINS: dict[str, tuple[float, float]] = {
    "B1": (0.45, 0.50),
    "B2": (0.45, 0.68),
    "B3": (0.45, 0.86),
    "B4": (0.45, -0.50),
    "B5": (0.45, -0.68),
    "B6": (0.45, -0.86),
}
"""Bin location -> (x, y): ``B1``-``B3`` at the left end (left arm only), ``B4``-``B6`` at
the right end (right arm only). Bin ``Bk`` carries the label ``bink``."""

SORTING_MIDDLE: dict[str, tuple[float, float]] = {
    "M1": (0.40, 0.10),
    "M2": (0.40, -0.10),
    "M3": (0.58, 0.0),
}
"""The middle zone, free at the start, both arms reach: objects change hands here."""

SORTING_START = {"o2": "B1", "o3": "B2", "o4": "B3", "o5": "B4", "o6": "B5", "o1": "B6"}
"""Object -> the bin it starts in: each object one bin before its own, the two ends joined
through the middle. o4 (B3 -> B4) and o1 (B6 -> B1) start at the other end from their bin
(a handover through the middle); the others move along their own end once their bin is
emptied."""

_SORT_COLORS = {
    "o1": (0.85, 0.3, 0.2),
    "o2": (0.2, 0.6, 0.3),
    "o3": (0.2, 0.4, 0.85),
    "o4": (0.9, 0.7, 0.1),
    "o5": (0.6, 0.3, 0.7),
    "o6": (0.1, 0.7, 0.8),
}


def sorting_two_arms_scene() -> str:
    """Six objects sorted into six bins, three at each end of the table.

    Each arm reaches only its own end's bins and the middle. Every bin is
    full at the start, each object in the bin before its own (o1 in the last):
    o4 and o1 must cross to the other end (put down in the middle by one arm,
    picked up there by the other), and the other four move one bin along
    their own end once it is emptied, so each arm has four carries to do.
    """
    bins = [f"bin{k}" for k in range(1, 7)]
    text = [
        _header(
            "sorting_two_arms",
            "Sorting table with two arms: six objects into bins bin1-bin6; each arm reaches "
            "its own end's three bins and the middle (M1-M3), where o1 and o4 change hands",
            bins,
        ),
        _robot_entry("left", SORTING_LEFT_Y, "IL"),
        _robot_entry("right", SORTING_RIGHT_Y, "IR"),
        _PLANNER,
        _box("table", (0.5, 0.0, -0.02), (0.6, 2.1, 0.04), WOOD),
    ]
    for k, (x, y) in enumerate(SORTING_BINS.values(), start=1):
        text.append(_box(f"tray{k}", (x, y, TRAY / 2), (0.1, 0.1, TRAY), _SORT_COLORS[f"o{k}"]))
    for k, (name, (x, y)) in enumerate(SORTING_BINS.items(), start=1):
        text.append(_location(name, (x, y, TRAY + HEIGHT / 2), [f"bin{k}"]))
    for name, (x, y) in SORTING_MIDDLE.items():
        text.append(_location(name, (x, y, HEIGHT / 2), []))
    for obj in sorted(SORTING_START):
        text.append(_object(obj, SORTING_START[obj], _SORT_COLORS[obj]))
    middle = list(SORTING_MIDDLE)
    text.append(
        _graph(
            ["B1", "B2", "B3", *middle],
            ["B4", "B5", "B6", *middle],
            SORTING_LEFT_Y,
            SORTING_RIGHT_Y,
        )
    )
    return "".join(text)


SORTING_SPEC = """\
# Sort the six objects into their bins (bin k at location Bk). Every bin is
# full at the start, each object in the bin before its own: o4 (in B3, left)
# and o1 (in B6, right) start at the other end of the table from their bin,
# which the other arm alone reaches, so each is handed over through the
# middle (M1-M3); the others move one bin along once their bin is emptied.
F( o1@bin1 & o2@bin2 & o3@bin3 & o4@bin4 & o5@bin5 & o6@bin6 )
"""


def two_arm_scenes() -> dict[str, str]:
    """File name -> text of the two-arm scenes."""
    return {
        "serving_two_arms.toml": serving_two_arms_scene(),
        "sorting_two_arms.toml": sorting_two_arms_scene(),
    }


def two_arm_specs() -> dict[str, str]:
    """File name -> text of the two-arm scenes' specs."""
    return {"serving_two_arms.ltl": SERVING_SPEC, "sorting_two_arms.ltl": SORTING_SPEC}
