"""The sphere broad phase never clears a state FCL rejects (every bundled scene, a mesh robot,
a robot beside another one)."""

from pathlib import Path

import numpy as np
import pytest
from _two_arm_scene import SIDEWAYS, tcp_config, two_arm_scene
from test_robot_urdf import mesh_robot_spec, write_mesh_robot

from ltlmanip.collision import DENSE_RESOLUTION, CollisionWorld, checked_pairs, interpolate
from ltlmanip.collision._world import Allowance
from ltlmanip.geometry import Pose
from ltlmanip.robot import load_robot_spec
from ltlmanip.scene import (
    Box,
    Cylinder,
    Grasp,
    Location,
    LocationGraph,
    Obstacle,
    Scene,
    SceneObject,
    Sphere,
    load_scene,
)
from ltlmanip.world import Parked, WorldState

SCENES = sorted(Path(__file__).resolve().parents[1].glob("scenes/*.toml"))


def near_contact(ref, lower, upper, rng, n: int) -> np.ndarray:
    """Configurations within a few millimetres of contact: the boundary between a valid
    and an invalid random configuration (bisection), jittered a little."""
    out = []
    tries = 0
    while len(out) < n and tries < 40 * n:
        tries += 1
        a, b = rng.uniform(lower, upper, (2, len(lower)))
        va, vb = ref.first_invalid(a[None]) is None, ref.first_invalid(b[None]) is None
        if va == vb:
            continue
        good, bad = (a, b) if va else (b, a)
        for _ in range(14):
            mid = (good + bad) / 2
            if ref.first_invalid(mid[None]) is None:
                good = mid
            else:
                bad = mid
        for q in (good, bad, good + rng.normal(0, 0.003, len(lower))):
            out.append(np.clip(q, lower, upper))
    return np.array(out)


def worlds(scene: Scene):
    """The initial world, and one with each of (up to) two objects held by its first grasp."""
    placed = tuple(sorted((o.name, o.initial) for o in scene.objects))
    yield WorldState(placed, None), None
    for obj in scene.objects[:2]:
        rest = tuple(p for p in placed if p[0] != obj.name)
        support = Allowance(held_support=obj.initial)
        yield WorldState(rest, obj.name, obj.grasps[0].name), support
    if scene.objects:
        obj = scene.objects[0]
        yield WorldState(placed, None), Allowance(gripper_touches=obj.name)


def assert_never_clears_more(world: CollisionWorld, state, allow, rng, n: int) -> int:
    """Check fast vs reference on near-contact states; returns how many were checked."""
    m = world.model
    checked = 0
    for margin in (0.0, 0.005):
        ref = world.checker(state, allow, margin=margin)
        fast = world.fast_checker(state, allow, margin=margin)
        Q = near_contact(ref, m.lower, m.upper, rng, n)
        for q in Q:
            r = ref.first_invalid(q[None]) is None
            f = fast.first_invalid(q[None]) is None
            assert f == r, f"sphere broad phase {'cleared' if f else 'rejected'} {list(q)}"
        if len(Q):  # the same states as one batch
            bad_ref, bad_fast = ref.first_invalid(Q), fast.first_invalid(Q)
            assert bad_ref == bad_fast
        checked += len(Q)
    return checked


@pytest.mark.parametrize("path", SCENES, ids=[p.stem for p in SCENES])
def test_spheres_never_clear_a_state_fcl_rejects_in_bundled_scenes(path):
    scene = load_scene(path)
    if scene.robot is None:
        pytest.skip("task-only scene")
    model = load_robot_spec(scene.robot)
    world = CollisionWorld(scene, model, checked_pairs(model))
    rng = np.random.default_rng(abs(hash(path.stem)) % 2**32)
    checked = sum(
        assert_never_clears_more(world, state, allow, rng, 8) for state, allow in worlds(scene)
    )
    assert checked > 0


def test_spheres_never_clear_a_state_fcl_rejects_on_a_mesh_robot(tmp_path, monkeypatch):
    monkeypatch.setenv("LTLMANIP_CACHE_DIR", str(tmp_path / "cache"))
    urdf, pkgs = write_mesh_robot(tmp_path)
    spec = mesh_robot_spec(urdf, pkgs)
    obstacles = (
        Obstacle("wall", Box((0.02, 0.02, 0.4)), Pose((0.2, 0.2, 0.2))),
        Obstacle("post", Cylinder(0.02, 0.3), Pose((-0.15, 0.1, 0.3), (0.9239, 0.3827, 0, 0))),
        Obstacle("ball", Sphere(0.03), Pose((0.0, -0.25, 0.35))),
    )
    locs = (Location("a", Pose((0.3, 0, 0.3)), frozenset()),)
    cube = SceneObject("cube", Box((0.04, 0.04, 0.04)), "a", (Grasp("top", Pose((0, 0, 0.03))),))
    scene = Scene(
        "mesh", "", None, spec, obstacles, locs, (cube,), LocationGraph(("I",), (("I", "a"),)), "I"
    )
    model = load_robot_spec(spec)
    world = CollisionWorld(scene, model, checked_pairs(model))
    rng = np.random.default_rng(7)
    checked = sum(
        assert_never_clears_more(world, state, allow, rng, 30) for state, allow in worlds(scene)
    )
    assert checked > 100


def test_spheres_clear_most_states_of_a_free_edge():
    """The point of the broad phase: a collision-free edge rarely reaches FCL."""
    scene = load_scene(SCENES[0].parent / "shelf.toml")
    model = load_robot_spec(scene.robot)
    world = CollisionWorld(scene, model, checked_pairs(model), clearance=0.005)
    state = WorldState(tuple(sorted((o.name, o.initial) for o in scene.objects)), None)
    fast = world.fast_checker(state)
    start = np.asarray(scene.robot.start)
    Q = start + np.linspace(0, 0.3, 200)[:, None] * np.r_[1.0, np.zeros(model.n_joints - 1)]
    assert fast.first_invalid(Q) is None
    assert fast.narrow < 0.05 * fast.states


def near_contact_from(ref, blocked, lower, upper, rng, n: int) -> np.ndarray:
    """Configurations within a few millimetres of contact on lines from ``blocked`` (an
    invalid configuration) to random ones around it: each boundary (bisection), jittered."""
    out = []
    for _ in range(n):
        free = np.clip(blocked + rng.normal(0, 0.6, len(blocked)), lower, upper)
        if ref.first_invalid(free[None]) is not None:
            continue
        good, bad = free, blocked
        for _ in range(14):
            mid = (good + bad) / 2
            good, bad = (mid, bad) if ref.first_invalid(mid[None]) is None else (good, mid)
        out += [good, bad, np.clip(good + rng.normal(0, 0.003, len(good)), lower, upper)]
    return np.array(out)


@pytest.mark.parametrize("case", ["beside", "beside its bar", "holding a cup beside"])
def test_spheres_never_clear_a_state_fcl_rejects_beside_a_parked_robot(case):
    scene = two_arm_scene()
    left, right = (load_robot_spec(s) for s in scene.robots)
    world = CollisionWorld(scene, right, checked_pairs(right), name="right", others={"left": left})
    held = ("bar", "top") if case == "beside its bar" else (None, None)
    q_left = tcp_config(left, (0.5, 0.2, 0.3), rotation=SIDEWAYS)
    mine = "cup_r" if case.startswith("holding") else None
    placed = tuple(
        sorted((o.name, o.initial) for o in scene.objects if o.name not in (*held, mine))
    )
    state = WorldState(placed, mine, None, (Parked("left", q_left, *held),))
    blocked = np.array(tcp_config(right, (0.5, 0.15, 0.3)))  # into the left gripper
    rng = np.random.default_rng(22)
    for margin in (0.0, 0.005):
        ref = world.checker(state, margin=margin)
        fast = world.fast_checker(state, margin=margin)
        assert not ref.valid(blocked)
        Q = near_contact_from(ref, blocked, right.lower, right.upper, rng, 40)
        verdicts = [ref.first_invalid(q[None]) is None for q in Q]
        for q, r in zip(Q, verdicts, strict=True):
            f = fast.first_invalid(q[None]) is None
            assert f == r, f"sphere broad phase {'cleared' if f else 'rejected'} {list(q)}"
        assert ref.first_invalid(Q) == fast.first_invalid(Q)
        at_left = [ref.explain(q) for q, r in zip(Q, verdicts, strict=True) if not r]
        assert sum("left/" in why for why in at_left) >= 10, at_left


def edges_near_contact(ref, model, rng, n: int):
    """Edges from valid configurations within millimetres of contact to nearby ones (most
    graze or cross the boundary), and longer edges between random valid configurations."""
    lower, upper = model.lower, model.upper
    Q = near_contact(ref, lower, upper, rng, n)
    starts = [q for q in Q if ref.first_invalid(q[None]) is None]
    free = [q for q in rng.uniform(lower, upper, (8 * n, len(lower))) if ref.valid(q)]
    edges = [(q, np.clip(q + rng.normal(0, 0.15, len(q)), lower, upper)) for q in starts]
    edges += [(q, np.clip(q + rng.normal(0, 0.6, len(q)), lower, upper)) for q in free[:n]]
    return edges


def assert_adaptive_edges_agree(world, state, allow, rng, n: int) -> tuple[int, int]:
    """motion_valid and edge_valid give the dense FCL verdict on every edge; returns (edges
    certified valid, edges rejected)."""
    counts = [0, 0]
    for margin in (0.0, 0.005):
        ref = world.checker(state, allow, margin=margin)
        fast = world.fast_checker(state, allow, margin=margin)
        for q0, q1 in edges_near_contact(ref, world.model, rng, n):
            dense = interpolate(q0, q1, DENSE_RESOLUTION)
            expect = ref.first_invalid(dense[1:]) is None
            assert fast.motion_valid(q0, q1, DENSE_RESOLUTION) == expect, (list(q0), list(q1))
            assert fast.edge_valid(q0, q1) == expect
            assert fast.motion_valid(q0, q1, 0.01) == (
                ref.first_invalid(interpolate(q0, q1, 0.01)[1:]) is None
            )
            counts[0 if expect else 1] += 1
    return counts[0], counts[1]


@pytest.mark.parametrize("path", SCENES, ids=[p.stem for p in SCENES])
def test_adaptive_edge_stepping_gives_the_dense_verdict_in_bundled_scenes(path):
    """A certified edge is valid at every 0.002-rad sample under FCL, and an edge with an
    invalid sample is rejected: edges near contact, with and without a held object."""
    scene = load_scene(path)
    if scene.robot is None:
        pytest.skip("task-only scene")
    model = load_robot_spec(scene.robot)
    world = CollisionWorld(scene, model, checked_pairs(model))
    rng = np.random.default_rng(abs(hash(path.stem)) % 2**32 + 1)
    valid = rejected = 0
    for state, allow in worlds(scene):
        v, r = assert_adaptive_edges_agree(world, state, allow, rng, 6)
        valid, rejected = valid + v, rejected + r
    assert valid > 0 and rejected > 0


def test_adaptive_edge_stepping_gives_the_dense_verdict_on_a_mesh_robot(tmp_path, monkeypatch):
    from test_collision_sphere_kernel import mesh_scene

    monkeypatch.setenv("LTLMANIP_CACHE_DIR", str(tmp_path / "cache"))
    scene = mesh_scene(tmp_path)
    model = load_robot_spec(scene.robot)
    world = CollisionWorld(scene, model, checked_pairs(model))
    rng = np.random.default_rng(8)
    for state, allow in worlds(scene):
        assert_adaptive_edges_agree(world, state, allow, rng, 15)


def test_adaptive_edge_stepping_skips_most_samples_of_a_free_edge():
    scene = load_scene(SCENES[0].parent / "shelf.toml")
    model = load_robot_spec(scene.robot)
    world = CollisionWorld(scene, model, checked_pairs(model), clearance=0.005)
    state = WorldState(tuple(sorted((o.name, o.initial) for o in scene.objects)), None)
    fast = world.fast_checker(state)
    start = np.asarray(scene.robot.start)
    goal = start + np.r_[0.3, np.zeros(model.n_joints - 1)]
    assert fast.motion_valid(start, goal, DENSE_RESOLUTION)
    assert fast.samples == 150
    assert fast.states < fast.samples / 3


@pytest.mark.parametrize("name", ["serving", "cabinet", "roof"])
def test_check_path_gives_the_reference_verdict_and_message_near_contact(name):
    """The planner's check_path walks each edge with certified steps; the verdict and the
    message (segment, state, what collides) are the reference's dense check's."""
    scene = load_scene(SCENES[0].parent / f"{name}.toml")
    model = load_robot_spec(scene.robot)
    world = CollisionWorld(scene, model, checked_pairs(model))
    rng = np.random.default_rng(19)
    verdicts = set()
    for state, allow in worlds(scene):
        for margin in (0.0, 0.005):
            ref = world.checker(state, allow, margin=margin)
            fast = world.fast_checker(state, allow, margin=margin)
            edges = edges_near_contact(ref, model, rng, 4)
            for (q0, q1), (_, q2) in zip(edges, edges[1:] + edges[:1], strict=True):
                path = (tuple(q0), tuple(q1), tuple(q2))
                expect = ref.check_path(path)
                assert fast.check_path(path) == expect, path
                assert fast.check_path(path[:2]) == ref.check_path(path[:2])
                verdicts.add(expect is None)
    assert verdicts == {True, False}


def test_check_path_gives_the_reference_message_on_degenerate_and_out_of_limit_paths():
    scene = load_scene(SCENES[0].parent / "serving.toml")
    model = load_robot_spec(scene.robot)
    world = CollisionWorld(scene, model, checked_pairs(model), clearance=0.005)
    state = WorldState(tuple(sorted((o.name, o.initial) for o in scene.objects)), None)
    ref, fast = world.checker(state), world.fast_checker(state)
    q = tuple(scene.robot.start)
    down = (q[0], 1.4, *q[2:])  # the hand in the table
    out = (99.0, *q[1:])  # outside joint 1's limits
    paths = [(), (q,), (down,), (q, q), (down, down), (q, down), (out,), (q, out)]
    messages = [ref.check_path(p) for p in paths]
    assert [fast.check_path(p) for p in paths] == messages
    assert messages[1] is None and messages[3] is None
    assert all(m is not None for i, m in enumerate(messages) if i not in (1, 3))


def test_the_walk_refuses_a_step_that_is_not_positive():
    """The compiled walk divides by the step without raising (numpy's error model): a
    zero or negative step is refused before it, not walked as one sample."""
    scene = load_scene(SCENES[0].parent / "serving.toml")
    model = load_robot_spec(scene.robot)
    world = CollisionWorld(scene, model, checked_pairs(model))
    state = WorldState(tuple(sorted((o.name, o.initial) for o in scene.objects)), None)
    fast = world.fast_checker(state)
    q = np.asarray(scene.robot.start, dtype=float)
    assert fast.motion_valid(q, q + 0.05, 0.01)
    for step in (0.0, -0.01, float("nan")):
        with pytest.raises(ValueError, match="edge step must be positive"):
            fast.motion_valid(q, q + 0.05, step)
