"""Write the bundled thesis scenes as TOML: the serving table and the bar with k customers.

Run ``python -m ltlmanip.scene._generate scenes/ specs/`` to (re)write every file in
``scenes/`` and the hard suite's and two-arm scenes' specs in ``specs/``; :func:`serving_scene`
and :func:`bar_scene` return one file's text (the hard suite: ``_generate_hard``; the two-arm
scenes: ``_generate_two_arms``).
The scenes recreate thesis §5.2 (bar, Figure 5.1), §5.3 (serving table) and
the Table 5.2 sweep (3 objects in 6-12 locations, 4-5 objects in 6).
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

PANDA_JOINTS = [f"panda_joint{i}" for i in range(1, 8)]
PANDA_START = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
GRASP = "{ xyz = [0.0, 0.0, 0.025], rpy = [3.14159265, 0.0, 0.0] }"
"""T_object_gripper: top-down, fingertips 2.5 cm above the object centre."""
HEIGHT = 0.12
"""Length of every object cylinder; locations sit at half this height."""
RADIUS = {"tipjar": 0.035}
"""Cylinder radius (m) of the objects that are not 0.03. The open Panda hand's finger pads
are 80 mm apart: a radius of 0.04 leaves no clearance, and the fingers then carry the
object up as they retreat from placing it (``validate --physics`` reports it)."""

_COLORS = {
    "can": (0.15, 0.15, 0.15),
    "snack": (0.2, 0.7, 0.3),
    "tipjar": (0.95, 0.55, 0.1),
    "drink1": (0.2, 0.4, 0.9),
    "drink2": (0.8, 0.2, 0.2),
    "cup": (0.9, 0.9, 0.9),
    "plate": (0.6, 0.4, 0.8),
}
BOX_COLOR = (0.55, 0.5, 0.45)
"""Colour of objects without one of their own (clutter boxes)."""
EXTRA_OBJECTS = ("cup", "plate")
"""Objects irrelevant to the serving task, added for the Table 5.2 rows with 4 and 5 objects."""


def _fmt(values) -> str:
    return "[" + ", ".join(f"{v:g}" for v in values) + "]"


def _robot(urdf: str, joints: list[str], start: list[float]) -> str:
    names = ", ".join(f'"{j}"' for j in joints)
    return (
        "[robot]\n"
        f'urdf = "{urdf}"\n'
        'ee_link = "panda_tcp"\n'
        "base = { xyz = [0.0, 0.0, 0.0], rpy = [0.0, 0.0, 0.0] }\n"
        f"joints = [{names}]\n"
        f"start = {_fmt(start)}\n"
        "approach = 0.08\n"
        "fixed_joints = { panda_finger_joint1 = 0.04 }\n\n"
        "[planner]\n"
        'planner = "KPIECE1"\nquery_time = 2.0\ntime_limit = 120.0\nresolution = 0.002\n'
    )


def _box(name: str, xyz, size, color=(0.6, 0.6, 0.6)) -> str:
    return (
        f'\n[[obstacles]]\nname = "{name}"\n'
        f'geometry = {{ type = "box", size = {_fmt(size)} }}\n'
        f"pose = {{ xyz = {_fmt(xyz)} }}\ncolor = {_fmt(color)}\n"
    )


def _cylinder_obstacle(name: str, xyz, radius: float, length: float) -> str:
    return (
        f'\n[[obstacles]]\nname = "{name}"\n'
        f'geometry = {{ type = "cylinder", radius = {radius:g}, length = {length:g} }}\n'
        f"pose = {{ xyz = {_fmt(xyz)} }}\ncolor = [0.5, 0.5, 0.55]\n"
    )


def _location(name: str, xy, labels: list[str]) -> str:
    labs = ", ".join(f'"{lab}"' for lab in labels)
    return (
        f'\n[[locations]]\nname = "{name}"\n'
        f"pose = {{ xyz = {_fmt((*xy, HEIGHT / 2))} }}\nlabels = [{labs}]\n"
    )


def _object(name: str, initial: str, color=None) -> str:
    radius = RADIUS.get(name, 0.03)
    color = _COLORS.get(name, BOX_COLOR) if color is None else color
    return (
        f'\n[[objects]]\nname = "{name}"\n'
        f'geometry = {{ type = "cylinder", radius = {radius:g}, length = {HEIGHT:g} }}\n'
        f'initial = "{initial}"\ngrasp = {GRASP}\ncolor = {_fmt(color)}\n'
    )


def serving_scene(n_locations: int = 6, n_objects: int = 3) -> str:
    """The Baxter-style serving table (thesis §5.3), or a Table 5.2 variant of it.

    T1, T2, T3 carry cus1, cus2, trash; can, snack, tipjar start on T4..T6;
    extra locations are unlabelled; extra objects (cup, plate) start on cus1, cus2.
    """
    if not 6 <= n_locations <= 12 or not 3 <= n_objects <= 5:
        raise ValueError("serving variants have 6-12 locations and 3-5 objects")
    cols = (n_locations + 1) // 2
    spots = [(x, -0.4 + 0.8 * c / (cols - 1)) for c in range(cols) for x in (0.42, 0.62)]
    spots = spots[:n_locations]
    order = [0, 2, 4, 1, 3, 5, *range(6, n_locations)]  # labelled spots on the near row
    labels = {0: ["cus1"], 1: ["cus2"], 2: ["trash"]}
    name = (
        "serving" if (n_locations, n_objects) == (6, 3) else f"serving_L{n_locations}_O{n_objects}"
    )
    text = [
        f'name = "{name}"\n',
        f'description = "Serving table (thesis 5.3): trash the can, serve snack and tip jar; '
        f'{n_objects} objects, {n_locations} locations"\n',
        'labels = ["cus1", "cus2", "trash"]\n\n',
        _robot("robots/panda.urdf", PANDA_JOINTS, PANDA_START),
        _box("table", (0.6, 0.0, -0.02), (0.9, 1.6, 0.04), (0.55, 0.4, 0.25)),
        _box("napkins", (0.52, -0.15, 0.04), (0.04, 0.04, 0.08)),
        _cylinder_obstacle("bottle", (0.78, 0.2, 0.1), 0.03, 0.2),
    ]
    for i in range(n_locations):
        text.append(_location(f"T{i + 1}", spots[order[i]], labels.get(i, [])))
    objects = [("can", "T4"), ("snack", "T5"), ("tipjar", "T6")]
    objects += list(zip(EXTRA_OBJECTS, ("T1", "T2"), strict=True))[: n_objects - 3]
    text += [_object(obj, loc) for obj, loc in objects]
    text.append('\n[graph]\nstart = "I"\narea_positions = { I = [0.5, 0.0, 0.35] }\n')
    return "".join(text)


def bar_scene(customers: int, *, occupied: bool = False) -> str:
    """The bar with k customers (thesis §5.2): prep P1, P2 and C<i>a, C<i>b per customer.

    Default: snack and tipjar in the prep area, drink1 and drink2 already at
    customers 1 and 2. ``occupied`` (Figure 5.1, k = 3): drink2 and snack fill
    both cus1 locations, drink1 and tipjar are in the prep area.
    """
    if customers < 2:
        raise ValueError("the bar needs at least 2 customers")
    groups = customers + 1
    ys = [-1.6 + 3.2 * j / customers for j in range(groups)]
    name = f"bar_k{customers}" + ("_occupied" if occupied else "")
    text = [
        f'name = "{name}"\n',
        f'description = "Bar (thesis 5.2) with {customers} customers on a rail-mounted arm'
        + (', both cus1 spots occupied (Figure 5.1)"\n' if occupied else '"\n'),
        "labels = [" + ", ".join(f'"cus{i}"' for i in range(1, groups)) + ', "prep"]\n\n',
        _robot("robots/panda_rail.urdf", ["rail_joint", *PANDA_JOINTS], [0.0, *PANDA_START]),
        _box("bar", (0.55, 0.0, -0.02), (0.5, 3.8, 0.04), (0.45, 0.3, 0.2)),
    ]
    for j in range(customers):
        text.append(
            _cylinder_obstacle(f"tap{j + 1}", (0.74, (ys[j] + ys[j + 1]) / 2, 0.12), 0.02, 0.24)
        )
    for j, y in enumerate(ys):
        label = "prep" if j == 0 else f"cus{j}"
        for side, x, dy in (("a", 0.5, -0.09), ("b", 0.6, 0.09)):
            loc = f"P{1 if side == 'a' else 2}" if j == 0 else f"C{j}{side}"
            text.append(_location(loc, (x, y + dy), [label]))
    if occupied:
        objects = [("drink1", "P1"), ("drink2", "C1a"), ("snack", "C1b"), ("tipjar", "P2")]
    else:
        objects = [("drink1", "C1a"), ("drink2", "C2a"), ("snack", "P1"), ("tipjar", "P2")]
    text += [_object(obj, loc) for obj, loc in objects]
    text.append('\n[graph]\nstart = "I"\narea_positions = { I = [0.5, 0.0, 0.35] }\n')
    return "".join(text)


def clutter_scene(n_objects: int, n_locations: int, *, task: str = "serving") -> str:
    """A cluttered table for search benchmarks (issue 11): no robot, task-only.

    ``task="serving"``: T1, T2, T3 carry cus1, cus2, trash and can, snack,
    tipjar start on T4..T6 (the serving table); ``task="bar"``: the occupied
    bar (P1, P2 prep, C<i>a, C<i>b cus<i> for 3 customers; drink1 P1, drink2
    C1a, snack C1b, tipjar P2). The other ``n_objects`` are boxes, put first
    on the free labelled spots, then on the unlabelled ones; locations past
    the labelled ones are unlabelled. Spots lie on a grid, all one move
    from the area ``I``.
    """
    if task == "serving":
        named = [("T1", ["cus1"]), ("T2", ["cus2"]), ("T3", ["trash"])]
        objects = [("can", "T4"), ("snack", "T5"), ("tipjar", "T6")]
        labels, first_free = ["cus1", "cus2", "trash"], ["T1", "T2", "T3"]
    elif task == "bar":
        named = [("P1", ["prep"]), ("P2", ["prep"])]
        named += [(f"C{j}{s}", [f"cus{j}"]) for j in (1, 2, 3) for s in "ab"]
        objects = [("drink1", "P1"), ("drink2", "C1a"), ("snack", "C1b"), ("tipjar", "P2")]
        labels, first_free = ["cus1", "cus2", "cus3", "prep"], ["C2a", "C2b", "C3a", "C3b"]
    else:
        raise ValueError(f"unknown clutter task {task!r}; valid tasks: bar, serving")
    if n_locations < max(len(named), len(objects)) + 1 or n_objects < len(objects):
        raise ValueError(f"a {task} clutter table needs more locations than objects")
    names = [name for name, _ in named]
    names += [f"T{i + 1}" for i in range(len(names), n_locations)]
    label_of = dict(named)
    taken = {loc for _, loc in objects}
    free = [loc for loc in dict.fromkeys(first_free + names) if loc not in taken]
    if len(free) < n_objects - len(objects) + 1:
        raise ValueError(f"{n_objects} objects do not fit on {n_locations} locations")
    objects += [(f"box{b + 1}", free[b]) for b in range(n_objects - len(objects))]
    cols = max(2, math.ceil(math.sqrt(n_locations)))
    text = [
        f'name = "clutter_{task}_O{n_objects}_L{n_locations}"\n',
        f'description = "Cluttered {task} table: {n_objects} objects on {n_locations} '
        'locations (search benchmark, no robot)"\n',
        "labels = [" + ", ".join(f'"{lab}"' for lab in labels) + "]\n",
    ]
    for i, name in enumerate(names):
        xy = (0.3 + 0.6 * (i % cols) / (cols - 1), -0.5 + 1.0 * (i // cols) / (cols - 1))
        text.append(_location(name, xy, label_of.get(name, [])))
    text += [_object(obj, loc) for obj, loc in objects]
    text.append('\n[graph]\nstart = "I"\narea_positions = { I = [0.5, 0.0, 0.35] }\n')
    return "".join(text)


def bundled() -> dict[str, str]:
    """File name -> text of every bundled scene."""
    files = {"serving.toml": serving_scene()}
    for n in (8, 10, 12):
        files[f"serving_L{n}_O3.toml"] = serving_scene(n, 3)
    for m in (4, 5):
        files[f"serving_L6_O{m}.toml"] = serving_scene(6, m)
    for k in range(2, 7):
        files[f"bar_k{k}.toml"] = bar_scene(k)
    files["bar_k3_occupied.toml"] = bar_scene(3, occupied=True)
    from ltlmanip.scene._generate_hard import hard_scenes
    from ltlmanip.scene._generate_two_arms import two_arm_scenes

    return files | hard_scenes() | two_arm_scenes()


def bundled_specs() -> dict[str, str]:
    """File name -> text of the specs written with the scenes (the hard suite's and the
    two-arm scenes')."""
    from ltlmanip.scene._generate_hard import hard_specs
    from ltlmanip.scene._generate_two_arms import two_arm_specs

    return hard_specs() | two_arm_specs()


def main(argv: list[str]) -> None:
    out = Path(argv[0] if argv else "scenes")
    specs = Path(argv[1]) if len(argv) > 1 else out.parent / "specs"
    for folder, files in ((out, bundled()), (specs, bundled_specs())):
        folder.mkdir(parents=True, exist_ok=True)
        for name, text in files.items():
            (folder / name).write_text(text, encoding="utf-8")
            print(folder / name)


if __name__ == "__main__":
    main(sys.argv[1:])
