"""Negation normal form and the syntactic co-safety check.

The NNF pushes ``!`` down to atoms with the usual dualities (``!(a & b)`` =
``!a | !b``, ``!G a`` = ``F !a``, ``!X a`` = ``X !a``: next is self-dual on
the infinite words a plan's world goes on producing). A formula is co-safe
when its NNF contains only atoms, negated atoms, ``true``, ``false``, ``&``,
``|``, ``X``, ``F`` and ``U``: no ``G`` and no release (``!(a U b)``).
"""

from __future__ import annotations

from ltlmanip.errors import NotCoSafeError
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

_WHY = (
    "a finite plan cannot witness it: a co-safe formula must become true after "
    "finitely many steps, but this part can only be violated by a finite run, "
    "never confirmed"
)


def _where(node: Formula, source: str) -> str:
    span = getattr(node, "span", None)
    return f"{source}:{span[0]}:{span[1]}" if span else source


def _reject(node: Formula, neg: bool, meaning: str, source: str) -> NotCoSafeError:
    shown = f"'{Not(node)}' (a negated subformula)" if neg else f"'{node}'"
    return NotCoSafeError(
        f"{_where(node, source)}: {shown} is not co-safe ({meaning}); {_WHY}. "
        "Only formulas whose negation normal form uses atoms, negated atoms, true, false, "
        "&, |, X, F and U are accepted"
    )


def check_cosafe(formula: Formula, *, source: str = "<formula>") -> Formula:
    """Return the NNF of ``formula``; raise :class:`NotCoSafeError` naming the culprit."""
    return _nnf(formula, False, source)


def _nnf(f: Formula, neg: bool, source: str) -> Formula:
    if isinstance(f, TrueF | FalseF):
        return FalseF() if isinstance(f, TrueF) == neg else TrueF()
    if isinstance(f, Atom):
        return Not(Atom(f.obj, f.label)) if neg else Atom(f.obj, f.label)
    if isinstance(f, Not):
        return _nnf(f.operand, not neg, source)
    if isinstance(f, And | Or):
        left, right = _nnf(f.left, neg, source), _nnf(f.right, neg, source)
        return (Or if isinstance(f, And) == neg else And)(left, right)
    if isinstance(f, Implies):
        if neg:
            return And(_nnf(f.left, False, source), _nnf(f.right, True, source))
        return Or(_nnf(f.left, True, source), _nnf(f.right, False, source))
    if isinstance(f, Iff):
        pos_l, pos_r = _nnf(f.left, False, source), _nnf(f.right, False, source)
        neg_l, neg_r = _nnf(f.left, True, source), _nnf(f.right, True, source)
        if neg:
            return Or(And(pos_l, neg_r), And(neg_l, pos_r))
        return Or(And(pos_l, pos_r), And(neg_l, neg_r))
    if isinstance(f, Next):
        return Next(_nnf(f.operand, neg, source))
    if isinstance(f, Finally):
        if neg:
            raise _reject(f, neg, "'!F φ' means 'G !φ': φ must never hold", source)
        return Finally(_nnf(f.operand, False, source))
    if isinstance(f, Globally):
        if not neg:
            raise _reject(f, neg, "'G φ' requires φ to hold forever", source)
        return Finally(_nnf(f.operand, True, source))
    if isinstance(f, Until):
        if neg:
            raise _reject(
                f, neg, "'!(φ U ψ)' is a release: ψ may never hold or φ must fail first", source
            )
        return Until(_nnf(f.left, False, source), _nnf(f.right, False, source))
    raise TypeError(f"not a formula node: {f!r}")
