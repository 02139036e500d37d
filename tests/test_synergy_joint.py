"""The joint loop end to end on the bundled two-arm scenes: real pre-images, OMPL queries
against the other arm, timing, coordination; every plan validated on its own (every robot
against the world and the other arm at every dense instant) and replayed in MuJoCo."""

from __future__ import annotations

from pathlib import Path

import pytest

from ltlmanip.api import PlanOptions, load_problem, open_backends, plan_problem
from ltlmanip.plan import PlanStatus, validate_plan

ROOT = Path(__file__).resolve().parent.parent
SERVING = (ROOT / "scenes" / "serving_two_arms.toml", ROOT / "specs" / "serving_two_arms.ltl")
SORTING = (ROOT / "scenes" / "sorting_two_arms.toml", ROOT / "specs" / "sorting_two_arms.ltl")


def _plan(files, options: PlanOptions | None = None):
    options = options or PlanOptions()
    problem = load_problem(*files)
    backends = open_backends(problem, options)
    try:
        plan = plan_problem(problem, options, backend=backends)
        report = validate_plan(problem.scene, problem.dfa, plan, backends, formula=problem.formula)
    finally:
        for b in backends.values():
            b.close()
    return problem, plan, report


def _length(plan) -> float:
    return plan.step_starts()[-1]


@pytest.mark.slow
def test_two_arms_serve_at_once_validate_and_replay():
    from ltlmanip.sim import replay_plan

    problem, plan, report = _plan(SERVING)
    assert plan.status is PlanStatus.COMPLETE and report.ok, report.findings
    assert plan.robots == ("left", "right")
    steps = plan.steps()
    assert all(len({a.robot for a in step}) == len(step) for step in steps)  # one each
    assert sum(len(step) == 2 for step in steps) >= 3  # the arms do work side by side
    # T1 and T2 (customer 1) only the left arm reaches: nothing of the right's is there
    assert not [a for a in plan.actions if a.robot == "right" and a.location in ("T1", "T2")]
    physics = replay_plan(problem.scene, plan)
    assert physics.ok, physics.findings


@pytest.mark.slow
def test_a_forced_handover_plans_validates_and_replays():
    from ltlmanip.sim import replay_plan

    problem, plan, report = _plan(SORTING)
    assert plan.status is PlanStatus.COMPLETE and report.ok, report.findings
    # o1 starts where only the right arm reaches and ends where only the left one does
    placed = [(a.robot, a.location) for a in plan.actions if a.kind == "place" and a.obj == "o1"]
    assert [r for r, _ in placed] == ["right", "left"] and placed[0][1].startswith("M")
    physics = replay_plan(problem.scene, plan)
    assert physics.ok, physics.findings


@pytest.mark.slow
def test_two_arms_are_never_slower_than_one_on_a_task_done_in_sequence(tmp_path):
    """Customer 1 alone, which only the left arm reaches: the joint plan may let the right
    arm help (fetching) but never takes longer than the left arm alone."""
    spec = tmp_path / "cus1.ltl"
    spec.write_text("F(snack@cus1 & F tipjar@cus1)\n")
    files = (SERVING[0], spec)
    _, two, report_two = _plan(files)
    _, one, report_one = _plan(files, PlanOptions(robots=("left",)))
    assert report_two.ok and report_one.ok, (report_two.findings, report_one.findings)
    assert one.robots == ("left",)
    assert _length(two) <= _length(one) * 1.05  # timing noise of the two OMPL runs
