"""The guide checker accepts found guides and rejects every kind of tampering."""

from __future__ import annotations

import dataclasses

import pytest
from _tiny_dfa import EventuallyAll, Sequenced
from _tiny_scene import tiny_scene

from ltlmanip.abstraction import ABSTRACTIONS, GRIPPER, Action
from ltlmanip.errors import PlanInvalidError
from ltlmanip.planning import check_guide, dijkstra

SCENE = tiny_scene([["cus1"], [], ["trash"]], [("can", 1), ("snack", 0)])
DFA = Sequenced(("can@trash", "snack@trash"))


def found(name):
    return dijkstra(ABSTRACTIONS[name](SCENE, DFA.propositions), DFA).guide


def tampered(guide, k, **changes):
    states = list(guide.states)
    states[k] = dataclasses.replace(states[k], **changes)
    return dataclasses.replace(guide, states=tuple(states))


@pytest.mark.parametrize("name", sorted(ABSTRACTIONS))
def test_found_guides_pass(name):
    check_guide(SCENE, DFA, found(name), abstraction=name)


@pytest.mark.parametrize("name", sorted(ABSTRACTIONS))
def test_wrong_rules_are_rejected(name):
    other = "naive" if name == "manip" else "manip"
    with pytest.raises(PlanInvalidError):
        check_guide(SCENE, DFA, found(name), abstraction=other)


def test_wrong_start_is_rejected():
    guide = found("manip")
    with pytest.raises(PlanInvalidError, match="starts at"):
        check_guide(SCENE, DFA, tampered(guide, 0, ee="T1"), abstraction="manip")


def test_teleporting_object_is_rejected():
    guide = found("manip")
    k = next(i for i, s in enumerate(guide.states) if s.action is Action.HOLD)
    bad = tampered(
        guide, k, objects=tuple("T3" if o == GRIPPER else o for o in guide.states[k].objects)
    )
    with pytest.raises(PlanInvalidError):
        check_guide(SCENE, DFA, bad, abstraction="manip")


def test_two_objects_in_one_place_are_rejected():
    guide = found("naive")
    with pytest.raises(PlanInvalidError, match="share a location"):
        check_guide(SCENE, DFA, tampered(guide, 1, objects=("T1", "T1")), abstraction="naive")


def test_unaccepted_or_mislabelled_word_is_rejected():
    guide = found("manip")
    short = dataclasses.replace(
        guide,
        states=guide.states[:-1],
        nodes=guide.nodes[:-1],
        letters=guide.letters[:-1],
        dfa_states=guide.dfa_states[:-1],
        actions=guide.actions[:-1],
        product_nodes=guide.product_nodes[:-1],
    )
    with pytest.raises(PlanInvalidError, match="not accepting"):
        check_guide(SCENE, DFA, short, abstraction="manip")
    wrong_q = dataclasses.replace(guide, dfa_states=(5, *guide.dfa_states[1:]))
    with pytest.raises(PlanInvalidError, match="DFA state"):
        check_guide(SCENE, DFA, wrong_q, abstraction="manip")
    wrong_letter = dataclasses.replace(guide, letters=(7, *guide.letters[1:]))
    with pytest.raises(PlanInvalidError, match="letter"):
        check_guide(SCENE, DFA, wrong_letter, abstraction="manip")


def test_action_list_must_match_the_states():
    guide = found("naive")
    dropped = dataclasses.replace(guide, actions=guide.actions[1:])
    with pytest.raises(PlanInvalidError):
        check_guide(SCENE, DFA, dropped, abstraction="naive")
    first = guide.actions[0]
    elsewhere = "T1" if first.location != "T1" else "T3"
    renamed = dataclasses.replace(
        guide, actions=(dataclasses.replace(first, location=elsewhere), *guide.actions[1:])
    )
    with pytest.raises(PlanInvalidError):
        check_guide(SCENE, DFA, renamed, abstraction="naive")


def test_guide_accepted_at_the_start_is_a_single_node():
    dfa = EventuallyAll(("snack@cus1",))
    guide = dijkstra(ABSTRACTIONS["manip"](SCENE, dfa.propositions), dfa).guide
    assert len(guide.nodes) == 1 and guide.actions == () and guide.cost == 0
    check_guide(SCENE, dfa, guide, abstraction="manip")
