"""JointTrajectory JSON and CSV exports round-trip the plan's points, per action and whole."""

from __future__ import annotations

import csv
import io

import numpy as np
import pytest
from _timed import timed_plan

from ltlmanip.errors import PlanFileError
from ltlmanip.plan import Plan, PlanAction, joint_trajectories, trajectory_csv
from ltlmanip.plan._clock import state_at
from ltlmanip.plan._model import Trajectory
from ltlmanip.trajectory import Points


def _points(plan: Plan):
    return [a.trajectory for a in plan.actions]


def test_per_action_json_has_ros_layout_and_the_plan_points():
    plan = timed_plan()
    docs = joint_trajectories(plan)
    assert len(docs) == len(plan.actions)
    for doc, traj in zip(docs, _points(plan), strict=True):
        assert doc["joint_names"] == list(traj.joint_names)
        assert set(doc["points"][0]) == {
            "positions",
            "velocities",
            "accelerations",
            "time_from_start",
        }
        assert [p["time_from_start"] for p in doc["points"]] == list(traj.times)
        assert [tuple(p["positions"]) for p in doc["points"]] == list(traj.positions)
        assert [tuple(p["accelerations"]) for p in doc["points"]] == list(traj.accelerations)


def test_whole_json_concatenates_in_time_without_repeating_the_rest_points():
    plan = timed_plan()
    whole = joint_trajectories(plan, whole=True)
    first, second = _points(plan)
    t = [p["time_from_start"] for p in whole["points"]]
    assert len(t) == len(first.times) + len(second.times) - 1
    assert np.all(np.diff(t) > 0) and t[-1] == pytest.approx(first.duration + second.duration)
    assert tuple(whole["points"][len(first.times)]["positions"]) == second.positions[1]


@pytest.mark.parametrize("whole", [False, True])
def test_csv_round_trips_every_number(whole):
    plan = timed_plan()
    rows = list(csv.DictReader(io.StringIO(trajectory_csv(plan, whole=whole))))
    docs = joint_trajectories(plan, whole=whole)
    points = docs["points"] if whole else [p for d in docs for p in d["points"]]
    names = plan.actions[0].trajectory.joint_names
    assert len(rows) == len(points)
    for row, p in zip(rows, points, strict=True):
        assert float(row["time_from_start"]) == p["time_from_start"]
        for what, key in (("position", "positions"), ("velocity", "velocities")):
            assert [float(row[f"{what}_{j}"]) for j in names] == p[key]
        assert [float(row[f"acceleration_{j}"]) for j in names] == p["accelerations"]
    assert {r["action"] for r in rows} == {"1", "2"} and rows[0]["kind"] == "move"


def test_untimed_or_missing_trajectories_are_refused_clearly():
    plan = timed_plan()
    old = Trajectory(("j",), ((0.0,), (1.0,)), (0.0, 1.0))
    v1 = Plan(**{**vars(plan), "actions": (PlanAction("move", None, "T1", None, old),)})
    with pytest.raises(PlanFileError, match=r"p.json: action 1 \(move\).*version 1"):
        joint_trajectories(v1, source="p.json")
    none = Plan(**{**vars(plan), "actions": (PlanAction("move", None, "T1", None, None),)})
    with pytest.raises(PlanFileError, match="task-only"):
        trajectory_csv(none)


# -- several robots (tests/_two_arms.py, plan format 3) ---------------------------------------


@pytest.fixture(scope="module")
def two_arm_plan():
    from _two_arms import pick_and_place_plan, two_arm_scene

    return pick_and_place_plan(two_arm_scene())


def _track_points(doc) -> Points:
    pts = doc["points"]
    return Points.of(
        [p["time_from_start"] for p in pts],
        [p["positions"] for p in pts],
        [p["velocities"] for p in pts],
        [p["accelerations"] for p in pts],
    )


def test_each_robot_gets_one_trajectory_over_the_whole_plan(two_arm_plan):
    plan = two_arm_plan
    docs = joint_trajectories(plan, per="robot")
    assert list(docs) == ["left", "right"]
    starts = plan.step_starts()
    for robot, doc in docs.items():
        assert doc["joint_names"] == [f"panda_joint{i}" for i in range(1, 8)]
        p = _track_points(doc)
        assert p.t[0] == 0.0 and p.t[-1] == pytest.approx(starts[-1])
        assert np.all(np.diff(p.t) > 0)
        for k, step in enumerate(plan.steps()):  # each action where its step starts
            mine = [a for a in step if a.robot == robot]
            for a in mine:
                traj = a.trajectory
                at = state_at(p, starts[k] + np.asarray(traj.times))
                np.testing.assert_allclose(at.q, traj.positions, atol=1e-9)
                np.testing.assert_allclose(at.v, traj.velocities, atol=1e-9)
            if not mine:  # no action in this step: at rest where the last one ended
                t = np.linspace(starts[k], starts[k + 1], 7)
                at = state_at(p, t)
                assert np.ptp(at.q, axis=0).max() < 1e-12 and np.abs(at.v).max() < 1e-12


def test_the_late_robot_rests_at_its_start_until_it_moves(two_arm_plan):
    from _two_arms import RIGHT_DELAY

    right = _track_points(joint_trajectories(two_arm_plan, per="robot")["right"])
    early = state_at(right, np.linspace(0.0, RIGHT_DELAY, 5))
    assert np.ptp(early.q, axis=0).max() < 1e-12 and np.abs(early.v).max() < 1e-9


def test_the_combined_trajectory_runs_every_robots_joints_on_one_clock(two_arm_plan):
    plan = two_arm_plan
    whole = joint_trajectories(plan, whole=True)
    assert whole == joint_trajectories(plan, per="plan")
    names = whole["joint_names"]
    assert names[:2] == ["left/panda_joint1", "left/panda_joint2"]
    assert names[7:] == [f"right/panda_joint{i}" for i in range(1, 8)]
    both = _track_points(whole)
    assert np.all(np.diff(both.t) > 0)
    per_robot = joint_trajectories(plan, per="robot")
    t = np.linspace(0.0, both.t[-1], 997)  # between points, the same quintics as each robot's
    mixed = state_at(both, t)
    for col, robot in ((slice(0, 7), "left"), (slice(7, 14), "right")):
        own = _track_points(per_robot[robot])
        assert np.abs(both.t[:, None] - own.t).min(axis=0).max() < 1e-9  # its points kept
        mine = state_at(own, t)
        np.testing.assert_allclose(mixed.q[:, col], mine.q, atol=1e-9)
        np.testing.assert_allclose(mixed.v[:, col], mine.v, atol=1e-8)
        np.testing.assert_allclose(mixed.a[:, col], mine.a, atol=1e-6)


def test_two_robot_csv_names_the_robot_and_the_combined_one_the_step(two_arm_plan):
    plan = two_arm_plan
    rows = list(csv.DictReader(io.StringIO(trajectory_csv(plan))))
    assert list(rows[0])[:4] == ["action", "robot", "kind", "time_from_start"]
    assert next(r["robot"] for r in rows if r["action"] == "2") == "right"
    assert len(rows) == sum(len(a.trajectory.times) for a in plan.actions)
    robots = list(csv.DictReader(io.StringIO(trajectory_csv(plan, per="robot"))))
    docs = joint_trajectories(plan, per="robot")
    assert len(robots) == sum(len(d["points"]) for d in docs.values())
    whole = list(csv.DictReader(io.StringIO(trajectory_csv(plan, per="plan"))))
    doc = joint_trajectories(plan, per="plan")
    assert list(whole[0])[:3] == ["step", "time_from_start", "position_left/panda_joint1"]
    assert len(whole) == len(doc["points"])
    for row, p in zip(whole, doc["points"], strict=True):
        assert float(row["time_from_start"]) == p["time_from_start"]
        assert [float(row[f"position_{j}"]) for j in doc["joint_names"]] == p["positions"]
    assert whole[0]["step"] == "1" and whole[-1]["step"] == str(len(plan.steps()))


def test_one_robot_per_robot_is_its_whole_plan():
    plan = timed_plan()
    assert joint_trajectories(plan, per="robot") == {"robot": joint_trajectories(plan, whole=True)}


def test_a_version_2_plan_exports_as_before():
    from _timed import as_version_2

    plan = timed_plan()
    old = as_version_2(plan)
    assert old.robots == ("robot",) and {a.step for a in old.actions} == {None}
    for per in ("action", "plan"):
        assert joint_trajectories(old, per=per) == joint_trajectories(plan, per=per)
        assert trajectory_csv(old, per=per) == trajectory_csv(plan, per=per)
    assert trajectory_csv(old).startswith("action,kind,time_from_start,position_panda_joint1")
