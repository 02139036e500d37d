"""A small scene and a hand-built plan for the viewer tests (real Panda URDF, no planner).

The plan moves the arm between a few configurations with straight-line joint
trajectories: move to the can, grasp it, hold it over to the trash, place it.
"""

from __future__ import annotations

import math

import numpy as np
from _motion_scene import JOINTS, ROOT, START, robot_spec  # noqa: F401 (ROOT for the tests)

from ltlmanip.geometry import Pose
from ltlmanip.plan import Plan, PlanAction, PlanStatus, Totals, Trajectory
from ltlmanip.scene import (
    Box,
    Cylinder,
    Location,
    LocationGraph,
    Obstacle,
    RobotSpec,
    Scene,
    SceneObject,
    Sphere,
)

LEFT = (-0.9, 0.3, 0.0, -1.9, 0.0, 2.2, 0.785)
RIGHT = (0.9, 0.3, 0.0, -1.9, 0.0, 2.2, 0.785)
GRASP = Pose.from_rpy((0.0, 0.0, 0.0), (math.pi, 0.0, 0.0))
"""T_object_gripper: gripper at the can's centre, pointing down."""


def view_scene(robot: RobotSpec | None = None) -> Scene:
    """Table, a can on the left, a trash bin on the right, one positioned area."""
    robot = robot or robot_spec()
    table = Obstacle("table", Box((0.8, 1.4, 0.05)), Pose((0.5, 0.0, -0.025)), (0.55, 0.4, 0.25))
    bin_ = Obstacle("trash_bin", Cylinder(0.08, 0.1), Pose((0.45, 0.45, 0.05)), (0.3, 0.3, 0.3))
    lamp = Obstacle("lamp", Sphere(0.05), Pose((0.8, 0.0, 0.3)), (0.9, 0.9, 0.3))
    can_loc = Location("counter", Pose((0.45, -0.45, 0.06)), frozenset({"cus1"}))
    trash = Location("trash", Pose((0.45, 0.45, 0.16)), frozenset({"trash"}))
    can = SceneObject("can", Cylinder(0.03, 0.12), "counter", GRASP, (0.85, 0.1, 0.1))
    return Scene(
        name="view-test",
        description="",
        path=None,
        robot=robot,
        obstacles=(table, bin_, lamp),
        locations=(can_loc, trash),
        objects=(can,),
        graph=LocationGraph(("I",), (("I", "counter"), ("I", "trash")), {"I": (0.4, 0.0, 0.5)}),
        start_area="I",
    )


def line(a, b, duration: float, n: int = 10) -> Trajectory:
    """Straight joint-space line from ``a`` to ``b``."""
    s = np.linspace(0.0, 1.0, n)
    qs = [tuple(float(v) for v in (1 - si) * np.array(a) + si * np.array(b)) for si in s]
    return Trajectory(JOINTS, tuple(qs), tuple(float(v) for v in s * duration))


def view_plan(move_time: float = 2.0) -> Plan:
    """move → counter, grasp can, hold can → trash, place can, move → start."""
    actions = (
        PlanAction(
            "move", None, "counter", None, line(START, LEFT, move_time), (("can", "counter"),)
        ),
        PlanAction(
            "grasp", "can", "counter", "counter", line(LEFT, LEFT, 0.5, 2), (("can", "counter"),)
        ),
        PlanAction("hold", "can", "trash", "counter", line(LEFT, RIGHT, move_time)),
        PlanAction("place", "can", "trash", "trash", line(RIGHT, RIGHT, 0.5, 2)),
        PlanAction("move", None, None, "trash", line(RIGHT, START, move_time), (("can", "trash"),)),
    )
    word = ((), ("cus1",), (), (), ("trash",), ("trash",))
    return Plan(
        status=PlanStatus.COMPLETE,
        inputs={},
        options={},
        actions=actions,
        word=word,
        dfa_run=(0, 0, 1, 1, 2, 2),
        iterations=(),
        totals=Totals(3, 10, 0.01, 1.0, 1, 1.2),
    )
