"""The synergy loop end to end, with the real OMPL, FCL and URDF (thesis §5 behaviours).

Every plan made here is checked by the independent validator.
"""

from __future__ import annotations

import dataclasses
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
from ltlmanip.plan import PlanStatus, load_plan, write_plan
from ltlmanip.plan._validate import validate_plan
from ltlmanip.synergy._loop import LoopConfig

ROOT = Path(__file__).resolve().parent.parent
pytestmark = pytest.mark.slow


def plan_and_validate(scene, spec, **options):
    problem = load_problem(scene, spec)
    plan = plan_problem(problem, PlanOptions(**options))
    assert plan.status is PlanStatus.COMPLETE, plan.diagnostics
    with build_backend(problem.scene) as checker:
        report = validate_plan(problem.scene, problem.dfa, plan, checker, formula=problem.formula)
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
        assert validate_plan(problem.scene, problem.dfa, plan, checker, formula=problem.formula).ok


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
    plan = plan_and_validate(scene, tmp_path / "goal.ltl", loop=LoopConfig(learn="transition"))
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


def test_shelf_upper_level_is_reached_with_the_side_grasp(tmp_path):
    plan = plan_and_validate(ROOT / "scenes/shelf.toml", ROOT / "specs/shelf.ltl")
    grasp_of = {(a.kind, a.obj): a.grasp for a in plan.actions if a.obj}
    assert grasp_of[("grasp", "can")] == grasp_of[("hold", "can")] == "side"
    assert grasp_of[("place", "can")] == "side"
    assert grasp_of[("place", "cup")] == "top"  # the first grasp where it fits
    assert ("can", "U1") in places(plan)
    write_plan(plan, tmp_path / "plan.json")
    assert load_plan(tmp_path / "plan.json").actions == plan.actions  # the grasp round-trips
    # the validator checks the recorded grasp: the top grasp never reaches the side pose
    problem = load_problem(ROOT / "scenes/shelf.toml", ROOT / "specs/shelf.ltl")
    k = next(i for i, a in enumerate(plan.actions) if (a.kind, a.obj) == ("place", "can"))
    with build_backend(problem.scene) as checker:
        for name, finding in (("top", "places by grasp 'top'"), ("claw", "unknown grasp 'claw'")):
            bad = dataclasses.replace(plan.actions[k], grasp=name)
            actions = (*plan.actions[:k], bad, *plan.actions[k + 1 :])
            report = validate_plan(
                problem.scene, problem.dfa, dataclasses.replace(plan, actions=actions), checker
            )
            assert not report.ok and any(finding in f for f in report.findings), report.findings


def test_a_pair_ban_keeps_every_later_guide_off_the_pair():
    # T1, the only cus1 spot, is under a roof: the first guide serves the snack there
    plan = plan_and_validate(ROOT / "scenes/roof.toml", ROOT / "specs/roof.ltl")
    first, *later = plan.iterations
    assert first.banned_pairs == 1 and first.infeasible == 1
    assert any(
        c["status"] == "banned" and c["segment"] == "snack at T1" for c in first.weight_changes
    )
    assert later and all(it.infeasible == 0 and it.banned_pairs == 0 for it in later)
    assert ("snack", "T1") not in {(a.obj, a.location) for a in plan.actions}
    assert any(d.startswith("(snack, T1) banned: snack at T1: pre-image") for d in plan.diagnostics)


def test_no_plan_scene_exits_3_naming_the_banned_pairs(tmp_path):
    out = tmp_path / "plan.json"
    cmd = [sys.executable, "-m", "ltlmanip", "plan", "scenes/no_plan.toml", "specs/no_plan.ltl"]
    proc = subprocess.run(
        [*cmd, "-o", str(out), "-q"], cwd=ROOT, capture_output=True, text=True, timeout=300
    )
    assert proc.returncode == 3, proc.stderr
    assert "Traceback" not in proc.stderr and not out.exists()
    # both cus1 spots, for the two objects the spec sends there; at most objects x spots
    for pair in ("(snack, T1)", "(snack, T7)", "(tipjar, T1)", "(tipjar, T7)"):
        assert pair in proc.stderr, proc.stderr
    iterations = int(proc.stderr.split("no plan exists after ")[1].split()[0])
    assert iterations <= 3 * 2


def test_a_carry_whose_ends_share_no_grasp_is_made_dearer_not_forbidden(tmp_path):
    # on the shelf scene the tray T1 takes only the top grasp, the upper level only the side
    (tmp_path / "up.ltl").write_text("F(can@tray & F can@upper)\n")
    problem = load_problem(ROOT / "scenes/shelf.toml", tmp_path / "up.ltl")
    plan = plan_problem(problem, PlanOptions(time_limit=4.0))
    assert plan.status is PlanStatus.PARTIAL  # not "no plan": a regrasp elsewhere would do
    first = plan.iterations[0]
    (change,) = first.weight_changes
    assert change["segment"] == "carry can T1 -> U1" and change["status"] == "no_common_grasp"
    assert change["weight"] == LoopConfig().mismatch_penalty and first.banned_pairs == 0
    assert any("no grasp of can has controllers at both ends" in d for d in plan.diagnostics)
