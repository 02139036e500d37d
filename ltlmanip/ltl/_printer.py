"""Print formulas in the spec language with as few parentheses as parsing needs.

``parse(to_text(f)) == f`` for every formula ``f``: precedence and
associativity here mirror :mod:`ltlmanip.ltl._parser` (Spot's). Our own
spellings are printed (``&``, ``G``, ``X``); an atom whose object starts with
F, G or X (not followed by a digit) is quoted, ``"Glass@T1"``, since Spot's
reading of ``Glass@T1`` is ``G lass@T1``.
"""

from __future__ import annotations

from ltlmanip.ltl._ast import (
    And,
    Atom,
    FalseF,
    Finally,
    Formula,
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
    _Binary,
    _Unary,
)
from ltlmanip.ltl._lexer import _starts_unary

# Binding strength, loosest first; unary operators and atoms bind tightest.
LEVEL_IMPLIES, LEVEL_OR, LEVEL_XOR, LEVEL_AND, LEVEL_UNTIL, LEVEL_UNARY = range(1, 7)

BINARY: dict[type, tuple[str, int, bool]] = {
    Iff: ("<->", LEVEL_IMPLIES, True),
    Implies: ("->", LEVEL_IMPLIES, True),
    Or: ("|", LEVEL_OR, False),
    Xor: ("xor", LEVEL_XOR, False),
    And: ("&", LEVEL_AND, False),
    Until: ("U", LEVEL_UNTIL, True),
    Release: ("R", LEVEL_UNTIL, True),
    WeakUntil: ("W", LEVEL_UNTIL, True),
    StrongRelease: ("M", LEVEL_UNTIL, True),
}
"""Node type -> (operator, level, right-associative)."""

UNARY: dict[type, str] = {Not: "!", Next: "X ", Finally: "F ", Globally: "G "}


def atom_text(atom: Atom) -> str:
    """``obj@label``, quoted where Spot's lexer would read the object's first letter as F/G/X."""
    return f'"{atom.name}"' if _starts_unary(atom.obj) else atom.name


def to_text(formula: Formula, level: int = 0) -> str:
    """The formula as spec-language text; parenthesised if it binds looser than ``level``.

    Written with an explicit stack of pieces still to print (text, or a node and the
    level its context needs), so nesting depth is not limited by Python's recursion.
    """
    out: list[str] = []
    stack: list[str | tuple[Formula, int]] = [(formula, level)]
    while stack:
        item = stack.pop()
        if isinstance(item, str):
            out.append(item)
            continue
        node, need = item
        if isinstance(node, Atom):
            out.append(atom_text(node))
        elif isinstance(node, TrueF):
            out.append("true")
        elif isinstance(node, FalseF):
            out.append("false")
        elif isinstance(node, _Unary) and type(node) in UNARY:
            stack.append((node.operand, LEVEL_UNARY))
            out.append(UNARY[type(node)])
        elif isinstance(node, _Binary) and type(node) in BINARY:
            kind = type(node)
            op, own, right_assoc = BINARY[kind]
            # 'a -> b <-> c' does not parse (ambiguous): an iff right of an implies is bracketed.
            iff_under_implies = kind is Implies and isinstance(node.right, Iff)
            right = own + 1 if not right_assoc or iff_under_implies else own
            bracket = own < need
            if bracket:
                stack.append(")")
            stack += [(node.right, right), f" {op} ", (node.left, own + 1 if right_assoc else own)]
            if bracket:
                out.append("(")
        else:
            raise TypeError(f"not a formula node: {node!r}")
    return "".join(out)
