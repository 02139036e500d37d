"""Canonical terms: hash-consing, simplification rules, DNF residuals."""

from __future__ import annotations

from ltlmanip.automaton._terms import AND, OR, Terms
from ltlmanip.ltl import check_cosafe, parse


def _terms():
    T = Terms(("a@x", "b@x", "c@x"))
    a, b, c = (T.lit(i, True) for i in range(3))
    return T, a, b, c


def test_hash_consing_and_order_independence():
    T, a, b, c = _terms()
    assert T.conj((a, b)) is T.conj((b, a)) is T.conj((T.conj((b, a)), a))
    assert T.disj((a, T.disj((b, c)))) is T.disj((T.disj((c, a)), b))


def test_simplification_rules():
    T, a, b, _ = _terms()
    assert T.conj((a, T.lit(0, False))) is T.false
    assert T.disj((a, T.lit(0, False))).kind == OR  # p | !p still needs a letter
    assert T.conj(()) is T.true and T.disj(()) is T.false
    assert T.eventually(T.true) is T.true and T.eventually(T.eventually(a)) is T.eventually(a)
    assert T.next(T.false) is T.false and T.next(T.true) is not T.true
    assert T.until(a, T.true) is T.true and T.until(T.false, b) is b
    assert T.until(T.true, b) is T.eventually(b) and T.until(a, a) is a


def test_dnf_distributes_and_absorbs():
    T, a, b, c = _terms()
    Fa, Fb, Fc = (T.eventually(x) for x in (a, b, c))
    t = T.conj((T.disj((Fa, Fb)), T.disj((Fa, Fc))))
    assert T.dnf(t) is T.disj((Fa, T.conj((Fb, Fc))))
    assert T.dnf(T.conj((T.disj((a, b)), T.lit(0, False)))).kind == AND


def test_round_trip_to_formula():
    T = Terms(("a@x", "b@x"))
    f = check_cosafe(parse("F (a@x & X b@x) | a@x U b@x"))
    t = T.from_nnf(f)
    assert T.from_nnf(check_cosafe(parse(str(T.to_formula(t))))) is t
