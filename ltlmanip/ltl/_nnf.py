"""Negation normal form and the syntactic co-safety check.

The NNF pushes ``!`` down to atoms with the usual dualities (``!(a & b)`` =
``!a | !b``, ``!G a`` = ``F !a``, ``!X a`` = ``X !a``: next is self-dual on
the infinite words a plan's world goes on producing; ``!(a R b)`` = ``!a U
!b``, ``!(a W b)`` = ``!a M !b``). ``->``, ``<->`` and ``xor`` are expanded.
A formula is co-safe when its NNF contains only atoms, negated atoms,
``true``, ``false``, ``&``, ``|``, ``X``, ``F``, ``U`` and ``M``: no ``G``,
no release (``R``, ``!(a U b)``) and no weak until (``W``, ``!(a M b)``).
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
    Release,
    StrongRelease,
    TrueF,
    Until,
    WeakUntil,
    Xor,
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
        "&, |, X, F, U and M are accepted (after Spot's trivial identities such as "
        "'G true' = true, 'true R ψ' = ψ)"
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
    if isinstance(f, Iff | Xor):
        pos_l, pos_r = _nnf(f.left, False, source), _nnf(f.right, False, source)
        neg_l, neg_r = _nnf(f.left, True, source), _nnf(f.right, True, source)
        if neg == isinstance(f, Iff):
            return Or(And(pos_l, neg_r), And(neg_l, pos_r))
        return Or(And(pos_l, pos_r), And(neg_l, neg_r))
    if isinstance(f, Next):
        return Next(_nnf(f.operand, neg, source))
    if isinstance(f, Finally):
        if neg:
            return _refuse(f, neg, "'!F φ' means 'G !φ': φ must never hold", source)
        return Finally(_nnf(f.operand, False, source))
    if isinstance(f, Globally):
        if not neg:
            return _refuse(f, neg, "'G φ' requires φ to hold forever", source)
        return Finally(_nnf(f.operand, True, source))
    if isinstance(f, Until):
        if neg:
            meaning = "'!(φ U ψ)' is a release: ψ may never hold or φ must fail first"
            return _refuse(f, neg, meaning, source)
        return Until(_nnf(f.left, False, source), _nnf(f.right, False, source))
    return _release_family(f, neg, source)


def _release_family(f: Formula, neg: bool, source: str) -> Formula:
    """R, W and M: co-safe exactly where they become ``U`` or ``M`` in the NNF."""
    if isinstance(f, StrongRelease):
        if neg:
            meaning = "'!(φ M ψ)' is '!φ W !ψ', a weak until: it holds too if φ never holds"
            return _refuse(f, neg, meaning, source)
        return StrongRelease(_nnf(f.left, False, source), _nnf(f.right, False, source))
    if isinstance(f, Release):
        if not neg:
            return _refuse(f, neg, _release_meaning(f), source)
        return Until(_nnf(f.left, True, source), _nnf(f.right, True, source))
    if isinstance(f, WeakUntil):
        if not neg:
            return _refuse(f, neg, _weak_until_meaning(f), source)
        return StrongRelease(_nnf(f.left, True, source), _nnf(f.right, True, source))
    raise TypeError(f"not a formula node: {f!r}")


def _refuse(f: Formula, neg: bool, meaning: str, source: str) -> Formula:
    """The NNF of ``f`` if one of Spot's trivial identities makes it co-safe, else raise."""
    hit = _trivial(f, neg, source)
    if hit is None:
        raise _reject(f, neg, meaning, source)
    return hit


def _const(f: Formula) -> bool | None:
    """The value of a constant, possibly negated (``!true``), else None."""
    flip = False
    while isinstance(f, Not):
        f, flip = f.operand, not flip
    return (isinstance(f, TrueF) != flip) if isinstance(f, TrueF | FalseF) else None


def _constant(value: bool) -> Formula:
    return TrueF() if value else FalseF()


def _trivial(f: Formula, neg: bool, source: str) -> Formula | None:
    """Spot's trivial identities (applied whenever Spot builds a formula) for an operator
    in a position the check refuses: ``G true`` = true, ``true R ψ`` = ψ, ``φ W true`` =
    true, ...; the NNF of ``f`` (negated if ``neg``), or None if none applies."""
    if isinstance(f, Globally | Finally):  # G c = c, F c = c
        c = _const(f.operand)
        return None if c is None else _constant(c != neg)
    if not isinstance(f, Until | Release | WeakUntil | StrongRelease):
        return None
    left, right, same = _const(f.left), _const(f.right), f.left == f.right
    if isinstance(f, Until | Release):  # φ U c = φ R c = c; φ U φ = φ R φ = φ
        if right is not None:
            return _constant(right != neg)
        unit = isinstance(f, Release)  # false U ψ = ψ, true R ψ = ψ
        if left is unit or same:
            return _nnf(f.right, neg, source)
    elif isinstance(f, WeakUntil):  # φ W true = true W ψ = true; false W ψ = ψ
        if right is True or left is True:
            return _constant(not neg)
        if left is False or same:
            return _nnf(f.right, neg, source)
    else:  # φ M false = false M ψ = false; true M ψ = ψ
        if right is False or left is False:
            return _constant(neg)
        if left is True or same:
            return _nnf(f.right, neg, source)
    return None


def _release_meaning(f: Release) -> str:
    if isinstance(f.left, FalseF):
        return "'false R ψ' is 'G ψ': ψ must hold forever"
    return "'φ R ψ' is a release: ψ may have to hold forever, as φ may never hold"


def _weak_until_meaning(f: WeakUntil) -> str:
    if isinstance(f.right, FalseF):
        return "'φ W false' is 'G φ': φ must hold forever"
    return "'φ W ψ' is '(φ U ψ) | G φ', a weak until: φ may hold forever and ψ never"
