"""PDDL export: structure of the domain and problem, names, DFA compilation."""

from __future__ import annotations

import pytest
from _tiny_scene import tiny_scene

from ltlmanip import ltl
from ltlmanip.automaton import build_dfa
from ltlmanip.errors import OutputExistsError, UnknownNameError
from ltlmanip.pddl import export_pddl, parse_plan_cost, write_pddl
from ltlmanip.pddl._automaton import dfa_table

SCENE = tiny_scene([["cus1"], ["cus2"], []], [("Snack", 2), ("can", 0)])


def _dfa(text: str):
    return build_dfa(ltl.parse(text))


@pytest.mark.parametrize("abstraction", ["manip", "naive"])
def test_actions_and_initial_state(abstraction):
    task = export_pddl(SCENE, _dfa("F Snack@cus1 & F Snack@cus2"), abstraction=abstraction)
    assert task.stutter_invariant
    for name in ("grasp-at-t1", "place-at-t3", "move", "read-s0-0", "accept-s"):
        assert f"(:action {name}" in task.domain
    assert ("(:action hold" in task.domain) is (abstraction == "manip")
    assert "snack = Snack (obj)" in task.domain  # legend of renamed constants
    assert "(at snack t3)" in task.problem and "(at can t1)" in task.problem
    assert "(free t2)" in task.problem and "(free t1)" not in task.problem
    assert "(lab can cus1)" in task.problem and "(aut-s0)" in task.problem
    assert ":action-costs" in task.domain and "(:metric minimize (total-cost))" in task.problem
    # moves cost 1 and do not read the DFA (stutter-invariant spec)
    move = task.domain.split("(:action move")[1].split("(:action")[0]
    assert "(increase (total-cost) 1)" in move and "(sync)" not in move


def test_next_makes_every_action_read_the_dfa():
    task = export_pddl(SCENE, _dfa("F(Snack@cus1 & X Snack@cus1)"), abstraction="naive")
    assert not task.stutter_invariant
    move = task.domain.split("(:action move")[1].split("(:action")[0]
    assert "(sync)" in move


def test_reads_into_dead_states_are_left_out():
    # once the can leaves cus1 before the snack arrives there, the spec is lost
    dfa = _dfa("can@cus1 U Snack@cus1")
    task = export_pddl(SCENE, dfa, abstraction="manip")
    assert task.domain.count("(:action read-") < 3 * 4  # fewer than all (state, letter) pairs
    assert "(:action accept-s" in task.domain
    table = dfa_table(SCENE, dfa)
    dead = [s for s, is_dead in enumerate(table.dead) if is_dead]
    reads = task.domain.split("(:action read-")[1:]
    assert dead and reads
    for s in dead:  # no read from a dead state, none into one
        assert not any(r.startswith(f"s{s}-") for r in reads)
        effects = [r.split(":effect")[1].replace(f"(not (aut-s{s}))", "") for r in reads]
        assert not any(f"(aut-s{s})" in e for e in effects)


def test_unknown_abstraction():
    with pytest.raises(UnknownNameError, match="manip"):
        export_pddl(SCENE, _dfa("F can@cus2"), abstraction="pddl")


def test_write_refuses_to_overwrite(tmp_path):
    task = export_pddl(SCENE, _dfa("F can@cus2"))
    domain, problem = write_pddl(task, tmp_path / "out")
    assert domain.read_text() == task.domain and problem.read_text() == task.problem
    with pytest.raises(OutputExistsError, match="--force"):
        write_pddl(task, tmp_path / "out")
    write_pddl(task, tmp_path / "out", force=True)


def test_plan_cost(tmp_path):
    plan = tmp_path / "sas_plan"
    plan.write_text("(move i t1)\n; cost = 7 (general cost)\n")
    assert parse_plan_cost(plan) == 7.0


def test_a_conjunction_is_exported_as_components_read_in_turn():
    from ltlmanip.pddl import spec_automata

    dfas = spec_automata(ltl.parse("F Snack@cus1 & (F can@cus2 & !can@cus1 U Snack@cus2)"))
    assert len(dfas) == 3
    task = export_pddl(SCENE, dfas, abstraction="manip")
    assert task.stutter_invariant
    for c in range(3):
        assert f"(aut-c{c}-s0)" in task.problem and f"(:action read-c{c}-s0-" in task.domain
    assert "(sync-c0)" in task.problem and "(sync-c1)" not in task.problem
    assert "(aut-s0)" not in task.domain and "(sync)" not in task.domain
    grasp = task.domain.split("(:action grasp-at-t1")[1].split("(:action")[0]
    assert "(sync-c0)" in grasp and "(sync-c1)" not in grasp  # component 0 reads first
    reads = task.domain.split("(:action read-")[1:]
    assert all("(sync-c1)" in r.split(":effect")[1] for r in reads if r.startswith("c0-"))
    assert all("(ready)" in r.split(":effect")[1] for r in reads if r.startswith("c2-"))
    accept = task.domain.split("(:action accept\n")[1]
    assert accept.count("(aut-c") == 3  # every component in its accepting state


def test_a_component_that_cannot_accept_leaves_no_accept_action():
    from ltlmanip.pddl import spec_automata

    task = export_pddl(SCENE, spec_automata(ltl.parse("F can@cus2 & false")))
    assert "(:action accept" not in task.domain


def test_spec_automata_reuses_the_minimal_dfa_of_a_single_conjunct():
    from ltlmanip.pddl import spec_automata

    one = ltl.parse("F(Snack@cus1 & F can@cus2)")
    dfa = build_dfa(one)
    assert spec_automata(one, built=dfa)[0] is dfa
    assert spec_automata(one)[0] is not dfa  # built again when not given
    both = ltl.parse("F Snack@cus1 & F can@cus2")
    parts = spec_automata(both, built=build_dfa(both))  # a conjunction: per conjunct
    assert [d.num_states for d in parts] == [2, 2]
