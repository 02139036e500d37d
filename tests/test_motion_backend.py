"""OMPL motion queries through build_backend: held objects, clutter, resume, errors, two arms."""

import dataclasses

import numpy as np
import pytest
from _motion_scene import START, robot_spec, serving_scene
from _two_arm_scene import tcp_config, two_arm_scene

from ltlmanip.collision import CollisionWorld, checked_pairs, interpolate
from ltlmanip.errors import RobotError, UnknownNameError
from ltlmanip.geometry import Pose
from ltlmanip.motion import PLANNERS, build_backend
from ltlmanip.robot import load_robot_spec
from ltlmanip.scene import Box, Obstacle
from ltlmanip.world import (
    MotionQuery,
    MotionStatus,
    Parked,
    PreimageStatus,
    RobotContact,
    WorldState,
)

CLUTTER = (
    Obstacle("post1", Box((0.04, 0.04, 0.45)), Pose((0.52, -0.15, 0.225))),
    Obstacle("post2", Box((0.04, 0.04, 0.45)), Pose((0.52, 0.15, 0.225))),
    Obstacle("beam", Box((0.04, 0.34, 0.04)), Pose((0.52, 0.0, 0.47))),
)


@pytest.fixture(scope="module")
def backend():
    b = build_backend(serving_scene(extra=CLUTTER), seed=3)
    yield b
    b.close()


def independent_check(backend, path, world):
    """Re-validate at 0.001 rad with a fresh collision world (not the planner's objects)."""
    scene = backend.scene
    w = CollisionWorld(scene, backend.model, checked_pairs(backend.model))
    return w.checker(world).check_path(path, resolution=0.001)


@pytest.mark.slow
def test_held_query_through_clutter_passes_dense_check(backend):
    a, b = backend.preimage("cup0", "l0"), backend.preimage("cup0", "l2")
    assert a.status is b.status is PreimageStatus.OK
    world = WorldState((("cup1", "l1"), ("cup2", "l5")), "cup0")
    result = backend.plan(MotionQuery(a.config, b.config, world), 20.0)
    assert result.status is MotionStatus.SOLVED, result.message
    assert np.allclose(result.path[0], a.config) and np.allclose(result.path[-1], b.config)
    assert independent_check(backend, result.path, world) is None
    # the straight line is blocked by the posts and the beam, the plan is not
    assert backend.check_path((a.config, b.config), world) is not None


@pytest.mark.slow
def test_timeout_then_resume(backend):
    a, b = backend.preimage("cup1", "l3"), backend.preimage("cup1", "l2")
    world = WorldState((("cup0", "l0"), ("cup2", "l5")), "cup1")
    query = MotionQuery(a.config, b.config, world)
    # no straight-line shortcut (post1 is in the way), and a zero budget ends OMPL's
    # solve before its first iteration: the first call always times out
    assert "post1" in backend.check_path((a.config, b.config), world)
    first = backend.plan(query, 0.0)
    assert first.status is MotionStatus.TIMEOUT and first.total_time > 0
    second = backend.plan(query, 20.0)
    assert second.total_time > first.total_time
    assert second.tree_size >= first.tree_size
    assert second.status is MotionStatus.SOLVED


def test_invalid_goal(backend):
    world = WorldState((("cup0", "l0"),), None)
    goal = backend.preimage("cup0", "l0").contact  # gripper touching cup0, not allowed here
    q = list(START)
    q[3] = -0.01  # outside panda_joint4's limits
    r = backend.plan(MotionQuery(START, tuple(q), world), 1.0)
    assert r.status is MotionStatus.INVALID and "panda_joint4" in r.message
    assert goal is not None


def test_preimage_contact_and_approach(backend):
    p = backend.preimage("cup1", "l3")
    assert p.status is PreimageStatus.OK
    assert p.approach[0] == p.config and p.approach[-1] == p.contact
    assert backend.preimage("cup1", "l3") is p  # cached


def test_unreachable_pair_is_reported():
    far = dataclasses.replace(
        serving_scene(),
        locations=tuple(
            dataclasses.replace(loc, pose=Pose((1.6, 0.0, 0.06))) if loc.name == "l5" else loc
            for loc in serving_scene().locations
        ),
    )
    with build_backend(far) as b:
        p = b.preimage("cup0", "l5")
        assert p.status is PreimageStatus.INFEASIBLE and p.config is None
        assert p.reason.startswith("cup0 at l5: pre-image: no IK solution")
        with pytest.raises(UnknownNameError, match="valid locations"):
            b.preimage("cup0", "nowhere")


def test_planner_registry_and_unknown_planner():
    assert {"KPIECE1", "RRTConnect", "BKPIECE1", "RRT", "PRM"} <= set(PLANNERS)
    with pytest.raises(UnknownNameError, match=r"unknown planner 'KPIECE'.*KPIECE1"):
        build_backend(serving_scene(), planner="KPIECE")


@pytest.mark.parametrize("name", ["RRTConnect", "BKPIECE1", "RRT", "PRM"])
def test_other_planners_solve(name):
    with build_backend(serving_scene(), planner=name) as b:
        a, g = b.preimage("cup0", "l0"), b.preimage("cup0", "l1")
        r = b.plan(MotionQuery(a.config, g.config, WorldState((), "cup0")), 5.0)
        assert (
            r.status is MotionStatus.SOLVED and b.check_path(r.path, WorldState((), "cup0")) is None
        )


def test_start_out_of_limits():
    spec = robot_spec(start=(0.0, -0.785, 0.0, 0.3, 0.0, 1.571, 0.785))
    with pytest.raises(RobotError, match=r"robot.start: panda_joint4 = 0.3 is outside"):
        build_backend(serving_scene(spec))


def test_start_in_collision():
    spec = robot_spec(
        start=(0.0, 1.7, 0.0, -0.1, 0.0, 1.571, 0.785)
    )  # TCP 2 cm under the table top
    with pytest.raises(RobotError, match=r"robot.start is in collision: link .* collides with"):
        build_backend(serving_scene(spec))


def test_start_wrong_length():
    with pytest.raises(RobotError, match=r"robot.start has 3 values"):
        build_backend(serving_scene(robot_spec(start=(0.0, 0.0, 0.0))))


def test_no_robot():
    with pytest.raises(RobotError, match="no \\[robot\\]"):
        build_backend(dataclasses.replace(serving_scene(), robot=None, robots=()))


def test_without_resume_a_timed_out_query_starts_afresh_and_without_reuse_replans(backend):
    a, b = backend.preimage("cup1", "l3"), backend.preimage("cup1", "l2")
    world = WorldState((("cup0", "l0"),), "cup1")  # not the resume test's world: a new query
    query = MotionQuery(a.config, b.config, world)
    first = backend.plan(query, 0.0, resume=False)
    again = backend.plan(query, 0.0, resume=False)
    assert first.status is again.status is MotionStatus.TIMEOUT
    assert again.total_time == pytest.approx(again.time)  # nothing carried over
    backend.plan(query, 0.0)
    resumed = backend.plan(query, 0.0)
    assert resumed.total_time > resumed.time  # with resume (the default) the tree is kept
    easy = MotionQuery(a.config, a.config, WorldState((), "cup1"))
    solved = backend.plan(easy, 1.0)
    assert solved.status is MotionStatus.SOLVED
    assert backend.plan(easy, 1.0) is solved
    assert backend.plan(easy, 1.0, reuse=False) is not solved


# -- several robots -------------------------------------------------------------------------
def test_a_backend_moves_the_named_robot_around_the_parked_one():
    scene = two_arm_scene()
    left = load_robot_spec(scene.robot_named("left"))
    q_left = tcp_config(left, (0.5, 0.0, 0.3))  # reaching across the table's middle
    with build_backend(scene, robot="right", parked={"left": q_left}, seed=1) as b:
        assert b.robot_name == "right" and b.other_robots == ("left",)
        assert b.parked == (Parked("left", q_left),)
        start, goal = tcp_config(b.model, (0.3, 0.1, 0.3)), tcp_config(b.model, (0.7, -0.15, 0.3))
        world = WorldState(tuple(sorted((o.name, o.initial) for o in scene.objects)), None)
        assert "left/" in b.check_path((start, goal), world, clearance=0.0)  # through the arm
        result = b.plan(MotionQuery(start, goal, world), 20.0)
        assert result.status is MotionStatus.SOLVED and result.message != "shortcut"
        beside = dataclasses.replace(world, others=(Parked("left", q_left),))
        assert b.check_path(result.path, beside, reference=True) is None
        # and by a collision world that shares nothing with the planner's
        right = b.model
        fresh = CollisionWorld(
            scene, right, checked_pairs(right), name="right", others={"left": left}
        )
        assert fresh.checker(beside, margin=b.clearance).check_path(result.path, 0.001) is None
        assert fresh.checker(world).check_path(result.path) is None  # (left not there)


def test_without_parked_robots_others_are_where_the_world_state_puts_them():
    scene = two_arm_scene()
    with build_backend(scene) as b:  # the first robot, nothing parked
        assert b.robot_name == "left" and b.parked == ()
        right = load_robot_spec(scene.robot_named("right"))
        q_left = tcp_config(b.model, (0.5, 0.0, 0.3))
        world = WorldState((), None)
        assert b.check_path((q_left,), world) is None
        there = dataclasses.replace(
            world, others=(Parked("right", tcp_config(right, (0.5, 0, 0.3))),)
        )
        assert "right/" in b.check_path((q_left,), there)
        assert b.first_invalid([q_left], there, reference=True) == 0


def test_parked_at_start_and_robot_errors_name_the_robot():
    scene = two_arm_scene()
    with build_backend(scene, robot="right", parked="start") as b:
        assert b.parked == (Parked("left", START),)
    with pytest.raises(
        UnknownNameError, match=r"unknown robot 'middle'.*valid robots: left, right"
    ):
        build_backend(scene, robot="middle")
    with pytest.raises(UnknownNameError, match=r"parked beside 'right'.*valid robots: left$"):
        build_backend(scene, robot="right", parked={"right": START})
    with pytest.raises(RobotError, match=r"robots\[0\] \(left\): parked has 3 values but joints"):
        build_backend(scene, robot="right", parked={"left": (0.0, 0.0, 0.0)})
    left, right = (load_robot_spec(r) for r in scene.robots)
    blocked = tcp_config(right, (0.5, 0.0, 0.3))
    moved = dataclasses.replace(scene.robot_named("right"), start=blocked)
    crowded = dataclasses.replace(scene, robots=(scene.robots[0], moved), robot=scene.robots[0])
    build_backend(crowded, robot="right").close()  # free with the left arm out of the world
    with pytest.raises(RobotError, match=r"robots\[1\] \(right\): start is in collision: .* left/"):
        build_backend(crowded, robot="right", parked={"left": tcp_config(left, (0.5, 0, 0.3))})


def test_first_robot_contact_of_two_timed_trajectories():
    scene = two_arm_scene()
    with build_backend(scene, robot="left") as b:
        right = load_robot_spec(scene.robot_named("right"))
        QL = interpolate(START, tcp_config(b.model, (0.45, -0.1, 0.3)), 0.01)
        QR = interpolate(START, tcp_config(right, (0.45, 0.1, 0.3)), 0.01)
        n = min(len(QL), len(QR))
        QL, QR = (
            QL[np.linspace(0, len(QL) - 1, n).astype(int)],
            QR[np.linspace(0, len(QR) - 1, n).astype(int)],
        )
        found = b.first_robot_contact(QL, "right", QR)  # at the backend's clearance
        assert isinstance(found, RobotContact) and 0 < found.sample < n
        a, c = found.parts
        assert found.message.startswith(f"{a} and {c} come ")
        assert found.message.endswith(f"(under the clearance of 5 mm) at sample {found.sample}")
        touch = b.first_robot_contact(QL, "right", QR, reference=False, clearance=0.0)
        assert touch is not None and touch.sample >= found.sample
        assert touch.message.endswith(f" collide at sample {touch.sample}")
        assert b.first_robot_contact(QL[: found.sample], "right", QR[: found.sample]) is None
        apart = b.first_robot_contact(QL[:1], "right", QR[:1], held=("cup_l", None))
        assert apart is None
