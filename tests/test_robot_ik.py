"""IK reaches its target within tolerance and the joint limits: a unit case, random reachable
targets on four robots, and every bundled pair."""

import numpy as np
import pytest
from _kin_robots import ROBOTS, kin_robot
from _motion_scene import JOINTS, PANDA, ROOT, START

from ltlmanip.motion import build_backend
from ltlmanip.robot import link_pose, load_robot, solve_ik
from ltlmanip.robot._ik import POS_TOL, ROT_TOL, IkStatus, rotation_error
from ltlmanip.scene import load_scene
from ltlmanip.scene._generate_hard import hard_scenes
from ltlmanip.scene._generate_two_arms import two_arm_scenes

BUNDLED = sorted(
    p for p in (ROOT / "scenes").glob("*.toml") if p.name not in hard_scenes() | two_arm_scenes()
)
"""The thesis' scenes; the hard suite has unreachable pairs by design (docs/hard-scenes.md),
and so have the two-arm scenes, each arm its own (tests/test_scene_two_arms.py)."""
_SEEN: set = set()
"""(robot, obstacles, object shape and grasp, location pose) already checked in another scene."""


def pose_error(model, q, T):
    A = link_pose(model, q)
    return float(np.linalg.norm(A[:3, 3] - T[:3, 3])), float(
        np.linalg.norm(rotation_error(T[:3, :3], A[:3, :3]))
    )


def test_ik_reaches_target_and_prefers_reference():
    model = load_robot(PANDA, ee_link="panda_tcp", joints=JOINTS)
    T = link_pose(model, START)
    T[:3, 3] += [0.1, 0.1, -0.2]
    r = solve_ik(model, T, reference=START)
    assert r.status is IkStatus.OK
    perr, rerr = pose_error(model, r.config, T)
    assert perr < 1e-3 and rerr < 1e-2
    assert model.within_limits(r.config)
    dists = [np.linalg.norm(np.subtract(c, START)) for c in r.candidates]
    assert dists == sorted(dists)


def test_ik_unreachable_and_rejected():
    model = load_robot(PANDA, ee_link="panda_tcp", joints=JOINTS)
    T = np.eye(4)
    T[:3, 3] = (2.0, 0.0, 0.3)
    r = solve_ik(model, T, reference=START, seeds=3)
    assert r.status is IkStatus.UNREACHABLE and "no IK solution" in r.reason
    T = link_pose(model, START)
    r = solve_ik(model, T, reference=START, seeds=2, accept=lambda q: False)
    assert r.status is IkStatus.REJECTED and "in collision" in r.reason


@pytest.mark.slow
@pytest.mark.parametrize("path", BUNDLED, ids=lambda p: p.stem)
def test_every_bundled_pair_has_preimage(path):
    scene = load_scene(path)
    if scene.robot is None:
        pytest.skip("task-only scene")
    r = scene.robot
    robot_key = (
        r.urdf,
        r.base,
        r.joints,
        r.start,
        tuple(sorted(r.fixed_joints.items())),
        r.approach,
        scene.obstacles,
    )
    with build_backend(scene) as backend:
        model = backend.model
        for obj in scene.objects:
            for loc in scene.locations:
                key = (robot_key, obj.geometry, obj.grasp, loc.pose)
                if key in _SEEN:
                    continue
                _SEEN.add(key)
                p = backend.preimage(obj.name, loc.name)
                assert p.config is not None, p.reason
                T = scene.location(loc.name).pose.matrix() @ obj.grasp.matrix()
                perr, rerr = pose_error(model, p.contact, T)
                assert perr < 1e-3 and rerr < 1e-2, (obj.name, loc.name)
                T[2, 3] += scene.robot.approach
                perr, rerr = pose_error(model, p.config, T)
                assert perr < 1e-3 and rerr < 1e-2, (obj.name, loc.name)


@pytest.mark.parametrize("name", ROBOTS)
def test_ik_solutions_meet_their_pose_and_the_joint_limits(name, tmp_path):
    """Targets are poses of random configurations, so each has a solution within limits."""
    model = kin_robot(name, tmp_path)
    rng = np.random.default_rng(4)
    solved = 0
    for _ in range(40):
        T = link_pose(model, rng.uniform(model.lower, model.upper))
        ref = rng.uniform(model.lower, model.upper)
        r = solve_ik(model, T, reference=ref, rng_seed=int(rng.integers(1000)))
        if r.status is not IkStatus.OK:
            assert r.config is None and r.position_error + r.rotation_error > 0
            continue
        solved += 1
        for q in r.candidates:
            assert model.within_limits(q, tol=0.0)
            perr, rerr = pose_error(model, q, T)
            assert perr <= POS_TOL and rerr <= ROT_TOL
        assert r.config == r.candidates[0]
        assert (r.position_error, r.rotation_error) == pytest.approx(
            pose_error(model, r.config, T), abs=1e-12
        )
        dists = [np.linalg.norm(np.subtract(c, ref)) for c in r.candidates]
        assert dists == sorted(dists)
    assert solved >= 38, solved


def test_ik_stops_at_enough_solutions_and_draws_seeds_only_when_needed():
    model = load_robot(PANDA, ee_link="panda_tcp", joints=JOINTS)
    T = link_pose(model, START)
    calls = []

    def accept(q):
        calls.append(q)
        return True

    r = solve_ik(model, T, reference=START, seeds=16, enough=1, accept=accept)
    assert r.solutions == 1 and len(calls) == 1  # the reference itself: no restart
    assert np.allclose(r.config, START, atol=1e-6)
    r = solve_ik(model, T, reference=START, seeds=16, enough=3)
    assert r.solutions == 3


def test_malformed_ik_arguments_are_refused():
    model = load_robot(PANDA, ee_link="panda_tcp", joints=JOINTS)
    with pytest.raises(ValueError, match="7 reference values"):
        solve_ik(model, np.eye(4), reference=START[:6])
    with pytest.raises(ValueError, match=r"4x4 target.*\(3, 4\)"):
        solve_ik(model, np.eye(4)[:3], reference=START)
