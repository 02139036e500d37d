"""LazyDfa: progression on demand, same language as the minimal DFA."""

from __future__ import annotations

from _ltl_strategies import formula_and_words
from hypothesis import HealthCheck, given, settings

from ltlmanip.automaton import LazyDfa, build_dfa
from ltlmanip.ltl import parse


def test_discovers_states_on_demand():
    lazy = LazyDfa(parse("F a@x & F b@x"))
    assert lazy.size == 1 and lazy.state_label(lazy.initial) == "F a@x & F b@x"
    assert lazy.state_label(lazy.rejecting) == "false" and lazy.num_states == 2
    s = lazy.step(lazy.initial, ["a@x"])
    assert lazy.size == 2 and lazy.state_label(s) == "F b@x"
    assert lazy.residual(s) == parse("F b@x")
    assert lazy.step_mask(lazy.initial, 0b01) == s  # memo
    t = lazy.step_mask(s, 0b10)
    assert lazy.is_accepting(t) and not lazy.is_rejecting(t)
    assert lazy.propositions == ("a@x", "b@x")


def test_rejecting():
    lazy = LazyDfa(parse("X a@x"))
    s = lazy.step_mask(lazy.step_mask(lazy.initial, 0), 0)
    assert lazy.is_rejecting(s) and not lazy.is_accepting(s) and s == lazy.rejecting
    assert LazyDfa(parse("false")).rejecting == 0


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(formula_and_words())
def test_runs_track_the_minimal_dfa(case):
    """Along every run, the lazy state accepts exactly when the DFA state does.

    Rejection is only one way round: progression alone cannot always see that
    a residual is unsatisfiable (``X X p & X X !p`` is dead but not ``false``),
    which minimisation does see; a lazily rejected state is always dead.
    """
    _, formula, words = case
    dfa, lazy = build_dfa(formula), LazyDfa(formula)
    image = {lazy.initial: dfa.initial}
    for word in words:
        q, r = dfa.initial, lazy.initial
        for letter in word:
            q, r = dfa.step(q, letter), lazy.step(r, letter)
            assert dfa.is_accepting(q) == lazy.is_accepting(r)
            if lazy.is_rejecting(r):
                assert dfa.is_rejecting(q)
            # a residual has one language, so one minimal-DFA state
            assert image.setdefault(r, q) == q


def test_a_problem_steps_a_large_dfa_lazily():
    """F o1@b1 & … & F o16@b16 has 2^16 minimal states: the problem does not build them."""
    import random

    from ltlmanip.ltl import evaluate
    from ltlmanip.problem import problem_dfa

    k = 16
    formula = parse(" & ".join(f"F o{i}@b{i}" for i in range(1, k + 1)))
    dfa = problem_dfa(formula, source="each.ltl")
    assert isinstance(dfa, LazyDfa)
    rng = random.Random(0)
    for _ in range(50):
        word = [
            frozenset(f"o{i}@b{i}" for i in range(1, k + 1) if rng.random() < 0.1)
            for _ in range(rng.randint(0, 30))
        ]
        assert dfa.accepts(word) == evaluate(formula, word)
    assert dfa.size < 2**k  # only the visited residuals
    small = problem_dfa(parse("F o1@b1 & F o2@b2"), source="two.ltl")
    assert not isinstance(small, LazyDfa) and small.size == 4
    seven = " & ".join(f"F o{i}@b{i}" for i in range(1, 8))  # 128 states: past LAZY_STATES
    assert isinstance(problem_dfa(parse(seven), source="seven.ltl"), LazyDfa)
    order = "o10@b10"
    for i in range(9, 0, -1):
        order = f"o{i}@b{i} & F({order})"
    in_order = problem_dfa(parse(f"F({order})"), source="order.ltl")  # 11 states: built
    assert not isinstance(in_order, LazyDfa) and in_order.size == 11


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(formula_and_words())
def test_direct_evaluation_agrees_with_the_lazy_run(case):
    """What validation without a DFA relies on: evaluate(φ, w) iff the lazy run accepts."""
    from ltlmanip.ltl import evaluate

    _, formula, words = case
    lazy = LazyDfa(formula)
    for word in words:
        assert lazy.accepts(word) == evaluate(formula, word)
