"""Two Pandas over one table, built in code, and hand-timed plan-format-3 plans for them.

``left`` stands at y = +0.45 m and ``right`` at y = -0.45 m, both facing +x over the
table; each has a cup in front of it (``cupL`` at ``L1``, ``cupR`` at ``R1``) and a free
spot beside it (``L2``, ``R2``). The plans are timed under the Panda's limits
(tests/_timed.py) and never checked by a planner: the MuJoCo replay judges them.
"""

from __future__ import annotations

import math

import numpy as np
from _motion_scene import GRASP, START, robot_spec
from _timed import LIMITS, as_trajectory

from ltlmanip.geometry import Pose
from ltlmanip.plan import Plan, PlanAction, PlanStatus, Totals, Trajectory, delayed
from ltlmanip.robot import link_pose, load_robot_spec, solve_ik
from ltlmanip.scene import Box, Cylinder, Location, LocationGraph, Obstacle, Scene, SceneObject
from ltlmanip.trajectory import Part, time_motion
from ltlmanip.world import World

BASE_Y = {"left": 0.45, "right": -0.45}
SPOTS = {"L1": (0.5, 0.6), "L2": (0.5, 0.3), "R1": (0.5, -0.6), "R2": (0.5, -0.3)}
CUPS = {"left": ("cupL", "L1", "L2"), "right": ("cupR", "R1", "R2")}
"""Robot -> (its cup, where the cup starts, where the plan puts it)."""
APPROACH = 0.08


def two_arm_scene() -> Scene:
    robots = tuple(robot_spec(name=name, base=Pose((0.0, y, 0.0))) for name, y in BASE_Y.items())
    table = Obstacle("table", Box((0.8, 2.0, 0.05)), Pose((0.55, 0.0, -0.025)), (0.6, 0.45, 0.3))
    locations = tuple(
        Location(name, Pose((x, y, 0.06)), frozenset({name.lower()}))
        for name, (x, y) in SPOTS.items()
    )
    cups = (
        SceneObject("cupL", Cylinder(0.03, 0.12), "L1", GRASP, (0.85, 0.1, 0.1)),
        SceneObject("cupR", Cylinder(0.03, 0.12), "R1", GRASP, (0.1, 0.3, 0.85)),
    )
    return Scene(
        name="two-arms-test",
        description="",
        path=None,
        robot=None,
        obstacles=(table,),
        locations=locations,
        objects=cups,
        graph=LocationGraph(("I",), tuple(("I", name) for name in SPOTS)),
        start_area="I",
        robots=robots,
    )


def timed(*parts) -> Trajectory:
    """Waypoint lists timed one after the other under the Panda's limits, at rest between."""
    return as_trajectory(
        time_motion([Part(tuple(map(tuple, p)), lambda Q: None) for p in parts], LIMITS)
    )


class Arm:
    """IK of one robot of :func:`two_arm_scene`: grasp and pre-image configurations."""

    def __init__(self, scene: Scene, name: str):
        self.scene, self.name = scene, name
        self.model = load_robot_spec(scene.robot_named(name))

    def at(self, T: np.ndarray, reference) -> tuple[float, ...]:
        result = solve_ik(self.model, T, reference=reference)
        assert result.config is not None, result.reason
        return result.config

    def approach(self, location: str) -> list[tuple[float, ...]]:
        """Pre-image, then IK every 2 cm straight down to the contact configuration."""
        T = self.scene.location(location).pose.matrix() @ GRASP.matrix()
        path, q = [], START
        for dz in np.linspace(APPROACH, 0.0, 5):
            q = self.at(Pose((0.0, 0.0, float(dz))).matrix() @ T, q)
            path.append(q)
        return path

    def tcp(self, q) -> np.ndarray:
        return link_pose(self.model, q)[:3, 3]


def _plan(steps, scene: Scene) -> Plan:
    """A plan of ``steps`` (lists of (robot, kind, obj, location, source, trajectory))."""
    world = World.initial((o.name, o.initial) for o in scene.objects)
    actions = []
    for k, step in enumerate(steps):
        after = world
        for robot, kind, obj, location, source, traj in step:
            rest = world.placements
            if kind in ("grasp", "place"):
                rest = tuple(o for o in rest if o[0] != obj)
            actions.append(
                PlanAction(
                    kind=kind,
                    obj=obj,
                    location=location,
                    source=source,
                    trajectory=traj,
                    placements=rest,
                    robot=robot,
                    step=k,
                )
            )
            after = after.apply(kind, obj, location, robot=robot)
        world = after
    limits = {
        "lower": list(LIMITS.lower),
        "upper": list(LIMITS.upper),
        "velocity": list(LIMITS.velocity),
        "acceleration": list(LIMITS.acceleration),
        "velocity_scale": 0.5,
        "acceleration_scale": 0.5,
    }
    return Plan(
        status=PlanStatus.COMPLETE,
        inputs={"scene": "two-arms (in code)"},
        options={"limits": {name: limits for name in BASE_Y}},
        actions=tuple(actions),
        word=tuple(() for _ in range(len(steps) + 1)),
        dfa_run=tuple(0 for _ in range(len(steps) + 1)),
        iterations=(),
        totals=Totals(1, 0, 0.0, 0.0, 1, 0.0),
        robots=tuple(BASE_Y),
    )


RIGHT_DELAY = 0.4
"""Seconds ``right`` starts late in the first step of :func:`pick_and_place_plan`."""


def pick_and_place_plan(scene: Scene) -> Plan:
    """Both arms move to their cups (right 0.4 s late), grasp them together, carry them to
    the free spot beside, place them; then left goes home alone, then right."""
    steps: list[list] = [[], [], [], [], [], []]
    for name, (cup, src, dst) in CUPS.items():
        arm = Arm(scene, name)
        down, put = arm.approach(src), arm.approach(dst)
        go = delayed(timed([START, down[0]]), RIGHT_DELAY if name == "right" else 0.0)
        steps[0].append((name, "move", None, src, None, go))
        steps[1].append((name, "grasp", cup, src, src, timed(down, down[::-1])))
        steps[2].append((name, "hold", cup, dst, src, timed([down[0], put[0]])))
        steps[3].append((name, "place", cup, dst, dst, timed(put, put[::-1])))
        steps[4 if name == "left" else 5].append(
            (name, "move", None, None, dst, timed([put[0], START]))
        )
    return _plan(steps, scene)


def free_moves_plan(scene: Scene) -> Plan:
    """Each arm swings outward, away from the other, and back: two steps, different lengths."""
    steps: list[list] = [[], []]
    for name, y in BASE_Y.items():
        side = math.copysign(1.0, y)
        out = (0.9 * side, -0.4, 0.0, -2.0, 0.0, 1.8, 0.785)
        if name == "right":  # a longer swing: the step lasts as long as right's move
            out = (1.4 * side, -0.2, 0.0, -1.9, 0.0, 1.9, 0.785)
        steps[0].append((name, "move", None, None, None, timed([START, out])))
        steps[1].append((name, "move", None, None, None, timed([out, START])))
    return _plan(steps, scene)


REACH = {
    "left": (-math.pi / 2, 0.5, 0.0, -1.4, 0.0, 1.9, 0.785),
    "right": (math.pi / 2, 0.5, 0.0, -1.4, 0.0, 1.9, 0.785),
}
"""Each arm turned toward the other and stretched out: the hands meet between the bases."""


def crash_plan(scene: Scene) -> Plan:
    """Both arms reach toward each other at once: their hands collide over the table."""
    steps = [[(name, "move", None, None, None, timed([START, q])) for name, q in REACH.items()]]
    return _plan(steps, scene)
