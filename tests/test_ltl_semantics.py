"""The reference evaluator on hand-checked words."""

from __future__ import annotations

import pytest
from _ltl_strategies import formula_and_words
from hypothesis import given, settings

from ltlmanip import ltl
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


def _reference(f, word, i=0) -> bool:
    """The textbook recursion over positions, on the NNF, for some prefix of ``word``."""
    return any(_holds(f, word[:k], i) for k in range(len(word) + 1))


def _holds(f, w, i) -> bool:
    n = len(w)
    if isinstance(f, ltl.TrueF):
        return True
    if isinstance(f, ltl.FalseF):
        return False
    if isinstance(f, ltl.Atom):
        return i < n and f.name in w[i]
    if isinstance(f, ltl.Not):
        return i < n and f.operand.name not in w[i]
    if isinstance(f, ltl.And | ltl.Or):
        parts = (_holds(f.left, w, i), _holds(f.right, w, i))
        return all(parts) if isinstance(f, ltl.And) else any(parts)
    if isinstance(f, ltl.Next):
        return i < n and _holds(f.operand, w, i + 1)
    if isinstance(f, ltl.Finally):
        return any(_holds(f.operand, w, j) for j in range(i, n + 1))
    left, right = f.left, f.right
    if isinstance(f, ltl.Until):
        return any(
            _holds(right, w, j) and all(_holds(left, w, k) for k in range(i, j))
            for j in range(i, n + 1)
        )
    return any(  # M
        _holds(left, w, j) and all(_holds(right, w, k) for k in range(i, j + 1))
        for j in range(i, n + 1)
    )


@settings(max_examples=200, deadline=None)
@given(formula_and_words())
def test_agrees_with_the_textbook_recursion_on_every_prefix(case):
    _, formula, words = case
    nnf = ltl.check_cosafe(formula)
    for word in words:
        assert evaluate(formula, word) is _reference(nnf, word)


def test_deep_and_long_inputs_without_recursion():
    deep = parse("F(" * 10_000 + "a@x" + ")" * 10_000)
    assert evaluate(deep, [E] * 50 + [A]) and not evaluate(deep, [B] * 50)
    wide = parse(" & ".join(f"F a{i}@x" for i in range(10_000)))
    word = [frozenset({f"a{i}@x"}) for i in range(10_000)]
    assert evaluate(wide, word) and not evaluate(wide, word[:-1])
