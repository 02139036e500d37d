"""Other robots standing still are world bodies: their link shapes and what they hold."""

import numpy as np
import pytest
from _two_arm_scene import (
    SIDEWAYS,
    START,
    fcl_parts,
    meet,
    min_distance,
    tcp_config,
    two_arm_scene,
)

from ltlmanip.collision import CollisionWorld, checked_pairs, interpolate
from ltlmanip.errors import RobotError, UnknownNameError
from ltlmanip.robot import load_robot_spec
from ltlmanip.world import Parked, WorldState


@pytest.fixture(scope="module")
def two():
    scene = two_arm_scene()
    left, right = (load_robot_spec(s) for s in scene.robots)
    world = CollisionWorld(
        scene, right, checked_pairs(right), clearance=0.005, name="right", others={"left": left}
    )
    return scene, left, right, world


def resting(scene, skip=()):
    return tuple(sorted((o.name, o.initial) for o in scene.objects if o.name not in skip))


def test_a_parked_robot_blocks_a_configuration_and_fcl_distance_agrees(two):
    scene, left, right, world = two
    q_left = tcp_config(left, (0.5, 0.0, 0.3))
    q_right = tcp_config(right, (0.5, 0.0, 0.3))  # both grippers at the same point
    alone = WorldState(resting(scene), None)
    beside = WorldState(resting(scene), None, None, (Parked("left", q_left),))
    assert world.checker(alone).valid(q_right)
    assert not world.checker(beside).valid(q_right)
    assert "left/panda_" in world.checker(beside).explain(q_right)
    # from the right arm's start (free) into the left arm: the checker's verdict is FCL's
    # distance between the right arm's shapes and the left arm's, at either margin
    Q = interpolate(START, q_right, 0.02)
    assert world.checker(alone).first_invalid(Q) is None
    left_parts = fcl_parts(scene, left, "left", q_left)
    for margin in (0.0, 0.005):
        ref = world.checker(beside, margin=margin)
        verdicts = []
        for q in Q:
            right_parts = fcl_parts(scene, right, "right", q)
            clear = not any(meet(a, b, margin) for _, a in right_parts for _, b in left_parts)
            assert ref.valid(q) == clear, (margin, min_distance(right_parts, left_parts))
            verdicts.append(clear)
        assert verdicts[0] and not verdicts[-1]
        first_bad = verdicts.index(False)
        assert ref.first_invalid(Q) == first_bad
        assert world.fast_checker(beside, margin=margin).first_invalid(Q) == first_bad


def test_the_clearance_applies_to_a_parked_robot(two):
    scene, left, right, world = two
    q_left = tcp_config(left, (0.5, 0.0, 0.3))
    beside = WorldState(resting(scene), None, None, (Parked("left", q_left),))
    touching, free = world.checker(beside, margin=0.0), world.checker(beside)
    good, bad = np.asarray(START), np.asarray(tcp_config(right, (0.5, 0.0, 0.3)))
    for _ in range(30):  # bisect onto contact
        mid = (good + bad) / 2
        good, bad = (mid, bad) if touching.valid(mid) else (good, mid)
    gap = min_distance(
        fcl_parts(scene, right, "right", good), fcl_parts(scene, left, "left", q_left)
    )
    assert 0 <= gap < 0.001
    assert touching.valid(good) and not free.valid(good)
    assert "(under the clearance of 5 mm) from left/" in free.explain(good)


def test_a_parked_robot_holding_an_object_blocks_with_the_object(two):
    scene, left, right, world = two
    q_left = tcp_config(left, (0.5, 0.2, 0.3), rotation=SIDEWAYS)  # bar: y from 0.05 to 0.35
    q_right = tcp_config(right, (0.5, 0.0, 0.3))  # a finger at the bar's end
    placed = resting(scene, skip=("bar",))
    empty = WorldState(placed, None, None, (Parked("left", q_left),))
    holding = WorldState(placed, None, None, (Parked("left", q_left, "bar", "top"),))
    assert world.checker(empty).valid(q_right)
    assert world.fast_checker(empty).first_invalid([q_right]) is None
    assert not world.checker(holding).valid(q_right)
    assert world.fast_checker(holding).first_invalid([q_right]) == 0
    assert world.checker(holding).explain(q_right).endswith("collides with left/holds bar")
    # the bar is where the left arm's end effector and the grasp put it
    bar = fcl_parts(scene, left, "left", q_left, ("bar", "top"))[-1][1]
    assert np.allclose(bar.getTranslation(), (0.5, 0.2, 0.3), atol=1e-6)
    bodies = {b.name: b for b in world.env_bodies(holding)}
    assert np.allclose(bodies["left/holds bar"].center, bar.getTranslation())
    assert "bar" not in bodies  # held, so not at rest at its location


def test_parked_bodies_are_named_and_memoised(two):
    _, left, _, world = two
    parked = Parked("left", START, "cup_l", None)
    bodies = world.parked_bodies(parked)
    assert world.parked_bodies(Parked("left", START, "cup_l", None)) is bodies
    assert [b.name for b in bodies] == [f"left/{s.link}" for s in left.shapes] + [
        "left/holds cup_l"
    ]


def test_a_world_parked_in_every_check_and_the_world_state_wins():
    scene = two_arm_scene()
    left, right = (load_robot_spec(s) for s in scene.robots)
    q_left = tcp_config(left, (0.5, 0.0, 0.3))
    q_right = tcp_config(right, (0.5, 0.0, 0.3))
    world = CollisionWorld(
        scene,
        right,
        checked_pairs(right),
        name="right",
        others={"left": left},
        parked=(Parked("left", q_left),),
    )
    plain = WorldState(resting(scene), None)
    named = WorldState(resting(scene), None, None, (Parked("left", q_left),))
    assert world.resolve(plain) == named
    assert world.checker(plain) is world.checker(named)
    assert not world.checker(plain).valid(q_right)
    away = WorldState(resting(scene), None, None, (Parked("left", START),))
    assert world.resolve(away) == away and world.checker(away).valid(q_right)


def test_unknown_or_misshapen_parked_robots_are_refused(two):
    scene, _, right, world = two
    state = WorldState(resting(scene), None, None, (Parked("middle", START),))
    with pytest.raises(UnknownNameError, match=r"unknown robot 'middle'.*valid robots: left"):
        world.checker(state)
    with pytest.raises(RobotError, match=r"robot 'left' parked at 3 joint values"):
        world.checker(WorldState(resting(scene), None, None, (Parked("left", (0, 0, 0)),)))
    with pytest.raises(UnknownNameError, match="unknown robot 'right'"):
        CollisionWorld(scene, right, (), name="right", parked=(Parked("right", START),))
