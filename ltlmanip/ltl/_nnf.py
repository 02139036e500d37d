"""Negation normal form and the syntactic co-safety check.

The NNF pushes ``!`` down to atoms with the usual dualities (``!(a & b)`` =
``!a | !b``, ``!G a`` = ``F !a``, ``!X a`` = ``X !a``: next is self-dual on
the infinite words a plan's world goes on producing; ``!(a R b)`` = ``!a U
!b``, ``!(a W b)`` = ``!a M !b``). ``->``, ``<->`` and ``xor`` are expanded.
A formula is co-safe when its NNF contains only atoms, negated atoms,
``true``, ``false``, ``&``, ``|``, ``X``, ``F``, ``U`` and ``M``: no ``G``,
no release (``R``, ``!(a U b)``) and no weak until (``W``, ``!(a M b)``).
The rewriting runs on an explicit stack (:mod:`._fold`), so nesting depth
is not limited by Python's recursion limit.
"""

from __future__ import annotations

from collections.abc import Callable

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
from ltlmanip.ltl._fold import fold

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
    return fold((formula, False), _key, lambda item: _split(item[0], item[1], source))


Item = tuple[Formula, bool]
"""(subformula, whether it stands under an odd number of negations)."""
Combine = Callable[[list[Formula]], Formula]


def _key(item: Item) -> tuple[int, bool]:
    return id(item[0]), item[1]


def _first(parts: list[Formula]) -> Formula:
    return parts[0]


def _const_split(value: Formula) -> tuple[tuple[Item, ...], Combine]:
    return (), lambda _: value


def _split(f: Formula, neg: bool, source: str) -> tuple[tuple[Item, ...], Combine]:
    """One step of the NNF: the (subformula, polarity) items ``f`` needs, and how to join
    their NNFs (the explicit-stack form of the textbook recursion; see :mod:`._fold`)."""
    if isinstance(f, TrueF | FalseF):
        return _const_split(FalseF() if isinstance(f, TrueF) == neg else TrueF())
    if isinstance(f, Atom):
        return _const_split(Not(Atom(f.obj, f.label)) if neg else Atom(f.obj, f.label))
    if isinstance(f, Not):
        return ((f.operand, not neg),), _first
    if isinstance(f, And | Or):
        op = Or if isinstance(f, And) == neg else And
        return ((f.left, neg), (f.right, neg)), lambda p: op(p[0], p[1])
    if isinstance(f, Implies):
        if neg:
            return ((f.left, False), (f.right, True)), lambda p: And(p[0], p[1])
        return ((f.left, True), (f.right, False)), lambda p: Or(p[0], p[1])
    if isinstance(f, Iff | Xor):
        items = ((f.left, False), (f.right, False), (f.left, True), (f.right, True))
        if neg == isinstance(f, Iff):  # pos_l, pos_r, neg_l, neg_r
            return items, lambda p: Or(And(p[0], p[3]), And(p[2], p[1]))
        return items, lambda p: Or(And(p[0], p[1]), And(p[2], p[3]))
    if isinstance(f, Next):
        return ((f.operand, neg),), lambda p: Next(p[0])
    if isinstance(f, Finally):
        if neg:
            return _refuse(f, neg, "'!F φ' means 'G !φ': φ must never hold", source)
        return ((f.operand, False),), lambda p: Finally(p[0])
    if isinstance(f, Globally):
        if not neg:
            return _refuse(f, neg, "'G φ' requires φ to hold forever", source)
        return ((f.operand, True),), lambda p: Finally(p[0])
    if isinstance(f, Until):
        if neg:
            meaning = "'!(φ U ψ)' is a release: ψ may never hold or φ must fail first"
            return _refuse(f, neg, meaning, source)
        return ((f.left, False), (f.right, False)), lambda p: Until(p[0], p[1])
    return _release_family(f, neg, source)


def _release_family(f: Formula, neg: bool, source: str) -> tuple[tuple[Item, ...], Combine]:
    """R, W and M: co-safe exactly where they become ``U`` or ``M`` in the NNF."""
    if isinstance(f, StrongRelease):
        if neg:
            meaning = "'!(φ M ψ)' is '!φ W !ψ', a weak until: it holds too if φ never holds"
            return _refuse(f, neg, meaning, source)
        return ((f.left, False), (f.right, False)), lambda p: StrongRelease(p[0], p[1])
    if isinstance(f, Release):
        if not neg:
            return _refuse(f, neg, _release_meaning(f), source)
        return ((f.left, True), (f.right, True)), lambda p: Until(p[0], p[1])
    if isinstance(f, WeakUntil):
        if not neg:
            return _refuse(f, neg, _weak_until_meaning(f), source)
        return ((f.left, True), (f.right, True)), lambda p: StrongRelease(p[0], p[1])
    raise TypeError(f"not a formula node: {f!r}")


def _refuse(f: Formula, neg: bool, meaning: str, source: str) -> tuple[tuple[Item, ...], Combine]:
    """The NNF step of ``f`` if one of Spot's trivial identities makes it co-safe, else raise."""
    hit = _trivial(f, neg)
    if hit is None:
        raise _reject(f, neg, meaning, source)
    if isinstance(hit, Formula):
        return _const_split(hit)
    return (hit,), _first


def _const(f: Formula) -> bool | None:
    """The value of a constant, possibly negated (``!true``), else None."""
    flip = False
    while isinstance(f, Not):
        f, flip = f.operand, not flip
    return (isinstance(f, TrueF) != flip) if isinstance(f, TrueF | FalseF) else None


def _constant(value: bool) -> Formula:
    return TrueF() if value else FalseF()


def _trivial(f: Formula, neg: bool) -> Formula | Item | None:
    """Spot's trivial identities (applied whenever Spot builds a formula) for an operator
    in a position the check refuses: ``G true`` = true, ``true R ψ`` = ψ, ``φ W true`` =
    true, ...; the NNF of ``f`` (negated if ``neg``) as a constant, or the item whose NNF
    it is, or None if none applies."""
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
            return (f.right, neg)
    elif isinstance(f, WeakUntil):  # φ W true = true W ψ = true; false W ψ = ψ
        if right is True or left is True:
            return _constant(not neg)
        if left is False or same:
            return (f.right, neg)
    else:  # φ M false = false M ψ = false; true M ψ = ψ
        if right is False or left is False:
            return _constant(neg)
        if left is True or same:
            return (f.right, neg)
    return None


def _release_meaning(f: Release) -> str:
    if isinstance(f.left, FalseF):
        return "'false R ψ' is 'G ψ': ψ must hold forever"
    return "'φ R ψ' is a release: ψ may have to hold forever, as φ may never hold"


def _weak_until_meaning(f: WeakUntil) -> str:
    if isinstance(f.right, FalseF):
        return "'φ W false' is 'G φ': φ must hold forever"
    return "'φ W ψ' is '(φ U ψ) | G φ', a weak until: φ may hold forever and ψ never"
