"""The reference evaluator on hand-checked words."""

from __future__ import annotations

import pytest

from ltlmanip.errors import NotCoSafeError
from ltlmanip.ltl import evaluate, parse

A, B, AB, E = frozenset({"a@x"}), frozenset({"b@x"}), frozenset({"a@x", "b@x"}), frozenset()


@pytest.mark.parametrize(
    ("text", "word", "expected"),
    [
        ("true", [], True),
        ("false", [AB], False),
        ("a@x", [], False),
        ("a@x", [A], True),
        ("a@x", [E, A], False),
        ("!a@x", [], False),
        ("!a@x", [B], True),
        ("F a@x", [E, E, A], True),
        ("F a@x", [E, B], False),
        ("F true", [], True),
        ("X a@x", [A], False),
        ("X a@x", [E, A], True),
        ("X true", [], False),
        ("X true", [E], True),
        ("X X true", [E], False),
        ("a@x U b@x", [A, A, B], True),
        ("a@x U b@x", [A, E, B], False),
        ("a@x U b@x", [A, A], False),
        ("F (a@x & X F b@x)", [AB], False),
        ("F (a@x & X F b@x)", [AB, E, B], True),
        ("F a@x & F b@x", [A, E, B], True),
        ("!G !a@x", [E, A], True),
        ("b@x -> X a@x", [E], True),
        ("b@x -> X a@x", [B], False),
        ("b@x -> X a@x", [B, A], True),
        ("a@x M b@x", [], False),
        ("a@x M b@x", [AB], True),
        ("a@x M b@x", [B, B, AB], True),
        ("a@x M b@x", [B, B], False),
        ("a@x M b@x", [A], False),
        ("a@x M b@x", [B, A], False),
        ("a@x M b@x", [B, E, AB], False),
        ("true M b@x", [B], True),
        ("a@x M true", [E, E, A], True),
        ("!(a@x R b@x)", [A, E], True),
        ("!(a@x R b@x)", [AB, E], False),
        ("!(a@x R b@x)", [B, B], False),
        ("!(a@x W b@x)", [A, E], True),
        ("!(a@x W b@x)", [A, B], False),
        ("!(a@x W b@x)", [E], True),
        ("a@x xor b@x", [A], True),
        ("a@x xor b@x", [AB], False),
        ("a@x xor b@x", [], False),
    ],
)
def test_evaluate(text, word, expected):
    assert evaluate(parse(text), word) is expected


def test_some_prefix_suffices():
    # a@x U b@x is satisfied by the prefix [A, B]; what follows does not matter
    assert evaluate(parse("a@x U b@x"), [A, B, E, E])


def test_rejects_non_cosafe():
    with pytest.raises(NotCoSafeError):
        evaluate(parse("G a@x"), [A])
