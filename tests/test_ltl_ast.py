"""Formula nodes: kinds that add no field to their base are as frozen as dataclasses."""

from __future__ import annotations

import dataclasses
import pickle

import pytest

from ltlmanip.ltl import And, Atom, Finally, Not, Or, Until
from ltlmanip.ltl._ast import Formula, Iff, Next, Release, StrongRelease, WeakUntil, Xor

A, B = Atom("a", "x"), Atom("b", "y")
KINDS = [
    Not(A),
    Next(A),
    Finally(A),
    And(A, B),
    Or(A, B),
    Iff(A, B),
    Xor(A, B),
    Until(A, B),
    StrongRelease(A, B),
    Release(A, B),
    WeakUntil(A, B),
]


@pytest.mark.parametrize("node", KINDS, ids=lambda n: type(n).__name__)
def test_every_kind_is_a_frozen_dataclass(node: Formula):
    assert dataclasses.is_dataclass(node)
    for name in ("operand", "left", "span", "anything"):
        with pytest.raises(dataclasses.FrozenInstanceError):
            setattr(node, name, A)
    with pytest.raises(dataclasses.FrozenInstanceError):
        del node.span
    assert repr(node).startswith(f"{type(node).__name__}(")


@pytest.mark.parametrize("node", KINDS, ids=lambda n: type(n).__name__)
def test_equality_hashing_replace_and_pickling_follow_the_kind(node: Formula):
    twin = pickle.loads(pickle.dumps(node))
    assert twin == node and hash(twin) == hash(node)
    other = dataclasses.replace(node, span=(3, 4))
    assert type(other) is type(node) and other == node and other.span == (3, 4)
    assert all(node != k for k in KINDS if type(k) is not type(node))
    field = dataclasses.fields(node)[0].name
    assert dataclasses.replace(node, **{field: Atom("c", "z")}) != node


def test_match_arguments_come_from_the_base():
    match And(Not(A), Finally(B)):
        case And(Not(operand=inner), Finally(right)):
            assert (inner, right) == (A, B)
        case _:
            pytest.fail("And(Not(a), F b) did not match")


def test_conjuncts_are_the_top_level_operands_left_to_right():
    from ltlmanip.ltl import conjuncts, parse

    f = parse("F a@x & (b@y | c@z) & (d@w & X e@v)")
    assert [str(c) for c in conjuncts(f)] == ["F a@x", "b@y | c@z", "d@w", "X e@v"]
    assert conjuncts(A) == (A,)
    deep = A
    for _ in range(10_000):  # no recursion: programs write long conjunctions
        deep = And(deep, B)
    assert len(conjuncts(deep)) == 10_001
