"""Gaps planning ignores: the open gripper around a held object, an object over its support."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from ltlmanip.collision import CollisionWorld, gripper_clearance, support_clearance
from ltlmanip.robot import load_robot_spec
from ltlmanip.scene import load_scene

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def serving():
    scene = load_scene(ROOT / "scenes" / "serving.toml")
    return scene, load_robot_spec(scene.robot)


def test_the_open_hand_leaves_its_half_opening_less_the_radius(serving):
    scene, model = serving
    world = CollisionWorld(scene, model, ())
    for name in ("can", "tipjar"):
        obj = scene.object(name)
        gap, link = gripper_clearance(world, name, obj.grasps[0].name)
        # fingers 0.04 m open each side of the TCP; the objects are cylinders about it
        assert gap == pytest.approx(0.04 - obj.geometry.radius, abs=1e-6)
        assert link in ("panda_leftfinger", "panda_rightfinger")


def test_an_object_wider_than_the_hand_touches_it(serving):
    scene, model = serving
    wide = tuple(
        dataclasses.replace(o, geometry=dataclasses.replace(o.geometry, radius=0.05))
        if o.name == "tipjar"
        else o
        for o in scene.objects
    )
    world = CollisionWorld(dataclasses.replace(scene, objects=wide), model, ())
    assert gripper_clearance(world, "tipjar", "grasp") == (0.0, "panda_leftfinger")


def test_support_is_the_distance_to_the_nearest_obstacle(serving):
    scene, model = serving
    world = CollisionWorld(scene, model, ())
    assert support_clearance(world, "can", "T4") == 0.0  # standing on the table
    no_table = tuple(o for o in scene.obstacles if o.name != "table")
    world = CollisionWorld(dataclasses.replace(scene, obstacles=no_table), model, ())
    assert support_clearance(world, "can", "T4") > 0.01
    bare = CollisionWorld(dataclasses.replace(scene, obstacles=()), model, ())
    assert support_clearance(bare, "can", "T4") == np.inf
