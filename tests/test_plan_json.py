"""plan.json versions: version 2 round-trips timed points; version 1 is read; others refused."""

from __future__ import annotations

import json

import pytest
from _timed import timed_plan

from ltlmanip.errors import PlanFileError
from ltlmanip.plan import PLAN_VERSION, load_plan, plan_from_dict, plan_to_dict, write_plan


def _v1(doc: dict) -> dict:
    old = json.loads(json.dumps(doc))
    old["version"] = 1
    for action in old["actions"]:
        points = action["trajectory"].pop("points")
        action["trajectory"]["positions"] = [p["positions"] for p in points]
        action["trajectory"]["times"] = [p["time"] for p in points]
    return old


def test_version_2_points_round_trip_exactly(tmp_path):
    plan = timed_plan()
    write_plan(plan, tmp_path / "p.json")
    doc = json.loads((tmp_path / "p.json").read_text())
    assert doc["version"] == PLAN_VERSION == 3
    point = doc["actions"][0]["trajectory"]["points"][1]
    assert set(point) == {"time", "positions", "velocities", "accelerations"}
    back = load_plan(tmp_path / "p.json")
    assert back.actions == plan.actions and back.actions[0].trajectory.timed


def test_a_version_1_plan_is_read_with_its_waypoints_and_no_rates():
    doc = _v1(plan_to_dict(timed_plan()))
    plan = plan_from_dict(doc, source="old.json")
    traj = plan.actions[0].trajectory
    assert not traj.timed and traj.velocities == () and len(traj.positions) == len(traj.times)


def test_unknown_versions_are_refused_naming_the_version():
    doc = plan_to_dict(timed_plan())
    doc["version"] = 7
    with pytest.raises(
        PlanFileError, match=r"old.json: plan format version 7 is not supported.*1, 2"
    ):
        plan_from_dict(doc, source="old.json")


def test_a_point_with_the_wrong_number_of_joints_is_a_clear_error():
    doc = plan_to_dict(timed_plan())
    doc["actions"][0]["trajectory"]["points"][0]["velocities"].pop()
    with pytest.raises(PlanFileError, match=r"malformed plan.*6 values for 7 joints"):
        plan_from_dict(doc, source="bad.json")


def test_a_plan_with_non_finite_numbers_is_read_as_json_writes_it(tmp_path):
    """orjson refuses NaN and Infinity, which json writes: the standard parser reads them."""
    doc = plan_to_dict(timed_plan())
    doc["diagnostics"] = [{"weight": float("inf"), "ratio": float("nan")}]
    path = tmp_path / "p.json"
    path.write_text(json.dumps(doc, indent=1))
    assert "Infinity" in path.read_text()
    assert load_plan(path).actions == plan_from_dict(doc, source="p.json").actions


def test_malformed_and_binary_plan_files_are_clear_errors(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{\n "format": "ltlmanip-plan",\n "version": 3,,\n}\n')
    with pytest.raises(PlanFileError, match=r"bad.json:3:15: invalid JSON"):
        load_plan(bad)
    binary = tmp_path / "binary.json"
    binary.write_bytes(b'{"format": "\xff\xfe"}')
    where = r"byte 0xff on line 1 \(offset 12\) is not UTF-8 text"
    with pytest.raises(PlanFileError, match=rf"binary.json: {where}"):
        load_plan(binary)
