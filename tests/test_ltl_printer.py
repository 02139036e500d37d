"""Printing: str(formula) parses back to the same tree, with few parentheses."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from ltlmanip import ltl
from ltlmanip.ltl import parse

_atom = st.sampled_from(["a@x", "b@y", "F@G"]).map(lambda n: ltl.Atom(*n.split("@")))
_BINARY = [ltl.And, ltl.Or, ltl.Implies, ltl.Iff, ltl.Until]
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
    ]:
        assert str(parse(text)) == text
