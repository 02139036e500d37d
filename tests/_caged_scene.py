"""A scene where one of two 'goal' locations is walled off: reachable by IK, hard by motion.

Location A (labels goal, pocket) sits behind a 50 cm wall with another
beside it, so its grasp/place controller is collision-free but carrying an
object there means going over the walls: with the scene's short query
budget (0.01 s) those queries time out, while every motion to the other
'goal' location, B, is a free straight joint-space edge. (At 0.05 s the
compiled collision checks of issue 19 let KPIECE1 solve it in time.)
"""

from __future__ import annotations

from pathlib import Path

ROBOT = Path(__file__).resolve().parent.parent / "scenes" / "robots" / "panda.urdf"

CAGE_XY = (0.5, 0.36)
"""Where the walled-off location A is."""
WALL_HEIGHT = 0.5


def _box(name: str, centre, size) -> str:
    return (
        f'[[obstacles]]\nname = "{name}"\n'
        f'geometry = {{ type = "box", size = [{size[0]:.4f}, {size[1]:.4f}, {size[2]:.4f}] }}\n'
        f"pose = {{ xyz = [{centre[0]:.4f}, {centre[1]:.4f}, {centre[2]:.4f}] }}\n\n"
    )


def cage_obstacles() -> str:
    """A wall between the robot's working area and A, plus one beyond A."""
    x0, y0 = CAGE_XY
    h = WALL_HEIGHT
    return _box("wall_front", (x0, y0 - 0.16, h / 2), (0.5, 0.02, h)) + _box(
        "wall_side", (x0 + 0.16, y0, h / 2), (0.02, 0.3, h)
    )


def _location(name: str, xy, labels: str) -> str:
    return (
        f'[[locations]]\nname = "{name}"\n'
        f"pose = {{ xyz = [{xy[0]:.3f}, {xy[1]:.3f}, 0.06] }}\nlabels = [{labels}]\n\n"
    )


JOINTS = ", ".join(f'"panda_joint{i}"' for i in range(1, 8))


FAR_XY = (1.0, 0.3)
"""Beyond the arm's reach: no IK solution for a pre-image there."""


def write_caged_scene(
    directory: Path, *, caged_first: bool = True, unreachable: bool = False
) -> Path:
    """Write ``caged.toml`` (robot, table, walls) and ``goal.ltl`` into ``directory``.

    ``unreachable``: A is instead out of the arm's reach (no walls), so its
    grasp/place is infeasible by IK.
    """
    caged = _location("A", FAR_XY if unreachable else CAGE_XY, '"goal", "pocket"')
    free = _location("B", (0.42, 0.0), '"goal"')
    goals = caged + free if caged_first else free + caged
    table = _box("table", (0.6, 0.0, -0.02), (0.9, 1.6, 0.04))
    walls = "" if unreachable else cage_obstacles()
    text = f"""name = "caged"
description = "Two goal locations; A is walled off (motion queries time out), B is free"

[robot]
urdf = "{ROBOT}"
ee_link = "panda_tcp"
joints = [{JOINTS}]
start = [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
approach = 0.08
fixed_joints = {{ panda_finger_joint1 = 0.04 }}

[planner]
query_time = 0.01
time_limit = 60.0

{table}{walls}{goals}[[locations]]
name = "S"
pose = {{ xyz = [0.45, -0.35, 0.06] }}
labels = []

[[objects]]
name = "can"
geometry = {{ type = "cylinder", radius = 0.03, length = 0.12 }}
initial = "S"
grasp = {{ xyz = [0.0, 0.0, 0.025], rpy = [3.14159265, 0.0, 0.0] }}
"""
    path = Path(directory) / "caged.toml"
    path.write_text(text)
    (Path(directory) / "goal.ltl").write_text("F can@goal\n")
    return path
