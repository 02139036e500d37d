"""JointTrajectory JSON and CSV exports round-trip the plan's points, per action and whole."""

from __future__ import annotations

import csv
import io

import numpy as np
import pytest
from _timed import timed_plan

from ltlmanip.errors import PlanFileError
from ltlmanip.plan import Plan, PlanAction, joint_trajectories, trajectory_csv
from ltlmanip.plan._model import Trajectory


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
