"""Printing: str(formula) parses back to the same tree, with few parentheses."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from ltlmanip import ltl
from ltlmanip.ltl import parse

_atom = st.sampled_from(["a@x", "b@y", "F@G", "Glass@T1", "X1@y"]).map(
    lambda n: ltl.Atom(*n.split("@"))
)
_BINARY = [
    ltl.And,
    ltl.Or,
    ltl.Xor,
    ltl.Implies,
    ltl.Iff,
    ltl.Until,
    ltl.Release,
    ltl.WeakUntil,
    ltl.StrongRelease,
]
_UNARY = [ltl.Not, ltl.Next, ltl.Finally, ltl.Globally]
any_formula = st.recursive(
    st.one_of(_atom, st.just(ltl.TrueF()), st.just(ltl.FalseF())),
    lambda c: st.one_of(
        st.tuples(st.sampled_from(_BINARY), c, c).map(lambda t: t[0](t[1], t[2])),
        st.tuples(st.sampled_from(_UNARY), c).map(lambda t: t[0](t[1])),
    ),
    max_leaves=12,
)


@settings(max_examples=300)
@given(any_formula)
def test_round_trip(formula):
    assert parse(str(formula)) == formula


def test_minimal_parentheses():
    for text in [
        "F (a@x & F b@y) & F c@z",
        "!(a@x | b@y) -> X F c@z",
        "(a@x -> b@y) -> c@z",
        "a@x U b@y U c@z",
        "(a@x U b@y) U c@z",
        "a@x & (b@y | c@z)",
        "!!a@x",
        "G !a@x <-> true",
        "(a@x -> b@y) <-> c@z",
        "a@x -> (b@y <-> c@z)",
        "a@x <-> b@y -> c@z",
        "a@x <-> b@y <-> c@z",
        "(a@x <-> b@y) <-> c@z",
        "a@x | b@y xor c@z & d@w",
        "(a@x | b@y) xor c@z",
        "a@x M b@y U c@z R d@w W e@v",
        "(a@x M b@y) U c@z",
        "!(a@x R b@y) & X (c@z W d@w)",
        '"Glass@T1" U F "X@y" | X1@y',
    ]:
        assert str(parse(text)) == text


def test_spot_spellings_print_canonically():
    assert str(parse("[]<>a@x && b@x => X[!] c@x || d@x ^ 1")) == (
        "G F a@x & b@x -> X c@x | d@x xor true"
    )
