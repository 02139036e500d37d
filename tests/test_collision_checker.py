"""Known colliding and free configurations, attached objects, edges, dense paths."""

import numpy as np
import pytest
from _motion_scene import START, serving_scene

from ltlmanip.collision import Allowance, CollisionWorld, checked_pairs, interpolate
from ltlmanip.geometry import Pose
from ltlmanip.robot import link_pose, load_robot, solve_ik
from ltlmanip.scene import Box, Obstacle
from ltlmanip.world import WorldState

DOWN = np.diag([1.0, -1.0, -1.0])  # gripper z pointing down


@pytest.fixture(scope="module")
def setup():
    wall = Obstacle("wall", Box((0.3, 0.02, 0.3)), Pose((0.5, -0.15, 0.35)))
    scene = serving_scene(extra=(wall,))
    spec = scene.robot
    model = load_robot(
        spec.urdf, ee_link=spec.ee_link, joints=spec.joints, fixed_joints=spec.fixed_joints
    )
    return scene, model, CollisionWorld(scene, model, checked_pairs(model))


def tcp_at(model, xyz, ref=START):
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = DOWN, xyz
    r = solve_ik(model, T, reference=ref)
    assert r.config is not None, r.reason
    return r.config


def placements(scene, skip=()):
    return tuple(sorted((o.name, o.initial) for o in scene.objects if o.name not in skip))


def test_start_free(setup):
    scene, _, world = setup
    assert world.checker(WorldState(placements(scene), None)).valid(START)


def test_gripper_into_table(setup):
    _scene, model, world = setup
    c = world.checker(WorldState((), None))
    q = tcp_at(model, (0.45, 0.2, 0.0))  # fingertips 9 mm below the table top
    assert not c.valid(q)
    assert "collides with table" in c.explain(q)


def test_gripper_into_object_and_grasp_allowance(setup):
    scene, model, world = setup
    cup = scene.object("cup2")
    T = scene.location(cup.initial).pose.matrix() @ cup.grasp.matrix()
    q = solve_ik(model, T, reference=START).config
    assert world.checker(WorldState(placements(scene), None)).valid(q)  # fingers straddle it
    T[2, 3] -= 0.03  # now the hand's underside is inside the cup's top
    q = solve_ik(model, T, reference=START).config
    plain = world.checker(WorldState(placements(scene), None))
    assert not plain.valid(q) and "collides with cup2" in plain.explain(q)
    grasping = world.checker(WorldState(placements(scene), None), Allowance(gripper_touches="cup2"))
    assert grasping.valid(q)


def test_out_of_limits(setup):
    _, _model, world = setup
    q = np.array(START)
    q[3] = 0.5
    c = world.checker(WorldState((), None))
    assert not c.valid(q) and "panda_joint4" in c.explain(q)


def test_self_collision(setup):
    _, model, world = setup
    c = world.checker(WorldState((), None))
    rng = np.random.default_rng(3)
    for q in rng.uniform(model.lower, model.upper, (400, 7)):
        if c.explain(q).startswith("self-collision"):
            assert not c.valid(q)
            return
    pytest.fail("no self-colliding sample among 400")


def test_held_object_hits_obstacle_gripper_free(setup):
    _scene, model, world = setup
    # TCP 0.2 m above the table on the wall's side: the gripper clears the wall top
    # (z=0.5) only if the held cup (hanging 0.085 m below the TCP) does not.
    q = tcp_at(model, (0.5, -0.15, 0.56))
    empty = world.checker(WorldState((), None))
    holding = world.checker(WorldState((), "cup0"))
    assert empty.valid(q)
    assert not holding.valid(q)
    assert "held object cup0 collides with wall" in holding.explain(q)


def test_held_object_not_checked_against_gripper(setup):
    _scene, model, world = setup
    holding = world.checker(WorldState((), "cup0"))
    q = tcp_at(model, (0.45, 0.3, 0.3))
    assert holding.valid(q)


def test_edge_and_batch_agree_with_single(setup):
    scene, model, world = setup
    c = world.checker(WorldState(placements(scene), None))
    a = tcp_at(model, (0.52, 0.15, 0.25))
    b = tcp_at(model, (0.52, 0.15, -0.05), ref=a)
    Q = interpolate(a, b, 0.01)
    first = c.first_invalid(Q)
    singles = [c.valid(q) for q in Q]
    assert first is not None and singles.index(False) == first
    assert not c.edge_valid(a, b)
    assert c.edge_valid(a, Q[first - 1])


def test_check_path_reports_where(setup):
    scene, model, world = setup
    c = world.checker(WorldState(placements(scene), None))
    a = tcp_at(model, (0.52, 0.15, 0.25))
    b = tcp_at(model, (0.52, 0.15, -0.05), ref=a)
    assert c.check_path((START, a)) is None
    msg = c.check_path((START, a, b))
    assert msg.startswith("segment 1 (of 2)") and "table" in msg


def test_resting_object_touches_support(setup):
    _, _, world = setup
    assert world.supports("cup0", "l0") == ("table",)
    assert link_pose(world.model, START)[2, 3] > 0.3


@pytest.mark.parametrize("held", [None, "cup0"])
def test_broadphase_agrees_with_brute_force(setup, held):
    """The pruned check equals testing every shape against every body (``explain``)."""
    scene, model, world = setup
    c = world.checker(WorldState(placements(scene, skip=(held,)), held))
    Q = np.random.default_rng(7).uniform(model.lower, model.upper, (300, 7))
    fast = [c.valid(q) for q in Q]
    assert fast == [c.explain(q) == "valid" for q in Q]
    first = c.first_invalid(Q)
    assert first == (fast.index(False) if False in fast else None)
    assert 0 < sum(fast) < len(fast)


@pytest.mark.parametrize("allowed", [False, True])
def test_batch_agrees_with_brute_force_at_contacts(setup, allowed):
    """Near the table, an object and the wall (grasp approaches, a held object set down),
    the batch check of each sample equals testing every shape against every body."""
    scene, model, world = setup
    cup = scene.object("cup2")
    T = scene.location(cup.initial).pose.matrix() @ cup.grasp.matrix()
    grasp = solve_ik(model, T, reference=START).config
    T[2, 3] -= 0.06
    deep = solve_ik(model, T, reference=grasp).config
    wall = tcp_at(model, (0.5, -0.15, 0.5))
    approach = interpolate(START, grasp, 0.01)
    rng = np.random.default_rng(11)
    Q = np.vstack([approach, interpolate(grasp, deep, 0.002), interpolate(grasp, wall, 0.01)])
    Q = np.vstack([Q, Q + rng.normal(0.0, 0.05, Q.shape)])
    rest = WorldState(placements(scene), None)
    held = WorldState(placements(scene, skip=("cup2",)), "cup2")
    checkers = [
        world.checker(rest, Allowance(gripper_touches="cup2") if allowed else None),
        world.checker(held, Allowance(held_support="l2") if allowed else None),
    ]
    for c in checkers:
        brute = [c.explain(q) == "valid" for q in Q]
        assert [c.first_invalid(q[None]) is None for q in Q] == brute
        assert [c.valid(q) for q in Q] == brute
        assert c.first_invalid(Q) == (brute.index(False) if False in brute else None)
        assert 0 < sum(brute) < len(brute)
        beyond = np.array(START)
        beyond[3] = 0.5  # outside panda_joint4's limits
        assert c.first_invalid(np.vstack([beyond, Q])) == 0


def test_close_pairs_prefilter_keeps_exactly_the_pairs_within_reach():
    """Pairs ruled out by the boxes around all samples' centres are within reach in no
    sample: the indices, and their order, are those of measuring every pair."""
    from ltlmanip.collision._checker import _close_pairs

    rng = np.random.default_rng(3)
    for m, n in ((0, 5), (1, 5), (40, 12), (200, 3)):
        A = rng.uniform(-1, 1, (m, n, 3)) + rng.uniform(-2, 2, (1, n, 3))
        B = rng.uniform(-1, 1, (m, 4, 3))
        ia = rng.integers(0, n, 30)
        ib = rng.integers(0, 4, 30)
        reach2 = rng.uniform(0.0, 2.0, 30) ** 2
        d = A[:, ia] - B[:, ib]
        want = np.nonzero(np.einsum("...k,...k->...", d, d) <= reach2)
        got = _close_pairs(A, ia, B, ib, reach2)
        assert [g.tolist() for g in got] == [w.tolist() for w in want]
        assert len(want[0]) > 0 or m == 0
    empty = _close_pairs(A, ia[:0], B, ib[:0], reach2[:0])
    assert [len(e) for e in empty] == [0, 0]
