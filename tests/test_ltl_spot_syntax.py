"""Spot's spellings: each gives the same formula / DFA as our canonical syntax.

Spot's lexer and grammar (spot/parsetl/scantl.ll, parsetl.yy) are the
reference for aliases, fused operators (``GFa``) and precedence.
"""

from __future__ import annotations

import pytest
from _ltl_errors import not_cosafe, syntax_error
from _ltl_strategies import atom_names, cosafe_formulas, words
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ltlmanip import ltl
from ltlmanip.automaton import build_dfa
from ltlmanip.errors import UnknownNameError
from ltlmanip.ltl import (
    And,
    Atom,
    Finally,
    Globally,
    Iff,
    Implies,
    Next,
    Not,
    Or,
    Release,
    StrongRelease,
    TrueF,
    Until,
    WeakUntil,
    Xor,
    evaluate,
    parse,
)

a, b, c, d = (Atom(o, "x") for o in "abcd")


def table(dfa) -> tuple:
    """Everything but the state labels: equal tables = the same minimal DFA (states are
    numbered breadth-first in letter order, so isomorphic minimal DFAs are equal)."""
    masks = range(1 << len(dfa.propositions))
    steps = tuple(tuple(dfa.step_mask(s, m) for m in masks) for s in range(dfa.num_states))
    return dfa.propositions, dfa.initial, dfa.accepting, dfa.rejecting, steps


ALIASES = [
    ("F a@x && X b@x", "F a@x & X b@x"),
    ("F a@x /\\ X b@x", "F a@x & X b@x"),
    ("F a@x || X b@x", "F a@x | X b@x"),
    ("F a@x \\/ X b@x", "F a@x | X b@x"),
    ("F a@x + X b@x", "F a@x | X b@x"),
    ("a@x => F b@x", "a@x -> F b@x"),
    ("a@x --> F b@x", "a@x -> F b@x"),
    ("a@x <=> X b@x", "a@x <-> X b@x"),
    ("a@x <--> X b@x", "a@x <-> X b@x"),
    ("~a@x U b@x", "!a@x U b@x"),
    ("<> a@x", "F a@x"),
    ("![]!a@x", "!G !a@x"),
    ("X[!] a@x", "X a@x"),
    ("X [!] a@x", "X a@x"),
    ("() a@x", "X a@x"),
    ("1 U a@x", "true U a@x"),
    ("TRUE & F a@x | 0", "true & F a@x | false"),
    ("FXa@x", "F X a@x"),
    ("XXa@x", "X X a@x"),
    ("XFa@x & Fb@y", "X F a@x & F b@y"),
    ("Fcan@cus1", "F can@cus1"),
    ("a@x Ub@y", "a@x U b@y"),
    ("a@x UFb@y", "a@x U F b@y"),
    ("F a@x ∧ ◇ b@y ∨ ○ ¬c@z", "F a@x & F b@y | X !c@z"),
    ("/* Spot comment /* nested */ */ F a@x", "F a@x"),
    ('F "can@cus1"', "F can@cus1"),
]
"""Spellings of operators we already had: the same tree as the canonical text."""

EXPANSIONS = [
    ("a@x xor X b@x", "!(a@x <-> X b@x)"),
    ("a@x ^ X b@x", "a@x & !X b@x | !a@x & X b@x"),
    ("a@x M b@x", "b@x U (a@x & b@x)"),
    ("(a@x)Mb@y", "b@y U (a@x & b@y)"),
    ("a@x M X b@x", "X b@x U (a@x & X b@x)"),
    ("!(a@x R b@x)", "!a@x U !b@x"),
    ("!(a@x V b@x)", "!a@x U !b@x"),
    ("!(a@x W b@x)", "!b@x U (!a@x & !b@x)"),
    ("!(false R !a@x)", "F a@x"),
    ("!(!a@x W false)", "F a@x"),
]
"""New operators: the same DFA as their definition in canonical syntax."""

BOUNDED = [
    ("X[3] a@x", "X X X a@x"),
    ("X[2!] a@x", "X X a@x"),
    ("X[0] a@x", "a@x"),
    ("F[2..4] a@x", "X X (a@x | X (a@x | X a@x))"),
    ("F[1:3!] a@x", "X (a@x | X (a@x | X a@x))"),
    ("G[0,2] a@x", "a@x & X (a@x & X a@x)"),
    ("G [1 to 2] a@x", "X (a@x & X a@x)"),
    ("F[2..] a@x", "X X F a@x"),
    ("F[1..$] a@x", "X F a@x"),
    ("F[1:inf] a@x", "X F a@x"),
    ("FX[2]a@x", "F X X a@x"),
    ("F[0..2] a@x U X[1] b@y", "(a@x | X (a@x | X a@x)) U X b@y"),
]
"""Spot's bounded operators, rewritten when parsed as Spot rewrites them."""


@pytest.mark.parametrize(("spot", "canonical"), EXPANSIONS)
def test_each_spelling_gives_the_canonical_dfa(spot, canonical):
    assert table(build_dfa(parse(spot))) == table(build_dfa(parse(canonical)))


@pytest.mark.parametrize(("spot", "canonical"), ALIASES + BOUNDED)
def test_aliases_parse_to_the_canonical_tree(spot, canonical):
    assert parse(spot) == parse(canonical)


@pytest.mark.parametrize(
    ("text", "tree"),
    [
        ("a@x U b@x U c@x", Until(a, Until(b, c))),
        ("a@x U b@x R c@x", Until(a, Release(b, c))),
        ("a@x M b@x W c@x", StrongRelease(a, WeakUntil(b, c))),
        ("a@x R b@x U c@x", Release(a, Until(b, c))),
        ("!a@x & b@x", And(Not(a), b)),
        ("!a@x M b@x", StrongRelease(Not(a), b)),
        ("a@x -> b@x -> c@x", Implies(a, Implies(b, c))),
        ("a@x => b@x -> c@x", Implies(a, Implies(b, c))),
        ("a@x <-> b@x <-> c@x", Iff(a, Iff(b, c))),
        ("a@x <=> b@x => c@x", Iff(a, Implies(b, c))),
        ("X a@x U b@x", Until(Next(a), b)),
        ("F a@x M b@x", StrongRelease(Finally(a), b)),
        ("a@x & b@x M c@x", And(a, StrongRelease(b, c))),
        ("a@x | b@x xor c@x & d@x", Or(a, Xor(b, And(c, d)))),
        ("a@x xor b@x | c@x", Or(Xor(a, b), c)),
        ("a@x xor b@x ^ c@x", Xor(Xor(a, b), c)),
        ("a@x && b@x || c@x", Or(And(a, b), c)),
        ("a@x || b@x && c@x", Or(a, And(b, c))),
        ("a@x -> b@x || c@x", Implies(a, Or(b, c))),
        ("a@x xor b@x -> c@x", Implies(Xor(a, b), c)),
        ("FGa@x", Finally(Globally(a))),
        ("GFa@x", Globally(Finally(a))),
        ("[]<>a@x", Globally(Finally(a))),
        ("XFGa@x", Next(Finally(Globally(a)))),
        ("F[]a@x", Finally(Globally(a))),
        ("Ftrue", Finally(TrueF())),
        ("F1@x", Atom("F1", "x")),
        ("X_a@x", Next(Atom("_a", "x"))),
        ("true@x", Atom("true", "x")),
        ("U@x", Atom("U", "x")),
        ('"Glass@T1"', Atom("Glass", "T1")),
        ('G"Glass@T1"', Globally(Atom("Glass", "T1"))),
        ('"Glass@T1" Ub@x', Until(Atom("Glass", "T1"), b)),
        ("a@x Vb@x", Release(a, b)),
        ("a@x Wb@x", WeakUntil(a, b)),
    ],
)
def test_spot_precedence_fused_operators_and_quotes(text, tree):
    assert parse(text) == tree


@pytest.mark.parametrize(
    ("text", "line", "column", "words"),
    [
        ("F (a@x &&", 1, 10, "expected a formula after '&&', found the end of the input"),
        ("a@x ||\n  )", 2, 3, "expected a formula after '||', found ')'"),
        ("a@x M", 1, 6, "expected a formula after 'M'"),
        ("a@x -> b@x <-> c@x", 1, 12, "'<->' after '->' needs parentheses"),
        ("a@x => b@x <=> c@x", 1, 12, "Spot groups '->' and '<->' to the right"),
        ("F[3] a@x", 1, 2, "'F[3]': F takes a range, F[n..m] or F[n..]"),
        ("X [1..2] a@x", 1, 3, "'X[1..2]': X takes one count"),
        ("G[5..2] a@x", 1, 2, "the range is empty (5 > 2)"),
        ("X[101] a@x", 1, 2, "above 100 are not supported"),
        ("X[ ] a@x", 1, 2, "X[n] needs a count"),
        ("F[1..x] a@x", 1, 2, "'[' starts one of Spot's X[!], X[n], F[n..m], G[n..m]"),
        ("a@x Until b@x", 1, 6, "Spot's lexer reads 'Until' as 'U ntil'"),
        ("FGb", 1, 3, "reads 'FGb' as 'F G b'"),
        ("G@T1", 1, 1, 'quote an object name that starts with F, G or X: "G@T1"'),
        ('"Glass T1"', 1, 1, 'a quoted atom is "obj@label"'),
        ('F "a@x', 1, 3, "unclosed '\"'"),
        ("/* open\n F a@x", 1, 1, "unclosed comment"),
        ("a@x [ b@x", 1, 5, "did you mean '[]'"),
        ("a@x = b@x", 1, 5, "did you mean '=>' or '<=>'?"),
        ("a@x / b@x", 1, 5, "unexpected character '/'"),
    ],
)
def test_spot_syntax_errors_point_at_the_spot(text, line, column, words):
    err = syntax_error(text)
    assert (err.line, err.column) == (line, column), str(err)
    assert words in str(err)
    caret = str(err).splitlines()[2]
    assert caret.index("^") - 2 == column - 1


def test_unknown_word_lists_spot_spellings():
    message = str(syntax_error("a@x and b@x"))
    for spelling in ("&&", "||", "xor/^", "=>", "<=>", "X[!]", "<>", "[]", "R/V", "W", "M"):
        assert spelling in message


def test_ambiguous_iff_parses_with_parentheses():
    assert parse("(a@x -> b@x) <-> c@x") == Iff(Implies(a, b), c)
    assert parse("a@x -> (b@x <-> c@x)") == Implies(a, Iff(b, c))


def test_false_release_is_refused_like_globally():
    g, r = not_cosafe("G a@x"), not_cosafe("false R a@x")
    tail = "a finite plan cannot witness it"
    assert g[g.index(tail) :] == r[r.index(tail) :]


def test_unknown_fused_object_gets_a_quoting_hint():
    with pytest.raises(UnknownNameError) as info:
        ltl.check_names(parse("F Glass@T1"), ["Glass", "can"], ["T1"], source="s.ltl")
    message = str(info.value)
    assert "unknown object 'lass'" in message
    assert 'quote the atom: "Glass@T1"' in message
    ltl.check_names(parse('F "Glass@T1"'), ["Glass"], ["T1"], source="s.ltl")
    with pytest.raises(UnknownNameError, match=r'R obot@T1 .*quote the atom: "Robot@T1"'):
        ltl.check_names(parse("(F can@T1) Robot@T1"), ["Robot", "can"], ["T1"], source="s")


# --- random formulas: Spot's operators against their canonical expansions ----------------


def expand(f: ltl.Formula) -> ltl.Formula:
    """``f`` without xor, M, R, W, by their definitions (W through R: ``a W b = b R (b | a)``,
    a different route from the NNF's ``!(a W b) = !a M !b``)."""
    if isinstance(f, ltl.Xor):
        return Not(Iff(expand(f.left), expand(f.right)))
    if isinstance(f, ltl.StrongRelease):
        left, right = expand(f.left), expand(f.right)
        return Until(right, And(left, right))
    if isinstance(f, ltl.Release):
        return Not(Until(Not(expand(f.left)), Not(expand(f.right))))
    if isinstance(f, ltl.WeakUntil):
        left, right = expand(f.left), expand(f.right)
        return expand(Release(right, Or(right, left)))
    children = f.children()
    return type(f)(*map(expand, children)) if children else f  # type: ignore[call-arg]


def spot_formulas(names: list[str]) -> st.SearchStrategy[ltl.Formula]:
    """Co-safe formulas that use xor, M and negated R and W on top of the canonical ones."""
    pos = cosafe_formulas(names, max_leaves=5)
    pair = st.tuples(pos, pos)
    return st.recursive(
        pos,
        lambda c: st.one_of(
            st.tuples(c, c).map(lambda p: StrongRelease(*p)),
            st.tuples(c, c).map(lambda p: Not(Release(Not(p[0]), Not(p[1])))),
            st.tuples(c, c).map(lambda p: Not(WeakUntil(Not(p[0]), Not(p[1])))),
            st.tuples(c, c).map(lambda p: And(*p)),
            pair.filter(lambda p: _boolean(p[0]) and _boolean(p[1])).map(lambda p: Xor(*p)),
        ),
        max_leaves=4,
    )


_BOOLEAN = (Atom, ltl.TrueF, ltl.FalseF, Not, And, Or, Iff, Implies, Xor)


def _boolean(f: ltl.Formula) -> bool:
    return all(isinstance(n, _BOOLEAN) for n in f.walk())


# Spot's grammar (parsetl.yy), loosest first: -> <-> (right) < | < xor < & < U R W M (right)
# < unary. Written out here, apart from the printer's table, as the reference.
_BINARY = {
    Iff: ("<->", 1, True),
    Implies: ("->", 1, True),
    Or: ("|", 2, False),
    Xor: ("xor", 3, False),
    And: ("&", 4, False),
    Until: ("U", 5, True),
    Release: ("R", 5, True),
    WeakUntil: ("W", 5, True),
    StrongRelease: ("M", 5, True),
}
_UNARY = {Not: "!", Next: "X", Finally: "F", Globally: "G"}


_ALIASES = {
    "&": ["&", "&&", "/\\"],
    "|": ["|", "||", "\\/", "+"],
    "->": ["->", "=>", "-->"],
    "<->": ["<->", "<=>", "<-->"],
    "xor": ["xor", "^"],
    "!": ["!", "~"],
    "X": ["X", "X[!]", "()"],
    "F": ["F", "<>"],
    "G": ["G", "[]"],
    "R": ["R", "V"],
}


def spot_text(f: ltl.Formula, draw, level: int = 0) -> str:
    """``f`` in randomly chosen Spot spellings, fused where Spot's lexer allows it."""
    if isinstance(f, Atom | ltl.TrueF | ltl.FalseF):
        if isinstance(f, Atom):
            bare = not (f.obj[0] in "FGX" and not f.obj[1:2].isdigit())
            return f.name if bare and draw(st.booleans()) else f'"{f.name}"'
        return draw(st.sampled_from(["true", "1", "TRUE"] if f == TrueF() else ["false", "0"]))
    kind = type(f)
    if kind is Next and isinstance(f.children()[0], Next) and draw(st.booleans()):
        count, inner_f = 0, f
        while isinstance(inner_f, Next):
            count, inner_f = count + 1, inner_f.children()[0]
        spelled = draw(st.sampled_from([f"X[{count}]", f"X[{count}!]", f"X [ {count} ]"]))
        text = f"{spelled} {spot_text(inner_f, draw, 6)}"
    elif kind in _UNARY:
        spelled = draw(st.sampled_from(_ALIASES[_UNARY[kind]]))
        inner = spot_text(f.children()[0], draw, 6)
        fuse = spelled in "FGX" and inner[0].isalpha() and draw(st.booleans())
        text = f"{spelled}{inner}" if fuse else f"{spelled} {inner}"
    else:
        op, own, right_assoc = _BINARY[kind]
        spelled = draw(st.sampled_from(_ALIASES.get(op, [op])))
        left_f, right_f = f.children()
        left = spot_text(left_f, draw, own + 1 if right_assoc else own)
        tight = kind is Implies and isinstance(right_f, Iff)  # 'a -> b <-> c' is refused
        right = spot_text(right_f, draw, own + 1 if not right_assoc or tight else own)
        fuse = (
            spelled in "URVWM"
            and (left.endswith(")") or left.endswith('"') or "@" in left.split()[-1])
            and right[0].isalpha()
            and draw(st.booleans())
        )
        text = f"{left} {spelled}{right}" if fuse else f"{left} {spelled} {right}"
    needs = kind in _BINARY and _BINARY[kind][1] < level
    return f"({text})" if needs or draw(st.integers(0, 9)) == 0 else text


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.data())
def test_random_formulas_in_spot_spelling_parse_back(data):
    names = [*atom_names(3), "G1@y", "Glass@y"]
    formula = data.draw(spot_formulas(names))
    text = spot_text(formula, data.draw)
    assert parse(text) == formula, text


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.data())
def test_spot_operators_match_their_definitions(data):
    names = atom_names(data.draw(st.integers(2, 3)))
    formula = data.draw(spot_formulas(names))
    canonical = expand(formula)
    dfa = build_dfa(formula)
    assert table(dfa) == table(build_dfa(canonical)), (str(formula), str(canonical))
    for word in data.draw(st.lists(words(names, max_len=6), min_size=1, max_size=5)):
        expected = evaluate(canonical, word)
        assert evaluate(formula, word) == expected, (str(formula), word)
        assert dfa.accepts(word) == expected, (str(formula), word)
