"""The Dfa value: stepping by names and masks, validation, JSON and DOT."""

from __future__ import annotations

import json

import pytest

from ltlmanip.automaton import Cube, Dfa, Transition, build_dfa, guard_text
from ltlmanip.ltl import parse


def _hand_built() -> Dfa:
    """F a: state 0 waits for a, state 1 accepts."""
    a, none = frozenset({"a@x"}), frozenset()
    return Dfa(
        propositions=("a@x", "b@x"),
        initial=0,
        accepting=frozenset({1}),
        rejecting=None,
        num_states=2,
        transitions=(
            Transition(0, 0, (Cube(none, a),)),
            Transition(0, 1, (Cube(a, none),)),
            Transition(1, 1, (Cube(none, none),)),
        ),
        state_labels=("F a@x", "true"),
    )


def test_hand_built_steps():
    dfa = _hand_built()
    assert dfa.size == 2
    assert dfa.step(0, ["b@x", "other@y"]) == 0
    assert dfa.step(0, {"a@x"}) == 1
    assert dfa.step_mask(0, 0b11) == 1 and dfa.step_mask(0, 0b10) == 0
    assert dfa.step_mask(0, 0b10) == 0  # memoised path
    assert dfa.accepts([[], ["a@x"], []]) and not dfa.accepts([["b@x"]])
    assert dfa.mask(["b@x", "zz@q"]) == 0b10


def test_validation():
    with pytest.raises(ValueError, match="states must be"):
        Dfa(("a@x",), 3, frozenset(), None, 1, (), ("x",))
    with pytest.raises(ValueError, match="not in"):
        Dfa(
            ("a@x",),
            0,
            frozenset(),
            None,
            1,
            (Transition(0, 0, (Cube(frozenset({"q@y"}), frozenset()),)),),
            ("x",),
        )
    with pytest.raises(ValueError, match="sorted"):
        Dfa(("b@x", "a@x"), 0, frozenset(), None, 1, (), ("x",))


def test_incomplete_hand_built_dfa_says_so():
    dfa = Dfa(("a@x",), 0, frozenset(), None, 1, (), ("x",))
    with pytest.raises(ValueError, match="no transition"):
        dfa.step_mask(0, 1)


def test_json_document():
    doc = build_dfa(parse("a@x U b@y")).to_json()
    assert json.loads(json.dumps(doc)) == doc
    assert doc["format"] == "ltlmanip-dfa" and doc["version"] == 1
    assert doc["states"] == 2 and doc["num_states"] == 3
    assert doc["propositions"] == ["a@x", "b@y"]
    labels = doc["state_labels"]
    init, acc, rej = doc["initial"], doc["accepting"][0], doc["rejecting"]
    assert (labels[init], labels[acc], labels[rej]) == ("a@x U b@y", "true", "false")
    by_edge = {(t["from"], t["to"]): t["guard"] for t in doc["transitions"]}
    assert by_edge[(init, acc)] == [{"true": ["b@y"], "false": []}]
    assert by_edge[(init, init)] == [{"true": ["a@x"], "false": ["b@y"]}]
    assert by_edge[(init, rej)] == [{"true": [], "false": ["a@x", "b@y"]}]


def test_dot():
    dot = build_dfa(parse("X a@x")).to_dot()
    assert dot.startswith("digraph dfa {") and dot.rstrip().endswith("}")
    assert "doublecircle" in dot and "style=dashed" in dot
    assert '  0 [shape=circle, label="0\\nX a@x"];' in dot.splitlines()
    assert '  0 -> 1 [label="true"];' in dot.splitlines()
    assert '  1 -> 3 [label="a@x"];' in dot.splitlines()


def test_guard_text():
    a, b = frozenset({"a@x"}), frozenset({"b@x"})
    assert guard_text(()) == "false"
    assert guard_text((Cube(frozenset(), frozenset()),)) == "true"
    assert guard_text((Cube(a, b), Cube(b, frozenset()))) == "(a@x & !b@x) | b@x"


def test_equal_formulas_give_equal_dfas():
    assert build_dfa(parse("F a@x & F b@x")) == build_dfa(parse("F b@x & F a@x"))
