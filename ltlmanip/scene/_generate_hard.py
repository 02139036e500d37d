"""Write the hard-scene suite: scenes where geometry matters (grasp sets, reach, clutter).

Each scene comes with its spec; :func:`hard_scenes` and :func:`hard_specs`
return file name -> text, and ``python -m ltlmanip.scene._generate`` writes
them with the thesis scenes. ``docs/hard-scenes.md`` shows a picture of each.
"""

from __future__ import annotations

from ltlmanip.scene._generate import (
    HEIGHT,
    PANDA_JOINTS,
    PANDA_START,
    RADIUS,
    _box,
    _cylinder_obstacle,
    _fmt,
    _robot,
)

TOP = '{ name = "top", xyz = [0.0, 0.0, 0.025], rpy = [3.14159265, 0.0, 0.0] }'
"""Top-down grasp: gripper z down, TCP 2.5 cm above the object centre."""
SIDE = (
    '{ name = "side", xyz = [0.0, 0.0, 0.0], rpy = [3.14159265, -1.57079633, 0.0], '
    'retreat = "back" }'
)
"""Side grasp: gripper z along the object's x axis (away from the robot), gripper x up;
the pre-image is backed out horizontally."""
WOOD = (0.55, 0.4, 0.25)


def _location(name: str, xyz, labels: list[str]) -> str:
    labs = ", ".join(f'"{lab}"' for lab in labels)
    return f'\n[[locations]]\nname = "{name}"\npose = {{ xyz = {_fmt(xyz)} }}\nlabels = [{labs}]\n'


def _object(name: str, initial: str, color, grasps: list[str], radius: float = 0.03) -> str:
    return (
        f'\n[[objects]]\nname = "{name}"\n'
        f'geometry = {{ type = "cylinder", radius = {radius:g}, length = {HEIGHT:g} }}\n'
        f'initial = "{initial}"\ngrasps = [\n'
        + "".join(f"  {g},\n" for g in grasps)
        + f"]\ncolor = {_fmt(color)}\n"
    )


def _header(name: str, description: str, labels: list[str]) -> str:
    labs = ", ".join(f'"{lab}"' for lab in labels)
    return f'name = "{name}"\ndescription = "{description}"\nlabels = [{labs}]\n\n'


def _table() -> str:
    return _box("table", (0.6, 0.0, -0.02), (0.9, 1.6, 0.04), WOOD)


def shelf_scene() -> str:
    """A two-level shelf ahead, a counter to the right; objects start on the counter.

    The upper level is too low under the top board for the top-down grasp;
    the side grasp fits there (and on the counter), so carrying an object up
    needs the side grasp from the start. The lower level takes the top grasp.
    """
    x0, y0, depth, width = 0.74, 0.15, 0.24, 0.44
    board, top = 0.54, 0.77
    text = [
        _header(
            "shelf",
            "Two-level shelf: only the side grasp fits under the top board of the upper level",
            ["upper", "lower", "tray"],
        ),
        _robot("robots/panda.urdf", PANDA_JOINTS, PANDA_START),
        _table(),
        _box("shelf_board", (x0, y0, board - 0.01), (depth, width, 0.02), WOOD),
        _box("shelf_top", (x0, y0, top + 0.01), (depth, width, 0.02), WOOD),
        _box(
            "shelf_back",
            (x0 + depth / 2 + 0.01, y0, (top + 0.02) / 2),
            (0.02, width, top + 0.02),
            WOOD,
        ),
        _box("counter", (0.4, -0.32, (counter := 0.48) / 2), (0.3, 0.3, counter), (0.5, 0.5, 0.55)),
    ]
    for side, dy in (("left", -width / 2 - 0.01), ("right", width / 2 + 0.01)):
        text.append(
            _box(f"shelf_{side}", (x0, y0 + dy, (top + 0.02) / 2), (depth, 0.02, top + 0.02), WOOD)
        )
    text += [
        _location("C1", (0.4, -0.39, counter + HEIGHT / 2), []),
        _location("C2", (0.4, -0.25, counter + HEIGHT / 2), []),
        _location("U1", (x0 - 0.03, y0, board + HEIGHT / 2), ["upper"]),
        _location("L1", (x0 - 0.03, y0, HEIGHT / 2), ["lower"]),
        _location("T1", (0.4, 0.05, HEIGHT / 2), ["tray"]),
        _object("can", "C1", (0.15, 0.15, 0.15), [TOP, SIDE]),
        _object("cup", "C2", (0.9, 0.9, 0.9), [TOP, SIDE]),
        '\n[graph]\nstart = "I"\narea_positions = { I = [0.45, 0.0, 0.45] }\n',
    ]
    return "".join(text)


def cabinet_scene() -> str:
    """A cabinet whose front wall leaves a doorway; its one spot is reached through it.

    The cup starts inside and must come out before the can goes in: the arm
    reaches through the doorway with the side grasp (the cabinet's top rules
    out the top-down one).
    """
    x_front, x_back, half, floor, ceiling, door = 0.6, 0.84, 0.3, 0.5, 0.8, 0.17
    grey = (0.5, 0.5, 0.55)
    mid_x, h = (x_front + x_back) / 2, ceiling - floor
    text = [
        _header(
            "cabinet",
            "Cabinet behind a doorway: the cup comes out, the can goes in, both by the side grasp",
            ["cabinet", "tray"],
        ),
        _robot("robots/panda.urdf", PANDA_JOINTS, PANDA_START),
        _table(),
        _box("cabinet_base", (mid_x, 0.0, floor / 2), (x_back - x_front, 2 * half, floor), WOOD),
        _box("cabinet_top", (mid_x, 0.0, ceiling + 0.01), (x_back - x_front, 2 * half, 0.02), WOOD),
        _box("cabinet_back", (x_back + 0.01, 0.0, floor + h / 2), (0.02, 2 * half, h), WOOD),
    ]
    for side, sign in (("left", -1), ("right", 1)):
        text.append(
            _box(
                f"cabinet_{side}",
                (mid_x, sign * (half + 0.01), floor + h / 2),
                (x_back - x_front, 0.02, h),
                WOOD,
            )
        )
        width = half - door
        text.append(
            _box(
                f"door_frame_{side}",
                (x_front - 0.01, sign * (door + width / 2), floor + h / 2),
                (0.02, width, h),
                grey,
            )
        )
    text += [
        _box("counter", (0.4, -0.32, 0.24), (0.3, 0.3, 0.48), grey),
        _location("C1", (0.4, -0.39, 0.48 + HEIGHT / 2), []),
        _location("C2", (0.4, -0.25, 0.48 + HEIGHT / 2), ["tray"]),
        _location("K1", (0.72, 0.0, floor + HEIGHT / 2), ["cabinet"]),
        _object("can", "C1", (0.15, 0.15, 0.15), [TOP, SIDE]),
        _object("cup", "K1", (0.9, 0.9, 0.9), [TOP, SIDE]),
        '\n[graph]\nstart = "I"\narea_positions = { I = [0.45, 0.0, 0.45] }\n',
    ]
    return "".join(text)


def two_tables_scene() -> str:
    """Two tables far apart along the rail, each with its own intermediate area.

    The location graph joins table A's spots to area IA, table B's to IB,
    and IA to IB: every carry from A to B passes through both areas.
    """
    text = [
        _header(
            "two_tables",
            "Two tables joined through two intermediate areas; the arm rides a rail between them",
            ["A", "B"],
        ),
        _robot("robots/panda_rail.urdf", ["rail_joint", *PANDA_JOINTS], [-0.9, *PANDA_START]),
        _box("table_a", (0.55, -0.9, -0.02), (0.5, 0.8, 0.04), WOOD),
        _box("table_b", (0.55, 0.9, -0.02), (0.5, 0.8, 0.04), WOOD),
        _box("divider", (0.55, 0.0, 0.15), (0.5, 0.04, 0.3), (0.5, 0.5, 0.55)),
    ]
    spots = {"A1": (0.45, -1.1), "A2": (0.45, -0.7), "A3": (0.65, -0.9)}
    spots |= {"B1": (0.45, 0.7), "B2": (0.45, 1.1), "B3": (0.65, 0.9)}
    for name, (x, y) in spots.items():
        text.append(_location(name, (x, y, HEIGHT / 2), [name[0]]))
    text += [
        _object("can", "A1", (0.15, 0.15, 0.15), [TOP]),
        _object("cup", "A2", (0.9, 0.9, 0.9), [TOP]),
        '\n[graph]\nareas = ["IA", "IB"]\nstart = "IA"\n'
        'edges = [["IA", "A1"], ["IA", "A2"], ["IA", "A3"], ["IA", "IB"], '
        '["IB", "B1"], ["IB", "B2"], ["IB", "B3"]]\n'
        "area_positions = { IA = [0.5, -0.9, 0.45], IB = [0.5, 0.9, 0.45] }\n",
    ]
    return "".join(text)


def clutter_scene(gap: float = 0.145) -> str:
    """A table crowded with tall bottles; P1 and P2 sit in narrow slots between two rows.

    The gripper (20 cm across its fingers) must come straight down a slot
    ``2 * gap`` wide between bottles: KPIECE1 often misses that within the
    default 2 s, so segments time out and are resumed or avoided.
    """
    text = [
        _header(
            "clutter",
            "Cluttered table: two spots in narrow slots between tall bottles, two in the open",
            ["goal", "slot"],
        ),
        _robot("robots/panda.urdf", PANDA_JOINTS, PANDA_START),
        _table(),
    ]
    k = 0
    for sx, sy in ((0.55, 0.25), (0.55, -0.25)):
        for dx in (-0.05, 0.05):
            for dy in (-gap, gap):
                k += 1
                text.append(_cylinder_obstacle(f"bottle{k}", (sx + dx, sy + dy, 0.175), 0.02, 0.35))
    for x, y in ((0.7, 0.0), (0.3, 0.25), (0.72, 0.42), (0.72, -0.42)):
        k += 1
        text.append(_cylinder_obstacle(f"bottle{k}", (x, y, 0.15), 0.025, 0.3))
    text += [
        _location("P1", (0.55, 0.25, HEIGHT / 2), ["goal", "slot"]),
        _location("P2", (0.55, -0.25, HEIGHT / 2), ["slot"]),
        _location("E1", (0.4, -0.45, HEIGHT / 2), ["goal"]),
        _location("E2", (0.4, 0.45, HEIGHT / 2), []),
        _location("E3", (0.4, 0.0, HEIGHT / 2), []),
        _object("can", "E2", (0.15, 0.15, 0.15), [TOP]),
        _object("cup", "E3", (0.9, 0.9, 0.9), [TOP]),
        '\n[graph]\nstart = "I"\narea_positions = { I = [0.5, 0.0, 0.45] }\n',
    ]
    return "".join(text)


def _serving(name: str, description: str, extra: list[str]) -> str:
    """The serving table (thesis 5.3) with a low roof over T1 (cus1) and ``extra`` text."""
    text = [
        _header(name, description, ["cus1", "cus2", "trash"]),
        _robot("robots/panda.urdf", PANDA_JOINTS, PANDA_START),
        _table(),
        _box("roof", (0.42, -0.4, 0.17), (0.16, 0.16, 0.02), (0.5, 0.5, 0.55)),
        _box("roof_post", (0.42, -0.49, 0.08), (0.16, 0.02, 0.16), (0.5, 0.5, 0.55)),
        *extra,
        _location("T1", (0.42, -0.4, HEIGHT / 2), ["cus1"]),
        _location("T2", (0.42, 0.0, HEIGHT / 2), ["cus2"]),
        _location("T3", (0.42, 0.4, HEIGHT / 2), ["trash"]),
        _location("T4", (0.62, -0.4, HEIGHT / 2), []),
        _location("T5", (0.62, 0.0, HEIGHT / 2), []),
        _location("T6", (0.62, 0.4, HEIGHT / 2), []),
        _object("can", "T4", (0.15, 0.15, 0.15), [TOP]),
        _object("snack", "T5", (0.2, 0.7, 0.3), [TOP]),
        _object("tipjar", "T6", (0.95, 0.55, 0.1), [TOP], radius=RADIUS["tipjar"]),
    ]
    return "".join(text)


def roof_scene() -> str:
    """cus1 (T1) sits under a low roof: no grasp reaches it, so the spec's second way is taken."""
    return (
        _serving(
            "roof",
            "Serving table with a low roof over the only cus1 spot: the spec's second way is taken",
            [],
        )
        + '\n[graph]\nstart = "I"\narea_positions = { I = [0.5, 0.0, 0.35] }\n'
    )


def no_plan_scene() -> str:
    """Both cus1 spots are unreachable (under the roof; beyond the arm's reach): no plan exists."""
    far = [
        _box("side_table", (1.1, -0.4, -0.02), (0.3, 0.3, 0.04), WOOD),
        _location("T7", (1.1, -0.4, HEIGHT / 2), ["cus1"]),
    ]
    text = _serving(
        "no_plan",
        "Serving table whose two cus1 spots are out of reach (a low roof; too far): no plan",
        far[:1],
    )
    # T7 after T1..T6 so the locations read in order
    return (
        text.replace("\n[[objects]]", far[1] + "\n[[objects]]", 1)
        + '\n[graph]\nstart = "I"\narea_positions = { I = [0.5, 0.0, 0.35] }\n'
    )


def hard_scenes() -> dict[str, str]:
    """File name -> text of every scene of the hard suite."""
    return {
        "shelf.toml": shelf_scene(),
        "cabinet.toml": cabinet_scene(),
        "clutter.toml": clutter_scene(),
        "two_tables.toml": two_tables_scene(),
        "roof.toml": roof_scene(),
        "no_plan.toml": no_plan_scene(),
    }


def hard_specs() -> dict[str, str]:
    """File name -> text of the specs of the hard suite."""
    return {
        "shelf.ltl": "# The can onto the shelf's upper level (side grasp only), the cup onto\n"
        "# the tray on the table.\nF can@upper & F cup@tray\n",
        "cabinet.ltl": "# Take the cup out of the cabinet to the tray, then put the can in.\n"
        "F(cup@tray & F can@cabinet)\n",
        "two_tables.ltl": "# Both objects from table A to table B, over the divider, on the rail.\n"
        "F can@B & F cup@B\n",
        "clutter.ltl": "# The cup into a slot; the can to a goal spot (one is a slot, one open).\n"
        "F cup@slot & F can@goal\n",
        "roof.ltl": "# The snack to customer 1, or else: trash the can, then serve snack and\n"
        "# tip jar to customer 2. T1 (cus1) is under a roof, so only the second way works.\n"
        "F snack@cus1 | F(can@trash & F(snack@cus2 & F tipjar@cus2))\n",
        "no_plan.ltl": "# phi4 (thesis 5.3) in a scene where no cus1 spot is reachable: no plan\n"
        "# exists; ltlmanip plan exits 3 naming the banned (object, location) pairs.\n"
        "F(can@trash & F(snack@cus1 & F tipjar@cus1) & F(snack@cus2 & F tipjar@cus2))\n",
    }
