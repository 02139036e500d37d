"""build_dfa: required sizes, language = reference semantics, minimality."""

from __future__ import annotations

from itertools import product

import pytest
from _ltl_strategies import formula_and_words
from hypothesis import HealthCheck, given, settings

from ltlmanip.automaton import LazyDfa, build_dfa
from ltlmanip.errors import NotCoSafeError
from ltlmanip.ltl import evaluate, parse


def chain(n: int) -> str:
    text = f"F a{n}@x"
    for i in range(n - 1, 0, -1):
        text = f"F (a{i}@x & {text})"
    return text


@pytest.mark.parametrize(
    ("text", "size"),
    [
        ("F a@x", 2),
        ("F (a@x & F b@y) & F c@z", 6),
        ("a@x U b@y", 2),
        ("X a@x", 3),
        ("true", 1),
        ("false", 0),
        ("F a@x | F b@y", 2),
        (chain(20), 21),
    ],
)
def test_required_sizes(text, size):
    assert build_dfa(parse(text)).size == size


@pytest.mark.parametrize("k", range(1, 9))
def test_conjunction_of_eventualities_has_2_to_the_k_states(k):
    dfa = build_dfa(parse(" & ".join(f"F a{i}@x" for i in range(1, k + 1))))
    assert dfa.size == 2**k
    assert dfa.rejecting is None


def test_rejecting_sink_is_counted_apart():
    dfa = build_dfa(parse("X a@x"))
    assert dfa.num_states == 4 and dfa.size == 3
    assert dfa.state_labels[dfa.rejecting] == "false"
    assert dfa.step(dfa.rejecting, ["a@x"]) == dfa.rejecting


def test_not_cosafe_is_refused():
    with pytest.raises(NotCoSafeError):
        build_dfa(parse("F a@x & G b@y"))


def _all_masks(dfa):
    return range(1 << len(dfa.propositions))


def _explicit_classes(dfa) -> int:
    """Moore refinement over the explicit alphabet, independent of the builder."""
    block = [int(dfa.is_accepting(s)) for s in range(dfa.num_states)]
    while True:
        sig = [
            (block[s], *(block[dfa.step_mask(s, m)] for m in _all_masks(dfa)))
            for s in range(dfa.num_states)
        ]
        ids = {v: i for i, v in enumerate(dict.fromkeys(sig))}
        new = [ids[v] for v in sig]
        if len(ids) == len(set(block)):
            return len(ids)
        block = new


def _reachable(dfa) -> set[int]:
    seen, todo = {dfa.initial}, [dfa.initial]
    while todo:
        s = todo.pop()
        for m in _all_masks(dfa):
            t = dfa.step_mask(s, m)
            if t not in seen:
                seen.add(t)
                todo.append(t)
    return seen


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(formula_and_words())
def test_language_is_the_finite_trace_semantics(case):
    _, formula, words = case
    dfa, lazy = build_dfa(formula), LazyDfa(formula)
    for word in words:
        expected = evaluate(formula, word)
        assert dfa.accepts(word) == expected, (str(formula), word)
        assert lazy.accepts(word) == expected, (str(formula), word)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(formula_and_words(max_props=4))
def test_result_is_minimal_and_well_formed(case):
    _, formula, _ = case
    dfa = build_dfa(formula)
    assert _explicit_classes(dfa) == dfa.num_states
    assert _reachable(dfa) == set(range(dfa.num_states))
    for s in [*dfa.accepting, *([dfa.rejecting] if dfa.rejecting is not None else [])]:
        assert all(dfa.step_mask(s, m) == s for m in _all_masks(dfa))
    assert len(dfa.accepting) <= 1
    for s in range(dfa.num_states):
        covered = [
            m
            for t in dfa.transitions
            if t.src == s
            for m in _all_masks(dfa)
            if any(_matches(c, m, dfa.propositions) for c in t.guard)
        ]
        assert sorted(covered) == list(_all_masks(dfa)), "guards must partition the letters"


def _matches(cube, mask, props) -> bool:
    holds = {p for i, p in enumerate(props) if mask >> i & 1}
    return cube.pos <= holds and not cube.neg & holds


def test_exhaustive_small_words_for_required_formulas():
    letters = [frozenset(s) for s in [(), ("a@x",), ("b@y",), ("a@x", "b@y")]]
    for text in ["a@x U b@y", "X a@x", "F (a@x & X b@y)", "!a@x U (b@y & X !a@x)"]:
        formula, dfa = parse(text), build_dfa(parse(text))
        for n in range(5):
            for word in product(letters, repeat=n):
                assert dfa.accepts(word) == evaluate(formula, list(word)), (text, word)


def test_deep_and_wide_formulas_build_without_recursion():
    from ltlmanip.ltl import parse as parse_text

    deep = build_dfa(parse_text("F(" * 10_000 + "a@x" + ")" * 10_000))
    wide = build_dfa(parse_text(" & ".join(["F a@x"] * 10_000)))
    assert deep.size == wide.size == 2 and deep.accepts([[], ["a@x"]])
    literals = build_dfa(parse_text(" & ".join(f"a{i}@x" for i in range(300))))
    assert literals.size == 2 and literals.accepts([[f"a{i}@x" for i in range(300)]])
    assert not literals.accepts([[f"a{i}@x" for i in range(299)]])


def test_size_budget_stops_early():
    import time

    from ltlmanip.errors import DfaTooLargeError
    from ltlmanip.ltl import parse as parse_text

    spec = parse_text(" & ".join(f"F o{i}@b{i}" for i in range(1, 31)))  # 2^30 states
    t0 = time.perf_counter()
    with pytest.raises(DfaTooLargeError, match="size budget") as err:
        build_dfa(spec, max_size=10_000)
    assert time.perf_counter() - t0 < 10  # proportional to the budget, not to 2^30
    assert err.value.exit_code == 7 and err.value.budget == 10_000
    assert build_dfa(parse_text("F a@x & F b@x"), max_size=13).size == 4


def test_state_cap_stops_at_once():
    """``max_states``: F o1@b1 & … & F o20@b20 (2^20 states) is given up within the first
    state's split, long before the size budget would stop it; what fits is built."""
    import time

    from ltlmanip.errors import DfaTooLargeError
    from ltlmanip.ltl import parse as parse_text

    spec = parse_text(" & ".join(f"F o{i}@b{i}" for i in range(1, 21)))
    t0 = time.perf_counter()
    with pytest.raises(DfaTooLargeError, match="more than 64 states") as err:
        build_dfa(spec, max_states=64)
    assert time.perf_counter() - t0 < 2
    assert err.value.budget == 64 and err.value.size > 64
    six = parse_text(" & ".join(f"F o{i}@b{i}" for i in range(1, 7)))
    assert build_dfa(six, max_states=64).size == 64
