"""Two bundled Pandas side by side over one table, built in code (the multi-robot tests)."""

from __future__ import annotations

import math

import fcl
import numpy as np

from ltlmanip.geometry import Pose
from ltlmanip.robot import bundled_urdf, frames, link_pose, solve_ik
from ltlmanip.scene import (
    Box,
    Cylinder,
    Grasp,
    Location,
    LocationGraph,
    Obstacle,
    PlannerSettings,
    RobotSpec,
    Scene,
    SceneObject,
)

JOINTS = tuple(f"panda_joint{i}" for i in range(1, 8))
START = (0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785)
BASE_Y = 0.45
"""The left base stands at y = +BASE_Y, the right one at -BASE_Y; both face +x."""
DOWN = np.diag([1.0, -1.0, -1.0])
"""Gripper z pointing down (world frame): the bar, held, lies along world x."""
SIDEWAYS = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
"""Gripper pointing down, its x axis along world y: the bar, held, lies along world y."""
GRASP = Pose.from_rpy((0.0, 0.0, 0.025), (math.pi, 0.0, 0.0))
BAR_GRASP = Pose.from_rpy((0.0, 0.0, 0.0), (math.pi, 0.0, 0.0))


def arm(name: str, y: float) -> RobotSpec:
    return RobotSpec(
        urdf=bundled_urdf("panda"),
        base=Pose((0.0, y, 0.0)),
        ee_link="panda_tcp",
        joints=JOINTS,
        start=START,
        fixed_joints={"panda_finger_joint1": 0.04},
        name=name,
    )


def two_arm_scene(*, clearance: float = 0.005) -> Scene:
    """``left`` and ``right`` Pandas 0.9 m apart; locations on both sides and in the middle;
    a cup on each side, and in the middle a 30 cm bar (held along the gripper's x axis,
    across the fingers)."""
    spots = {
        "left_near": (0.45, 0.45),
        "left_far": (0.65, 0.3),
        "middle": (0.5, 0.0),
        "right_far": (0.65, -0.3),
        "right_near": (0.45, -0.45),
    }
    locs = tuple(
        Location(n, Pose((x, y, 0.06)), frozenset({"left"} if y > 0 else set()))
        for n, (x, y) in spots.items()
    )
    objects = (
        SceneObject("cup_l", Cylinder(0.03, 0.12), "left_near", GRASP),
        SceneObject("cup_r", Cylinder(0.03, 0.12), "right_near", GRASP),
        SceneObject("bar", Box((0.3, 0.03, 0.03)), "middle", (Grasp("top", BAR_GRASP),)),
    )
    table = Obstacle("table", Box((0.8, 1.8, 0.05)), Pose((0.55, 0.0, -0.025)))
    names = tuple(spots)
    return Scene(
        name="two-arms-test",
        description="",
        path=None,
        robot=None,
        obstacles=(table,),
        locations=locs,
        objects=objects,
        graph=LocationGraph(("I",), tuple(("I", n) for n in names)),
        start_area="I",
        planner=PlannerSettings(clearance=clearance),
        robots=(arm("left", BASE_Y), arm("right", -BASE_Y)),
    )


def tcp_config(model, xyz, reference=START, rotation=DOWN) -> tuple[float, ...]:
    """An IK configuration of ``model`` with the gripper at ``xyz`` (world), turned by
    ``rotation`` (default: pointing down)."""
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = rotation, xyz
    r = solve_ik(model, T, reference=reference)
    assert r.config is not None, r.reason
    return tuple(r.config)


# -- brute force, independent of ltlmanip.collision ---------------------------------------------
def _fcl_geometry(kind: str, params):
    if kind == "box":
        return fcl.Box(*params)
    if kind == "cylinder":
        return fcl.Cylinder(*params)
    assert kind == "sphere", f"the bundled Panda has primitives only, not {kind}"
    return fcl.Sphere(*params)


def fcl_parts(
    scene: Scene, model, name: str, q, held=None
) -> list[tuple[str, fcl.CollisionObject]]:
    """(label, FCL object) of every collision shape of robot ``name`` at ``q``, then of the
    object it holds (``held``: (object, grasp name) or None), posed by FK here."""
    F = frames(model, q)
    out = []
    for s in model.shapes:
        T = F[s.frame] @ s.T_frame_shape
        geom = _fcl_geometry(s.kind, s.params)
        out.append(
            (f"{name}/{s.link}", fcl.CollisionObject(geom, fcl.Transform(T[:3, :3], T[:3, 3])))
        )
    if held is not None:
        obj, grasp = held
        o = scene.object(obj)
        T = link_pose(model, q) @ np.linalg.inv(o.grasp_named(grasp).pose.matrix())
        g = o.geometry
        geom = fcl.Box(*g.size) if isinstance(g, Box) else fcl.Cylinder(g.radius, g.length)
        out.append(
            (f"{name}/holds {obj}", fcl.CollisionObject(geom, fcl.Transform(T[:3, :3], T[:3, 3])))
        )
    return out


def meet(a: fcl.CollisionObject, b: fcl.CollisionObject, margin: float) -> bool:
    """Touching, or (margin > 0) closer than ``margin`` by FCL distance."""
    if margin > 0:
        return fcl.distance(a, b, fcl.DistanceRequest(), fcl.DistanceResult()) < margin
    return fcl.collide(a, b, fcl.CollisionRequest(), fcl.CollisionResult()) > 0


def min_distance(parts_a, parts_b) -> float:
    """Least FCL distance between any part of one list and any of the other."""
    req = fcl.DistanceRequest()
    return min(
        fcl.distance(a, b, req, fcl.DistanceResult()) for _, a in parts_a for _, b in parts_b
    )


def brute_first_contact(scene, a, b, margin: float):
    """(sample, label of A, label of B) of the first meeting pair of two timed batches, every
    pair tried with FCL; ``a`` and ``b`` are (model, name, Q, held)."""
    (ma, na, QA, ha), (mb, nb, QB, hb) = a, b
    for i, (qa, qb) in enumerate(zip(QA, QB, strict=True)):
        for la, oa in fcl_parts(scene, ma, na, qa, ha):
            for lb, ob in fcl_parts(scene, mb, nb, qb, hb):
                if meet(oa, ob, margin):
                    return i, la, lb
    return None
