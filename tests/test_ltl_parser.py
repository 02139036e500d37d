"""Parser: precedence, associativity, comments, positions and every syntax error."""

from __future__ import annotations

import pytest
from _ltl_errors import syntax_error

from ltlmanip.errors import InputError, SpecSyntaxError
from ltlmanip.ltl import (
    And,
    Atom,
    FalseF,
    Finally,
    Globally,
    Iff,
    Implies,
    Next,
    Not,
    Or,
    TrueF,
    Until,
    parse,
    parse_file,
)

a, b, c, d = (Atom(o, "x") for o in "abcd")


@pytest.mark.parametrize(
    ("text", "tree"),
    [
        ("a@x & b@x", And(a, b)),
        ("a@x | b@x & c@x", Or(a, And(b, c))),
        ("a@x & b@x | c@x", Or(And(a, b), c)),
        ("a@x -> b@x | c@x", Implies(a, Or(b, c))),
        ("a@x <-> b@x -> c@x", Iff(a, Implies(b, c))),
        ("a@x U b@x & c@x", And(Until(a, b), c)),
        ("!a@x U b@x", Until(Not(a), b)),
        ("F a@x U b@x", Until(Finally(a), b)),
        ("X F G !a@x", Next(Finally(Globally(Not(a))))),
        ("a@x & b@x & c@x", And(And(a, b), c)),
        ("a@x | b@x | c@x", Or(Or(a, b), c)),
        ("a@x -> b@x -> c@x", Implies(a, Implies(b, c))),
        ("a@x U b@x U c@x", Until(a, Until(b, c))),
        ("a@x <-> b@x <-> c@x", Iff(a, Iff(b, c))),
        ("F (a@x & b@x)", Finally(And(a, b))),
        ("!(a@x)", Not(a)),
        ("true & !false", And(TrueF(), Not(FalseF()))),
        ("((a@x))", a),
        ('"X@x"', Atom("X", "x")),
        ('F "F@G"', Finally(Atom("F", "G"))),
        ("F1@x", Atom("F1", "x")),
        ("obj_1@Label9", Atom("obj_1", "Label9")),
    ],
)
def test_precedence_and_associativity(text, tree):
    assert parse(text) == tree


def test_comments_and_free_whitespace():
    text = "# serve both\nF (a@x   # first\n\t& F b@x)\n# done\n"
    assert parse(text) == Finally(And(a, Finally(b)))


def test_spans_point_at_tokens():
    f = parse("\n  F a@x")
    assert f.span == (2, 3)
    assert f.operand.span == (2, 5)


@pytest.mark.parametrize(
    ("text", "line", "column", "words"),
    [
        ("F (a@x &", 1, 9, "expected a formula after '&', found the end of the input"),
        ("", 1, 1, "empty spec"),
        ("# only a comment\n", 2, 1, "empty spec"),
        ("a@x & $", 1, 7, "unexpected character '$'"),
        ("a@x - b@x", 1, 5, "did you mean '->'"),
        ("a@x < b@x", 1, 5, "did you mean '<->'"),
        ("Fa@x & Gb", 1, 9, "'b' is neither an atom nor an operator (Spot's lexer reads"),
        ("F@x", 1, 1, 'quote an object name that starts with F, G or X: "F@x"'),
        ("a", 1, 1, "atoms are written obj@label"),
        ("a@", 1, 3, "expected a label after 'a@'"),
        ("@x", 1, 1, "expected an object name before '@'"),
        ("(a@x & b@x", 1, 11, "expected ')' to close the '(' at line 1, column 1"),
        ("a@x)", 1, 4, "unmatched ')'"),
        ("a@x b@x", 1, 5, "unexpected 'b@x' after a complete formula"),
        ("F\n  & a@x", 2, 3, "expected a formula after 'F', found '&'"),
        ("a@x U", 1, 6, "expected a formula after 'U'"),
    ],
)
def test_syntax_errors(text, line, column, words):
    err = syntax_error(text)
    assert (err.line, err.column) == (line, column)
    assert words in str(err)
    assert str(err).startswith(f"t.ltl:{line}:{column}: ")


def test_error_shows_line_and_caret():
    err = syntax_error("F a@x &\n  (b@x | )\n")
    shown, caret = str(err).splitlines()[1:3]
    assert shown == "    (b@x | )"
    assert caret.index("^") == shown.index(")")


def test_parse_file(tmp_path):
    spec = tmp_path / "s.ltl"
    spec.write_text("# comment\nF a@x & # tail\n  F b@x\n")
    assert parse_file(spec) == And(Finally(a), Finally(b))
    spec.write_text("# comment\nF a@x &\n")
    with pytest.raises(SpecSyntaxError, match=rf"{spec}:3:1: expected a formula"):
        parse_file(spec)


def test_parse_file_missing(tmp_path):
    with pytest.raises(InputError, match="spec file not found"):
        parse_file(tmp_path / "nope.ltl")


def test_deep_and_wide_formulas_parse_print_compare_and_hash():
    """No Python recursion anywhere: 10,000 nested operators or parentheses, 10,000 conjuncts."""
    from ltlmanip import ltl

    deep = parse("F(" * 10_000 + "a@x" + ")" * 10_000)
    node, depth = deep, 0
    while isinstance(node, ltl.Finally):
        node, depth = node.operand, depth + 1
    assert depth == 10_000 and node == ltl.Atom("a", "x")
    assert parse(str(deep)) == deep and hash(parse(str(deep))) == hash(deep)
    assert parse("(" * 10_000 + "a@x" + ")" * 10_000) == ltl.Atom("a", "x")
    wide = parse(" & ".join(f"F a{i}@x" for i in range(10_000)))
    assert isinstance(wide, ltl.And) and len(ltl.atoms(wide)) == 10_000
    assert parse(str(wide)) == wide and wide != parse(str(wide).replace("a9999", "b"))
    assert ltl.check_cosafe(parse("!" * 10_001 + "a@x")) == ltl.Not(ltl.Atom("a", "x"))
    negated = ltl.check_cosafe(ltl.Not(ltl.Globally(ltl.Not(deep))))
    assert negated == ltl.Finally(deep)


def test_a_spec_file_that_is_not_utf8_names_the_byte_and_line(tmp_path):
    spec = tmp_path / "bad.ltl"
    spec.write_bytes(b"# latin-1\nF caf\xe9@x\n")
    where = r"byte 0xe9 on line 2 \(offset 15\) is not UTF-8 text"
    with pytest.raises(InputError, match=rf"bad.ltl: {where}; a spec is a text file in UTF-8"):
        parse_file(spec)
