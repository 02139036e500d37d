"""A dense serving table: 8 cylinders of radius 2.5 cm on a 4 x 5 grid of spots 10 cm apart.

The serving φ4 task (``specs/serving_phi4.ltl``) on it leaves millimetres between
the held object and its neighbours: where a timed trajectory that its planner
thought free can still touch something.
"""

from __future__ import annotations

from pathlib import Path

from ltlmanip.scene._generate import GRASP, PANDA_JOINTS, PANDA_START, _box, _robot

ROOT = Path(__file__).resolve().parent.parent
SPEC = ROOT / "specs" / "serving_phi4.ltl"
RADIUS = 0.025
HEIGHT = 0.12
OBJECTS = ("can", "snack", "tipjar", "box1", "box2", "box3", "box4", "box5")


def dense_table_text() -> str:
    spots = [(0.35 + 0.1 * r, -0.2 + 0.1 * c) for r in range(4) for c in range(5)]
    labels = {0: "cus1", 4: "cus2", 2: "trash"}
    text = [
        'name = "dense_table"\n',
        'description = "8 cylinders (r 2.5 cm) on a 4 x 5 grid of spots 10 cm apart"\n',
        'labels = ["cus1", "cus2", "trash"]\n\n',
        _robot(str(ROOT / "scenes" / "robots" / "panda.urdf"), PANDA_JOINTS, PANDA_START),
        _box("table", (0.6, 0.0, -0.02), (0.9, 1.6, 0.04), (0.55, 0.4, 0.25)),
    ]
    for i, (x, y) in enumerate(spots):
        lab = f'"{labels[i]}"' if i in labels else ""
        text.append(
            f'\n[[locations]]\nname = "T{i + 1}"\n'
            f"pose = {{ xyz = [{x:g}, {y:g}, {HEIGHT / 2:g}] }}\nlabels = [{lab}]\n"
        )
    starts = [6, 7, 8, 10, 12, 14, 16, 18]  # every object off the labelled spots
    for name, at in zip(OBJECTS, starts, strict=True):
        text.append(
            f'\n[[objects]]\nname = "{name}"\n'
            f'geometry = {{ type = "cylinder", radius = {RADIUS:g}, length = {HEIGHT:g} }}\n'
            f'initial = "T{at + 1}"\ngrasp = {GRASP}\n'
        )
    text.append('\n[graph]\nstart = "I"\narea_positions = { I = [0.5, 0.0, 0.35] }\n')
    return "".join(text)


def write_dense_table(folder: Path) -> Path:
    path = folder / "dense_table.toml"
    path.write_text(dense_table_text())
    return path
