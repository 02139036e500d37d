"""The synergy loop end to end, with the real OMPL, FCL and URDF (thesis §5 behaviours).

Every plan made here is checked by the independent validator.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from _caged_scene import write_caged_scene
from _timed import assert_within_limits

from ltlmanip.api import PlanOptions, load_problem, plan_problem
from ltlmanip.motion import build_backend
from ltlmanip.plan import PlanStatus, load_plan
from ltlmanip.plan._validate import validate_plan

ROOT = Path(__file__).resolve().parent.parent
pytestmark = pytest.mark.slow


def plan_and_validate(scene, spec, **options):
    problem = load_problem(scene, spec)
    plan = plan_problem(problem, PlanOptions(**options))
    assert plan.status is PlanStatus.COMPLETE, plan.diagnostics
    with build_backend(problem.scene) as checker:
        report = validate_plan(problem.scene, problem.dfa, plan, checker)
        robot = problem.scene.robot
        velocity = np.asarray(checker.velocity_limits) * robot.velocity_scale
        acceleration = np.asarray(checker.acceleration_limits) * robot.acceleration_scale
    assert report.ok, report.findings
    assert report.accepted
    for action in plan.actions:  # every trajectory timed within the scene's limits
        assert_within_limits(action.trajectory, velocity, acceleration)
    return plan


def places(plan):
    return [(a.obj, a.location) for a in plan.actions if a.kind == "place"]


def test_phi4_trashes_the_can_first_then_serves_both_customers():
    plan = plan_and_validate(ROOT / "scenes/serving.toml", ROOT / "specs/serving_phi4.ltl")
    done = places(plan)
    assert done[0] == ("can", "T3")  # T3 is the trash
    served = [loc for obj, loc in done if obj == "snack"]
    tipped = [loc for obj, loc in done if obj == "tipjar"]
    assert {"T1", "T2"} <= set(served) and {"T1", "T2"} <= set(tipped)
    for customer in ("T1", "T2"):  # the tip jar comes after the snack, per customer
        first_snack = next(i for i, p in enumerate(done) if p == ("snack", customer))
        assert ("tipjar", customer) in done[first_snack:]
    assert plan.totals.dfa_size == 10
    assert plan.word[0] == () and plan.dfa_run[-1] != plan.dfa_run[0]


def test_phi1_with_customer_locations_occupied_moves_a_blocker_first():
    scene = ROOT / "scenes/bar_k3_occupied.toml"
    problem = load_problem(scene, ROOT / "specs/bar_phi1.ltl")
    cus1 = {loc.name for loc in problem.scene.locations if "cus1" in loc.labels}
    occupied = {o.initial for o in problem.scene.objects}
    assert cus1 <= occupied, "the scene must start with every cus1 location taken"
    plan = plan_and_validate(scene, ROOT / "specs/bar_phi1.ltl")
    grasps = [(a.obj, a.location) for a in plan.actions if a.kind == "grasp"]
    assert grasps[0][0] != "drink1" and grasps[0][1] in cus1  # a blocker is moved away
    assert places(plan)[-1][0] == "drink1" and places(plan)[-1][1] in cus1


def test_feedback_learns_to_avoid_the_walled_off_location(tmp_path):
    # In a fresh process, so OMPL's generator starts from the seed (it is seeded once
    # per process) rather than from wherever earlier tests left it.
    scene = write_caged_scene(tmp_path)
    out = tmp_path / "plan.json"
    cmd = [
        sys.executable,
        "-m",
        "ltlmanip",
        "plan",
        str(scene),
        str(tmp_path / "goal.ltl"),
        "-o",
        str(out),
        "--seed",
        "0",
        "-q",
    ]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr  # includes the plan's own validation
    plan = load_plan(out)
    first, last = plan.iterations[0], plan.iterations[-1]
    # the first guide goes to A (tie-break), its hold segment times out and gets heavier
    assert first.timed_out >= 1
    timed = [c for c in first.weight_changes if c["status"] == "timeout"]
    assert timed and timed[0]["segment"].endswith("-> A") and timed[0]["weight"] > 0
    assert last.guide_cost > first.guide_cost
    assert places(plan) == [("can", "B")]
    problem = load_problem(scene, tmp_path / "goal.ltl")
    with build_backend(problem.scene) as checker:
        assert validate_plan(problem.scene, problem.dfa, plan, checker).ok


def test_first_guide_prefers_the_walled_off_location(tmp_path):
    """Guards the test above: without feedback, the guide would go to A."""
    scene = write_caged_scene(tmp_path)
    plan = plan_problem(load_problem(scene, tmp_path / "goal.ltl"), PlanOptions(task_only=True))
    assert [a.location for a in plan.actions if a.kind == "place"] == ["A"]


def _plan_subprocess(tmp_path: Path, name: str, seed: int) -> dict:
    out = tmp_path / f"{name}.json"
    cmd = [
        sys.executable,
        "-m",
        "ltlmanip",
        "plan",
        str(ROOT / "scenes/serving.toml"),
        str(tmp_path / "s.ltl"),
        "-o",
        str(out),
        "--seed",
        str(seed),
        "-q",
        "--no-validate",
    ]
    subprocess.run(cmd, check=True, timeout=300)
    return json.loads(out.read_text())


def test_same_seed_gives_the_same_plan(tmp_path):
    (tmp_path / "s.ltl").write_text("F (can@trash & F snack@cus1)\n")
    a, b = _plan_subprocess(tmp_path, "a", 7), _plan_subprocess(tmp_path, "b", 7)
    assert a["actions"] == b["actions"]
    assert a["word"] == b["word"] and a["options"]["seed"] == 7


def test_an_unreachable_place_gets_infinite_weight_and_a_diagnostic(tmp_path):
    scene = write_caged_scene(tmp_path, unreachable=True)
    plan = plan_and_validate(scene, tmp_path / "goal.ltl")
    first = plan.iterations[0]
    assert first.infeasible == 1
    assert any(c["status"] == "infeasible" and c["weight"] == "inf" for c in first.weight_changes)
    assert any("can at A" in d and "IK" in d for d in plan.diagnostics)
    assert places(plan) == [("can", "B")]


def test_a_spec_that_needs_the_unreachable_place_has_no_plan(tmp_path):
    from ltlmanip.errors import UnsatisfiableError

    scene = write_caged_scene(tmp_path, unreachable=True)
    (tmp_path / "pocket.ltl").write_text("F can@pocket\n")
    with pytest.raises(UnsatisfiableError, match="can at A"):
        plan_problem(load_problem(scene, tmp_path / "pocket.ltl"), PlanOptions())
