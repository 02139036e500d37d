"""A small serving-like scene built in code for the robot/collision/motion tests."""

from __future__ import annotations

import math
from pathlib import Path

from ltlmanip.geometry import Pose
from ltlmanip.scene import (
    Box,
    Cylinder,
    Location,
    LocationGraph,
    Obstacle,
    PlannerSettings,
    RobotSpec,
    Scene,
    SceneObject,
)

ROOT = Path(__file__).resolve().parents[1]
PANDA = ROOT / "scenes" / "robots" / "panda.urdf"
JOINTS = tuple(f"panda_joint{i}" for i in range(1, 8))
START = (0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785)
GRASP = Pose.from_rpy((0.0, 0.0, 0.025), (math.pi, 0.0, 0.0))


def robot_spec(urdf: Path = PANDA, **kw) -> RobotSpec:
    args = dict(
        urdf=urdf,
        base=Pose(),
        ee_link="panda_tcp",
        joints=JOINTS,
        start=START,
        fixed_joints={"panda_finger_joint1": 0.04},
    )
    args.update(kw)
    return RobotSpec(**args)


def serving_scene(
    robot: RobotSpec | None = None, *, n_objects: int = 3, extra: tuple[Obstacle, ...] = ()
) -> Scene:
    locs = tuple(
        Location(f"l{i}", Pose((x, y, 0.06)), frozenset({"cus1"} if i < 2 else set()))
        for i, (x, y) in enumerate(
            [(0.45, -0.3), (0.45, 0.0), (0.45, 0.3), (0.6, -0.3), (0.6, 0.0), (0.6, 0.3)]
        )
    )
    objects = tuple(
        SceneObject(f"cup{i}", Cylinder(0.03, 0.12), f"l{i}", GRASP) for i in range(n_objects)
    )
    table = Obstacle("table", Box((0.85, 1.6, 0.05)), Pose((0.575, 0.0, -0.025)))
    names = tuple(loc.name for loc in locs)
    return Scene(
        name="serving-test",
        description="",
        path=None,
        robot=robot or robot_spec(),
        obstacles=(table, *extra),
        locations=locs,
        objects=objects,
        graph=LocationGraph(("I",), tuple(("I", n) for n in names)),
        start_area="I",
        planner=PlannerSettings(),
    )
