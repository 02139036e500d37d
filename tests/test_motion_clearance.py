"""The clearance margin: scene setting, backend default and override, FCL distances."""

import dataclasses
import shutil
from pathlib import Path

import pytest
from _motion_scene import START, serving_scene
from click.testing import CliRunner

from ltlmanip.cli.main import cli
from ltlmanip.collision import Allowance, CollisionWorld, checked_pairs
from ltlmanip.errors import RobotError, SceneError
from ltlmanip.geometry import Pose
from ltlmanip.motion import build_backend
from ltlmanip.robot import link_pose, load_robot_spec
from ltlmanip.scene import Box, Obstacle, PlannerSettings, load_scene
from ltlmanip.world import MotionQuery, MotionStatus, WorldState

ROOT = Path(__file__).resolve().parents[1]
EMPTY = WorldState((), None)


def scene_with_block(z: float):
    """The test scene with a 20 cm wide block whose top is ``z`` below the gripper's TCP."""
    base = serving_scene(n_objects=0)
    model = load_robot_spec(base.robot)
    tcp = link_pose(model, START)[:3, 3]
    block = Obstacle("block", Box((0.2, 0.2, 0.04)), Pose(tuple(tcp - [0, 0, z + 0.02])))
    return dataclasses.replace(base, obstacles=(*base.obstacles, block)), model


def gap_scene(gap: float):
    """The block ``gap`` metres (FCL distance) below the robot at the start."""
    lo, hi = -0.1, 0.2  # z of contact by bisection: below lo collides, above hi is free
    for _ in range(40):
        mid = (lo + hi) / 2
        scene, model = scene_with_block(mid)
        w = CollisionWorld(scene, model, checked_pairs(model))
        lo, hi = (lo, mid) if w.checker(EMPTY).valid(START) else (mid, hi)
    return scene_with_block(hi + gap)


@pytest.mark.parametrize("fast", [False, True])
def test_margin_rejects_states_closer_than_the_clearance(fast):
    scene, model = gap_scene(0.003)
    world = CollisionWorld(scene, model, checked_pairs(model))
    get = world.fast_checker if fast else world.checker
    assert get(EMPTY, margin=0.0).first_invalid([START]) is None
    assert get(EMPTY, margin=0.002).first_invalid([START]) is None
    assert get(EMPTY, margin=0.005).first_invalid([START]) == 0
    why = get(EMPTY, margin=0.005).explain(START)
    assert "under the clearance of 5 mm" in why and "block" in why


def test_backend_keeps_the_scene_clearance_unless_told_otherwise():
    scene, _ = gap_scene(0.010)
    with build_backend(scene) as b:
        assert b.clearance == PlannerSettings().clearance == 0.005
        assert b.first_invalid([START], EMPTY) is None
        assert b.first_invalid([START], EMPTY, clearance=0.02) == 0
        assert b.first_invalid([START], EMPTY, clearance=0.02, reference=True) == 0
        assert "under the clearance of 20 mm" in b.check_path((START,), EMPTY, clearance=0.02)
    wide = dataclasses.replace(scene, planner=PlannerSettings(clearance=0.02))
    with pytest.raises(RobotError, match=r"robot.start is .*under the clearance of 20 mm"):
        build_backend(wide)
    with build_backend(wide, clearance=0.0) as b:
        assert b.clearance == 0.0


def test_dense_recheck_keeps_the_clearance_on_planned_paths():
    scene = serving_scene(n_objects=0)
    with build_backend(scene, planner="RRTConnect", clearance=0.01) as b:
        goal = (0.9, -0.3, 0.2, -2.0, 0.1, 1.9, 0.6)
        r = b.plan(MotionQuery(START, goal, EMPTY), 5.0)
        assert r.status is MotionStatus.SOLVED, r.message
        assert b.check_path(r.path, EMPTY, clearance=0.01, reference=True) is None
        checked, narrow = b.check_stats()
        assert checked > len(r.path) and 0 <= narrow < checked


def scene_text(tmp_path, planner_lines: str) -> Path:
    src = (ROOT / "scenes" / "shelf.toml").read_text()
    head, _, tail = src.partition("[planner]\n")
    path = tmp_path / "scene.toml"
    shutil.copytree(ROOT / "scenes" / "robots", tmp_path / "robots", dirs_exist_ok=True)
    path.write_text(head + "[planner]\n" + planner_lines + tail)
    return path


def test_scene_clearance_setting(tmp_path):
    assert load_scene(ROOT / "scenes" / "shelf.toml").planner.clearance == 0.005
    assert load_scene(scene_text(tmp_path, "clearance = 0.01\n")).planner.clearance == 0.01
    assert load_scene(scene_text(tmp_path, "clearance = 0\n")).planner.clearance == 0.0
    for bad, why in (("-0.001", r"must be in \[0, 0.1\] metres"), ('"a"', "finite number")):
        with pytest.raises(SceneError, match=rf"planner.clearance.*{why}"):
            load_scene(scene_text(tmp_path, f"clearance = {bad}\n"))


def test_plan_rejects_a_negative_clearance(tmp_path):
    r = CliRunner().invoke(
        cli,
        [
            "plan",
            str(ROOT / "scenes" / "shelf.toml"),
            str(ROOT / "specs" / "shelf.ltl"),
            "--clearance",
            "-1",
            "-o",
            str(tmp_path / "p.json"),
        ],
    )
    assert r.exit_code == 2 and "--clearance" in r.output


def test_grasp_and_place_approaches_are_checked_for_contact_only():
    scene, model = gap_scene(0.003)
    world = CollisionWorld(scene, model, checked_pairs(model), clearance=0.005)
    touch = Allowance(gripper_touches="cup")
    assert world.checker(EMPTY).margin == world.fast_checker(EMPTY).margin == 0.005
    assert world.checker(EMPTY, touch).margin == world.fast_checker(EMPTY, touch).margin == 0.0
    assert world.checker(EMPTY).first_invalid([START]) == 0
    assert world.fast_checker(EMPTY, touch).first_invalid([START]) is None
    assert world.checker(EMPTY, touch, margin=0.005).first_invalid([START]) == 0
