"""The MuJoCo replay of real plans: bundled plans pass, a plan through the table fails."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest
from _sim_plans import PROBLEMS, dive_into_table, make_plan, make_task_only_plan
from _two_arms import (
    RIGHT_DELAY,
    crash_plan,
    free_moves_plan,
    pick_and_place_plan,
    two_arm_scene,
)

from ltlmanip.errors import PlanFileError
from ltlmanip.geometry import Pose
from ltlmanip.plan import load_plan
from ltlmanip.robot import link_pose, load_robot
from ltlmanip.scene import Box, Cylinder, Grasp, Obstacle, load_scene
from ltlmanip.sim import PhysicsStatus, replay_plan


@pytest.fixture(scope="module")
def plans(tmp_path_factory):
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("LTLMANIP_CACHE_DIR", str(tmp_path_factory.mktemp("cache")))
        out = tmp_path_factory.mktemp("plans")
        yield {name: make_plan(out, name) for name in PROBLEMS}


def final_placements(scene, plan) -> dict:
    where = {o.name: o.initial for o in scene.objects}
    where.update({a.obj: a.location for a in plan.actions if a.kind == "place"})
    return where


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(PROBLEMS))
def test_bundled_plan_passes(plans, name):
    scene, plan = load_scene(PROBLEMS[name][0]), load_plan(plans[name])
    report = replay_plan(scene, plan)
    assert report.status is PhysicsStatus.PASSED, report.findings
    assert report.ok and report.findings == () and report.contacts == ()
    assert [a.kind for a in report.actions] == [a.kind for a in plan.actions]
    assert 0 < report.max_tracking_error <= 0.02
    assert report.sim_time >= sum(a.trajectory.duration for a in plan.actions)
    where = final_placements(scene, plan)
    assert {o.name: o.location for o in report.objects} == where
    for o in report.objects:  # measured, not assumed: the planned pose is the location's
        assert o.planned == scene.location(where[o.name]).pose.xyz
        assert o.error <= 0.01 and o.tilt < 0.05


@pytest.mark.slow
def test_plan_through_the_table_fails_with_the_contact_named(plans, tmp_path):
    tampered = tmp_path / "dive.json"
    assert dive_into_table(plans["serving"], tampered) < -0.04
    report = replay_plan(load_scene(PROBLEMS["serving"][0]), load_plan(tampered))
    assert report.status is PhysicsStatus.FAILED
    table = [c for c in report.contacts if c.second == "obstacle table"]
    assert table and table[0].action == 1 and table[0].first.startswith("link panda_")
    assert table[0].depth > 0 and table[0].end >= table[0].start
    assert report.actions[0].contacts >= 1
    assert report.actions[0].max_error > 0.02  # the table stops the arm
    assert any("touches obstacle table" in f for f in report.findings)
    assert any("action 1 (move): TCP tracking error" in f for f in report.findings)
    assert any(o.error > 0.01 for o in report.objects)  # the arm knocked objects over


@pytest.mark.slow
def test_an_object_held_at_the_end_ends_in_the_gripper(plans):
    scene, plan = load_scene(PROBLEMS["serving"][0]), load_plan(plans["serving"])
    first = plan.actions[:3]
    assert [a.kind for a in first] == ["move", "grasp", "hold"]
    report = replay_plan(scene, dataclasses.replace(plan, actions=first))
    assert report.ok, report.findings
    can = next(o for o in report.objects if o.name == first[1].obj)
    assert can.location is None and can.error <= 0.01
    assert can.simulated[2] > scene.location(first[1].location).pose.xyz[2] + 0.05  # lifted


@pytest.mark.slow
def test_the_grasp_the_action_names_is_used_not_the_first(plans):
    scene, plan = load_scene(PROBLEMS["serving"][0]), load_plan(plans["serving"])
    first = plan.actions[:3]  # move to the can, grasp it, carry it away
    can = scene.object(first[1].obj)
    decoy = Grasp("decoy", Pose((0.0, 0.0, 0.08)) @ can.grasp)  # 8 cm off the planned one
    two = dataclasses.replace(can, grasps=(decoy, Grasp("planned", can.grasp)))
    objects = tuple(two if o is can else o for o in scene.objects)
    named = tuple(
        dataclasses.replace(a, grasp="planned") if a.obj == can.name else a for a in first
    )
    report = replay_plan(
        dataclasses.replace(scene, objects=objects), dataclasses.replace(plan, actions=named)
    )
    assert report.ok, report.findings  # the first grasp would miss the can by 8 cm
    assert not report.actions[1].missed
    end = next(o for o in report.objects if o.name == can.name)
    assert end.location is None and end.error <= 0.01  # planned in the gripper by "planned"


def test_a_task_only_plan_is_refused(tmp_path):
    path = make_task_only_plan(tmp_path, "serving")
    with pytest.raises(PlanFileError, match="task-only plan has no trajectories"):
        replay_plan(load_scene(PROBLEMS["serving"][0]), load_plan(path))


@pytest.mark.slow
def test_wrong_joint_names_are_a_finding(plans, tmp_path):
    doc = json.loads(plans["bar"].read_text())
    doc["actions"] = doc["actions"][:1]
    doc["actions"][0]["trajectory"]["joint_names"][0] = "elbow"
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(doc))
    report = replay_plan(load_scene(PROBLEMS["bar"][0]), load_plan(path))
    assert not report.ok and "are not the scene's planning joints" in report.findings[0]
    assert report.actions == ()  # nothing simulated past the bad action


@pytest.mark.slow
def test_an_unknown_object_is_a_finding_not_a_crash(plans):
    scene, plan = load_scene(PROBLEMS["serving"][0]), load_plan(plans["serving"])
    grasp = dataclasses.replace(plan.actions[1], obj="cup")
    report = replay_plan(scene, dataclasses.replace(plan, actions=(plan.actions[0], grasp)))
    assert not report.ok and len(report.actions) == 1
    assert report.findings[0].startswith("action 2 (grasp): unknown object 'cup'; objects: can")


@pytest.mark.slow
def test_a_grasp_where_the_object_is_not_misses(plans):
    scene, plan = load_scene(PROBLEMS["serving"][0]), load_plan(plans["serving"])
    first = plan.actions[:3]  # move to the can at T4, grasp it, carry it away
    can = scene.object(first[1].obj)
    elsewhere = dataclasses.replace(can, initial="T1")  # ... but the can stands at T1
    objects = tuple(elsewhere if o is can else o for o in scene.objects)
    report = replay_plan(
        dataclasses.replace(scene, objects=objects), dataclasses.replace(plan, actions=first)
    )
    assert not report.ok and report.actions[1].missed
    assert "action 2 (grasp): can is" in report.findings[0] and "not grasped" in report.findings[0]
    end = next(o for o in report.objects if o.name == can.name)
    assert end.location == "T1" and end.error < 1e-3  # nothing welded: it stayed put


@pytest.mark.slow
def test_a_held_object_hitting_an_obstacle_is_reported(plans):
    scene, plan = load_scene(PROBLEMS["serving"][0]), load_plan(plans["serving"])
    first = plan.actions[:3]  # move, grasp the can, carry it (the hold)
    hold = first[2].trajectory
    robot = scene.robot
    fk = load_robot(robot.urdf, ee_link=robot.ee_link, joints=robot.joints)
    mid = hold.positions[len(hold.positions) // 2]
    can = link_pose(fk, mid) @ np.linalg.inv(scene.object(first[1].obj).grasp.matrix())
    bottom = can[2, 3] - 0.06  # the can is 0.12 m tall
    # a thin post under the carried can, 1 cm into it, far below the fingers
    post = Obstacle(
        "post", Box((0.02, 0.02, bottom + 0.01)), Pose((*can[:2, 3], (bottom + 0.01) / 2))
    )
    assert bottom > 0.03
    report = replay_plan(
        dataclasses.replace(scene, obstacles=(*scene.obstacles, post)),
        dataclasses.replace(plan, actions=first),
    )
    assert not report.ok
    hits = [(c.action, c.first, c.second) for c in report.contacts]
    assert (3, "held can", "obstacle post") in hits
    assert not any(
        c.first.startswith("link") and c.second == "obstacle post" for c in report.contacts
    )


@pytest.mark.slow
def test_an_object_the_open_hand_does_not_clear_is_dragged_after_its_place(plans):
    scene, plan = load_scene(PROBLEMS["serving"][0]), load_plan(plans["serving"])
    first = plan.actions[:4]  # move, grasp the can at T4, carry it, place it at T3
    assert [a.kind for a in first] == ["move", "grasp", "hold", "place"]
    can = scene.object(first[1].obj)
    # 82 mm: 1 mm into each finger of the hand opened to 80 mm. (At exactly 80 mm the drag
    # depends on the plan's last digits: 20 mm with one TOPP-RA, none with another equal to
    # it within 1e-5 rad/s², as measured in session 7.)
    wide = dataclasses.replace(can, geometry=Cylinder(0.041, can.geometry.length))
    objects = tuple(wide if o is can else o for o in scene.objects)
    report = replay_plan(
        dataclasses.replace(scene, objects=objects), dataclasses.replace(plan, actions=first)
    )
    # the fingers, 80 mm apart, carry the released can up as they retreat
    assert not report.ok
    assert report.findings[0].startswith("action 4 (place): the gripper moved can ")
    assert "after releasing it (> 10.0 mm)" in report.findings[0]


# -- two robots (tests/_two_arms.py: plan format 3, hand-timed, no planner) ------------------


@pytest.fixture(scope="module")
def arms():
    return two_arm_scene()


def test_two_arms_moving_at_once_pass_on_the_plan_clock(arms):
    plan = free_moves_plan(arms)
    report = replay_plan(arms, plan)
    assert report.ok, report.findings
    assert [(a.index, a.robot) for a in report.actions] == [
        (1, "left"),
        (2, "right"),
        (3, "left"),
        (4, "right"),
    ]
    starts = plan.step_starts()
    first, second = report.actions[:2], report.actions[2:]
    assert {a.start for a in first} == {0.0}  # both robots start the step together
    assert [a.start for a in second] == [second[0].start] * 2  # after the slower one ends
    assert second[0].start == pytest.approx(starts[1], abs=0.002)
    assert report.sim_time == pytest.approx(starts[-1] + report.settings.settle, abs=0.01)
    assert report.max_tracking_error < 0.005


def test_two_arms_grasp_carry_and_place_their_cups_at_once(arms):
    plan = pick_and_place_plan(arms)
    assert plan.actions[1].trajectory.times[1] == pytest.approx(RIGHT_DELAY)  # a late start
    report = replay_plan(arms, plan)
    assert report.ok, report.findings
    assert report.contacts == () and not any(a.missed for a in report.actions)
    kinds = [(a.robot, a.kind) for a in report.actions]
    assert kinds[2:4] == [("left", "grasp"), ("right", "grasp")]
    assert kinds[-2:] == [("left", "move"), ("right", "move")]  # home one after the other
    assert report.actions[-1].start > report.actions[-2].start
    ends = {o.name: o for o in report.objects}
    assert ends["cupL"].location == "L2" and ends["cupR"].location == "R2"
    for o in report.objects:  # each carried by its own robot to its new spot
        assert o.error <= 0.01 and o.tilt < 0.05
        assert o.simulated[:2] == pytest.approx(arms.location(o.location).pose.xyz[:2], abs=0.01)


def test_one_arm_holding_a_cup_at_the_end_ends_with_it_in_its_gripper(arms):
    plan = pick_and_place_plan(arms)
    first = plan.actions[:6]  # both move, grasp and carry; neither places
    report = replay_plan(arms, dataclasses.replace(plan, actions=first))
    assert report.ok, report.findings
    for o in report.objects:
        assert o.location is None and o.error <= 0.01
        assert o.simulated[2] > 0.06 + 0.05  # lifted


def test_arms_driven_into_each_other_report_the_arm_arm_contact(arms):
    report = replay_plan(arms, crash_plan(arms))
    assert report.status is PhysicsStatus.FAILED
    between = [c for c in report.contacts if c.between_robots]
    assert between and all(c.robots == ("left", "right") for c in between)
    assert all(c.first.startswith("link left/") for c in between)
    assert all(c.second.startswith("link right/") for c in between)
    assert any(c.first == "link left/panda_hand" for c in between)
    assert between[0].action == 1 and between[0].depth > 0
    assert any(
        "robots left and right collide: link left/" in f and "touches link right/" in f
        for f in report.findings
    )
    assert report.actions[0].contacts >= 1  # the contact began in left's action


def test_an_action_of_an_unknown_robot_is_a_finding(arms):
    plan = free_moves_plan(arms)
    bad = dataclasses.replace(plan.actions[2], robot="middle")
    report = replay_plan(arms, dataclasses.replace(plan, actions=(*plan.actions[:2], bad)))
    assert not report.ok and len(report.actions) == 2
    assert report.findings[0] == (
        "action 3 (move): unknown robot 'middle'; robots: left, right; replay stopped"
    )


def test_a_version_2_one_robot_plan_replays_as_before():
    from _motion_scene import START, serving_scene
    from _timed import as_version_2
    from _two_arms import timed

    from ltlmanip.plan import Plan, PlanAction, PlanStatus, Totals

    out = (0.6, -0.5, 0.0, -2.2, 0.0, 1.9, 0.785)  # up in free space, over the table
    plan = Plan(
        status=PlanStatus.COMPLETE,
        inputs={},
        options={},
        actions=(
            PlanAction("move", None, None, None, timed([START, out])),
            PlanAction("move", None, None, None, timed([out, START])),
        ),
        word=((), (), ()),
        dfa_run=(0, 0, 0),
        iterations=(),
        totals=Totals(1, 0, 0.0, 0.0, 1, 0.0),
    )
    scene = serving_scene()
    old, new = replay_plan(scene, as_version_2(plan)), replay_plan(scene, plan)
    assert old.ok and new.ok, (old.findings, new.findings)
    assert old.actions == new.actions and old.sim_time == new.sim_time
    assert [a.robot for a in old.actions] == ["robot", "robot"]
    assert old.actions[1].start == pytest.approx(plan.actions[0].trajectory.duration, abs=0.002)
