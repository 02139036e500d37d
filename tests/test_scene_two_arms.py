"""The bundled two-arm scenes: who reaches what, by IK on the real URDF, and arms apart.

Each robot gets its own backend, as ``plan`` and ``ltlmanip check`` load it
(the other robot not in its way); the one-arm baseline's has the other robot
parked at its start. The distances between the arms are real FCL distances
between their collision shapes.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import fcl
import numpy as np
import pytest

from ltlmanip.motion import build_backend
from ltlmanip.robot import frames, load_robot_spec
from ltlmanip.scene import load_scene
from ltlmanip.scene._generate_two_arms import SERVING_RIGHT_REACHES, SORTING_START
from ltlmanip.world import PreimageStatus

ROOT = Path(__file__).resolve().parent.parent
SERVING = ROOT / "scenes" / "serving_two_arms.toml"
SORTING = ROOT / "scenes" / "sorting_two_arms.toml"

ARM_GAP = 0.05
"""Least distance (m) between two arms: at their starts, and one working while the other
is parked at its start."""


def view(scene, robot):
    return dataclasses.replace(
        scene, robot=robot, robots=(robot,), start_area=scene.start_area_of(robot)
    )


def reach(scene, parked=None) -> dict[str, dict[tuple[str, str], tuple]]:
    """robot -> (object, location) -> (pre-image, contact) configuration, for the pairs
    it has a grasp/place controller for (with the ``parked`` robots in its way)."""
    out = {}
    for robot in scene.robots:
        with build_backend(scene, robot=robot.name, parked=parked) as backend:
            out[robot.name] = {
                (o.name, loc.name): (p.config, p.contact)
                for o in scene.objects
                for loc in scene.locations
                if (p := backend.preimage(o.name, loc.name)).status is PreimageStatus.OK
            }
    return out


def locations_reached(scene, pairs) -> dict[str, str]:
    """location -> 'all', 'none' or 'some' of the objects."""
    n = len(scene.objects)
    count = {loc.name: sum(pair[1] == loc.name for pair in pairs) for loc in scene.locations}
    return {loc: "all" if c == n else "none" if c == 0 else "some" for loc, c in count.items()}


def _fcl_objects(model, q) -> list:
    F = frames(model, q)
    out = []
    for s in model.shapes:
        geom = {"box": fcl.Box, "cylinder": fcl.Cylinder, "sphere": fcl.Sphere}[s.kind]
        T = F[s.frame] @ s.T_frame_shape
        out.append(fcl.CollisionObject(geom(*s.params), fcl.Transform(T[:3, :3], T[:3, 3])))
    return out


def arm_distance(model_a, q_a, model_b, q_b) -> float:
    """Least FCL distance (m) between the collision shapes of two arms."""
    return min(
        fcl.distance(a, b, fcl.DistanceRequest(), fcl.DistanceResult())
        for a in _fcl_objects(model_a, q_a)
        for b in _fcl_objects(model_b, q_b)
    )


@pytest.fixture(scope="module")
def serving():
    scene = load_scene(SERVING)
    return scene, reach(scene)


@pytest.fixture(scope="module")
def sorting():
    scene = load_scene(SORTING)
    return scene, reach(scene)


def test_a_one_robot_view_of_a_two_arm_scene_is_a_scene():
    scene = load_scene(SERVING)
    right = scene.robot_named("right")
    alone = view(scene, right)
    assert alone.robot is right and alone.robots == (right,) and alone.start_area == "IR"
    assert alone.locations == scene.locations and alone.graph == scene.graph


def test_serving_left_reaches_everything_and_customer_1_is_left_only(serving):
    scene, reached = serving
    assert scene.robot_names == ("left", "right")
    assert [scene.start_area_of(r) for r in scene.robots] == ["IL", "IR"]
    assert set(locations_reached(scene, reached["left"]).values()) == {"all"}
    right = locations_reached(scene, reached["right"])
    assert {loc for loc, r in right.items() if r == "all"} == set(SERVING_RIGHT_REACHES)
    assert {loc for loc, r in right.items() if r == "none"} == {"T1", "T2"}
    assert {"cus1"} == scene.location("T1").labels == scene.location("T2").labels
    for obj in scene.objects:  # every object starts where both arms reach it
        assert all((obj.name, obj.initial) in pairs for pairs in reached.values())


def test_serving_one_arm_baseline_the_left_reaches_everything_beside_the_parked_right():
    scene = load_scene(SERVING)
    with build_backend(scene, robot="left", parked="start") as backend:
        for obj in scene.objects:
            for loc in scene.locations:
                pre = backend.preimage(obj.name, loc.name)
                assert pre.status is PreimageStatus.OK, pre.reason


def test_sorting_bins_are_one_arms_and_the_middle_both(sorting):
    scene, reached = sorting
    left = locations_reached(scene, reached["left"])
    right = locations_reached(scene, reached["right"])
    ends = {"B1": "all", "B2": "all", "B3": "all", "B4": "none", "B5": "none", "B6": "none"}
    assert left == ends | {"M1": "all", "M2": "all", "M3": "all"}
    mirrored = {"B1": "B4", "B2": "B5", "B3": "B6", "B4": "B1", "B5": "B2", "B6": "B3"}
    assert right == {mirrored.get(loc, loc): r for loc, r in left.items()}
    assert len(scene.objects) == 6 and len(scene.locations) <= 14


def test_sorting_forces_two_handovers_through_the_middle(sorting):
    scene, reached = sorting

    def robots_at(obj: str, loc: str) -> set[str]:
        return {r for r, pairs in reached.items() if (obj, loc) in pairs}

    crossing = set()
    for obj in scene.objects:
        (bin_loc,) = [loc.name for loc in scene.locations if f"bin{obj.name[1]}" in loc.labels]
        if not robots_at(obj.name, obj.initial) & robots_at(obj.name, bin_loc):
            crossing.add(obj.name)
    assert crossing == {"o1", "o4"}
    assert {o.name: o.initial for o in scene.objects} == SORTING_START
    occupied = {o.initial for o in scene.objects}
    assert {loc.name for loc in scene.locations} - occupied == {"M1", "M2", "M3"}


@pytest.mark.parametrize("table", ["serving", "sorting"])
def test_the_graph_joins_each_start_area_to_what_its_arm_reaches(table, request):
    scene, reached = request.getfixturevalue(table)
    for robot in scene.robots:
        area = scene.start_area_of(robot)
        joined = {b if a == area else a for a, b in scene.graph.edges if area in (a, b)}
        assert joined == {loc for _, loc in reached[robot.name]}, robot.name


@pytest.mark.parametrize("table", ["serving", "sorting"])
def test_the_arms_stay_apart_at_their_starts_and_when_one_works(table, request):
    scene, reached = request.getfixturevalue(table)
    models = {r.name: load_robot_spec(r) for r in scene.robots}
    left, right = scene.robots
    start_gap = arm_distance(models["left"], left.start, models["right"], right.start)
    assert start_gap >= ARM_GAP
    for robot, other in ((left, right), (right, left)):
        first = {}  # one object's configurations per location: the objects share a grasp
        for (_, loc), configs in reached[robot.name].items():
            first.setdefault(loc, configs)
        gaps = [
            arm_distance(models[robot.name], q, models[other.name], other.start)
            for configs in first.values()
            for q in configs
        ]
        assert float(np.min(gaps)) >= ARM_GAP, (robot.name, min(gaps))
