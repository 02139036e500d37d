"""The validator's word checks: the spec evaluated on the replayed word with no automaton,
and a lazy DFA's run (numbered as met) not compared with the planner's."""

from __future__ import annotations

import dataclasses
from pathlib import Path

from ltlmanip.api import PlanOptions, load_problem, plan_problem
from ltlmanip.automaton import LazyDfa
from ltlmanip.plan import validate_plan

ROOT = Path(__file__).resolve().parent.parent


def _task_plan():
    problem = load_problem(ROOT / "scenes/serving.toml", ROOT / "specs/serving_phi4.ltl")
    return problem, plan_problem(problem, PlanOptions(task_only=True))


def test_a_task_plan_validates_against_a_fresh_lazy_dfa_and_the_formula():
    problem, plan = _task_plan()
    lazy = LazyDfa(problem.formula)
    lazy.step(lazy.initial, ("snack@cus2",))  # numbered otherwise than the planner's DFA
    report = validate_plan(problem.scene, lazy, plan, None, formula=problem.formula)
    assert report.ok and report.accepted, report.findings


def test_a_word_that_stops_short_of_the_spec_fails_with_and_without_the_automaton():
    problem, plan = _task_plan()
    last = max(i for i, a in enumerate(plan.actions) if a.kind == "place")
    short = dataclasses.replace(
        plan,
        actions=plan.actions[:last],
        word=plan.word[: last + 1],
        dfa_run=plan.dfa_run[: last + 1],
    )
    for dfa in (problem.dfa, LazyDfa(problem.formula)):
        report = validate_plan(problem.scene, dfa, short, None, formula=problem.formula)
        assert not report.ok and not report.accepted
        assert any("not accepting" in f for f in report.findings), report.findings
