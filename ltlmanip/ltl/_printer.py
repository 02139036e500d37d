"""Print formulas in the spec language with as few parentheses as parsing needs.

``parse(to_text(f)) == f`` for every formula ``f``: precedence and
associativity here mirror :mod:`ltlmanip.ltl._parser`.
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
    TrueF,
    Until,
)

# Binding strength, loosest first; unary operators and atoms bind tightest.
LEVEL_IFF, LEVEL_IMPLIES, LEVEL_OR, LEVEL_AND, LEVEL_UNTIL, LEVEL_UNARY = range(1, 7)

BINARY: dict[type, tuple[str, int, bool]] = {
    Iff: ("<->", LEVEL_IFF, False),
    Implies: ("->", LEVEL_IMPLIES, True),
    Or: ("|", LEVEL_OR, False),
    And: ("&", LEVEL_AND, False),
    Until: ("U", LEVEL_UNTIL, True),
}
"""Node type -> (operator, level, right-associative)."""

UNARY: dict[type, str] = {Not: "!", Next: "X ", Finally: "F ", Globally: "G "}


def to_text(formula: Formula, level: int = 0) -> str:
    """The formula as spec-language text; parenthesised if it binds looser than ``level``."""
    if isinstance(formula, Atom):
        return formula.name
    if isinstance(formula, TrueF):
        return "true"
    if isinstance(formula, FalseF):
        return "false"
    kind = type(formula)
    if kind in UNARY:
        return UNARY[kind] + to_text(formula.operand, LEVEL_UNARY)
    if kind in BINARY:
        op, own, right_assoc = BINARY[kind]
        left = to_text(formula.left, own + 1 if right_assoc else own)
        right = to_text(formula.right, own if right_assoc else own + 1)
        text = f"{left} {op} {right}"
        return f"({text})" if own < level else text
    raise TypeError(f"not a formula node: {formula!r}")
