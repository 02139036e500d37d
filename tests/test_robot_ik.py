"""IK reaches its target within 1 mm / 0.01 rad, for a unit case and every bundled pair."""

import numpy as np
import pytest
from _motion_scene import JOINTS, PANDA, ROOT, START

from ltlmanip.motion import build_backend
from ltlmanip.robot import link_pose, load_robot, solve_ik
from ltlmanip.robot._ik import IkStatus, rotation_error
from ltlmanip.scene import load_scene
from ltlmanip.scene._generate_hard import hard_scenes

BUNDLED = sorted(p for p in (ROOT / "scenes").glob("*.toml") if p.name not in hard_scenes())
"""The thesis' scenes; the hard suite has unreachable pairs by design (docs/hard-scenes.md)."""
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
