"""Negation normal form and the co-safety check."""

from __future__ import annotations

import pytest
from _ltl_errors import not_cosafe

from ltlmanip.errors import NotCoSafeError
from ltlmanip.ltl import (
    And,
    Atom,
    FalseF,
    Finally,
    Next,
    Not,
    Or,
    StrongRelease,
    TrueF,
    Until,
    check_cosafe,
    parse,
)

a, b, c = Atom("a", "x"), Atom("b", "x"), Atom("c", "x")


@pytest.mark.parametrize(
    ("text", "nnf"),
    [
        ("!(a@x & b@x)", Or(Not(a), Not(b))),
        ("!(a@x | !b@x)", And(Not(a), b)),
        ("a@x -> F b@x", Or(Not(a), Finally(b))),
        ("!(a@x -> !b@x)", And(a, b)),
        ("!G a@x", Finally(Not(a))),
        ("!X a@x", Next(Not(a))),
        ("!!F a@x", Finally(a)),
        ("a@x <-> b@x", Or(And(a, b), And(Not(a), Not(b)))),
        ("!(a@x <-> b@x)", Or(And(a, Not(b)), And(Not(a), b))),
        ("a@x U !b@x", Until(a, Not(b))),
        ("a@x xor b@x", Or(And(a, Not(b)), And(Not(a), b))),
        ("!(a@x xor b@x)", Or(And(a, b), And(Not(a), Not(b)))),
        ("a@x M !b@x", StrongRelease(a, Not(b))),
        ("!(a@x R b@x)", Until(Not(a), Not(b))),
        ("!(a@x W b@x)", StrongRelease(Not(a), Not(b))),
        ("!(false R !a@x)", Until(TrueF(), a)),
        ("!(a@x W false)", StrongRelease(Not(a), TrueF())),
        ("!(a@x -> b@x R c@x)", And(a, Until(Not(b), Not(c)))),
        ("F (a@x M X false)", Finally(StrongRelease(a, Next(FalseF())))),
    ],
)
def test_nnf(text, nnf):
    assert check_cosafe(parse(text)) == nnf


@pytest.mark.parametrize(
    ("text", "culprit", "why"),
    [
        ("G a@x", "'G a@x'", "'G φ' requires φ to hold forever"),
        ("F a@x & !F b@x", "'!F b@x' (a negated subformula)", "means 'G !φ'"),
        ("!(a@x U b@x)", "'!(a@x U b@x)' (a negated subformula)", "release"),
        ("F a@x -> b@x", "'!F a@x' (a negated subformula)", "means 'G !φ'"),
        ("X (a@x & G b@x)", "'G b@x'", "hold forever"),
        ("a@x <-> F b@x", "'!F b@x'", "means 'G !φ'"),
        ("a@x R b@x", "'a@x R b@x'", "a release"),
        ("false R a@x", "'false R a@x'", "'false R ψ' is 'G ψ': ψ must hold forever"),
        ("a@x W b@x", "'a@x W b@x'", "a weak until"),
        ("!(a@x M b@x)", "'!(a@x M b@x)' (a negated subformula)", "'!φ W !ψ', a weak until"),
        ("F a@x xor F b@x", "'!F a@x'", "means 'G !φ'"),
        # Spot's spellings
        ("0 V a@x", "'false R a@x'", "'false R ψ' is 'G ψ'"),
        ("F a@x & a@x W b@x", "'a@x W b@x'", "weak until"),
        ("a@x W false", "'a@x W false'", "'φ W false' is 'G φ'"),
        ("[] a@x", "'G a@x'", "'G φ' requires φ to hold forever"),
        ("F GFa@x", "'G F a@x'", "'G φ' requires φ to hold forever"),
        ("a@x ^ F b@x", "'!F b@x' (a negated subformula)", "means 'G !φ'"),
        ("G[2..] a@x", "'G a@x'", "'G φ' requires φ to hold forever"),
    ],
)
def test_rejected_formulas_name_the_culprit(text, culprit, why):
    message = not_cosafe(text)
    assert message.startswith("s.ltl:1:")
    assert culprit in message and why in message
    assert "a finite plan cannot witness it" in message


@pytest.mark.parametrize(
    ("text", "nnf"),
    [
        ("G true", TrueF()),
        ("G !false", TrueF()),
        ("G false", FalseF()),
        ("!F true", FalseF()),
        ("true R a@x", a),
        ("a@x R true", TrueF()),
        ("a@x R false", FalseF()),
        ("a@x R a@x", a),
        ("a@x W true", TrueF()),
        ("true W a@x", TrueF()),
        ("false W a@x", a),
        ("!(a@x U true)", FalseF()),
        ("!(false U a@x)", Not(a)),
        ("!(a@x U a@x)", Not(a)),
        ("!(true M a@x)", Not(a)),
        ("!(a@x M false)", TrueF()),
        ("!(false M a@x)", TrueF()),
        ("F a@x & (b@x R true)", And(Finally(a), TrueF())),
    ],
)
def test_spot_trivial_identities_rescue_refused_operators(text, nnf):
    # Spot applies these whenever it builds a formula, so it never sees e.g. 'true R a'
    assert check_cosafe(parse(text)) == nnf


@pytest.mark.parametrize("text", ["a@x W false", "false R a@x", "!(a@x M true)", "G !a@x"])
def test_identities_that_leave_a_globally_are_still_refused(text):
    with pytest.raises(NotCoSafeError):
        check_cosafe(parse(text))


def test_culprit_position():
    with pytest.raises(NotCoSafeError, match=r"^s\.ltl:2:5: 'G b@x'"):
        check_cosafe(parse("F a@x &\n  X G b@x", source="s.ltl"), source="s.ltl")
