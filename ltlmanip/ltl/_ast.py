"""Formulas of the spec language as frozen dataclasses.

Binary operators are binary nodes (``a & b & c`` is ``And(And(a, b), c)``),
so printing and re-parsing gives back the same tree. Every node may carry the
``span`` (line, column) where the parser found it; spans never take part in
equality or hashing.

Nothing here recurses in Python: equality, hashing, :meth:`Formula.walk` and
:func:`postorder` use explicit stacks (a hash is computed once per node and
cached), so a formula nested tens of thousands deep, as programs write them,
is handled like a small one.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import FrozenInstanceError, dataclass, field
from typing import TypeVar

Span = tuple[int, int] | None
"""1-based (line, column) of a node in its source text, or None if built in code."""

_F = TypeVar("_F", bound="Formula")


def _refuse_setattr(self: object, name: str, value: object) -> None:
    raise FrozenInstanceError(f"cannot assign to field {name!r}")


def _refuse_delattr(self: object, name: str) -> None:
    raise FrozenInstanceError(f"cannot delete field {name!r}")


def _adds_no_field(cls: type[_F]) -> type[_F]:
    """For a node kind that adds no field to its dataclass base (``Not`` of ``_Unary``):
    it keeps the base's generated ``__init__``, ``__repr__`` (which names the kind),
    fields and match arguments, and is made as frozen as a dataclass of its own.

    Not ``@dataclass`` again: that would generate the same methods once more at every
    start of the program (this module's own import took 18 ms with the 13 kinds
    decorated, 11 ms without, measured with ``python -X importtime``).
    """
    cls.__setattr__ = _refuse_setattr  # type: ignore[method-assign]
    cls.__delattr__ = _refuse_delattr  # type: ignore[method-assign]
    return cls


@dataclass(frozen=True)
class Formula:
    """Base of every formula node."""

    def __str__(self) -> str:
        from ltlmanip.ltl._printer import to_text

        return to_text(self)

    def children(self) -> tuple[Formula, ...]:
        """Direct subformulas, left to right."""
        return ()

    def _key(self) -> tuple:
        """The node's own fields that take part in equality (not its children)."""
        return ()

    def walk(self) -> Iterator[Formula]:
        """This node and all its subformulas, pre-order (a shared subformula once per use)."""
        stack: list[Formula] = [self]
        while stack:
            node = stack.pop()
            yield node
            stack.extend(reversed(node.children()))

    def __eq__(self, other: object) -> bool:
        if self is other:
            return True
        if type(other) is not type(self):
            return NotImplemented
        assert isinstance(other, Formula)
        if hash(self) != hash(other):
            return False
        stack: list[tuple[Formula, Formula]] = [(self, other)]
        while stack:
            a, b = stack.pop()
            if a is b:
                continue
            if type(a) is not type(b) or a._key() != b._key():
                return False
            stack.extend(zip(a.children(), b.children(), strict=True))
        return True

    def __hash__(self) -> int:
        found = self.__dict__.get("_hash")
        if found is not None:
            return found
        stack: list[Formula] = [self]
        while stack:
            node = stack[-1]
            if "_hash" in node.__dict__:
                stack.pop()
                continue
            todo = [c for c in node.children() if "_hash" not in c.__dict__]
            if todo:
                stack.extend(todo)
                continue
            stack.pop()
            parts = tuple(c.__dict__["_hash"] for c in node.children())
            object.__setattr__(node, "_hash", hash((type(node).__name__, node._key(), parts)))
        return self.__dict__["_hash"]

    def __getstate__(self) -> dict:
        # the cached hash depends on the process's string hashing: never pickle it
        return {k: v for k, v in self.__dict__.items() if k != "_hash"}


@dataclass(frozen=True, eq=False)
class TrueF(Formula):
    """The constant ``true``."""

    span: Span = field(default=None, compare=False, repr=False)


@dataclass(frozen=True, eq=False)
class FalseF(Formula):
    """The constant ``false``."""

    span: Span = field(default=None, compare=False, repr=False)


@dataclass(frozen=True, eq=False)
class Atom(Formula):
    """The proposition ``obj@label``: object ``obj`` rests at a location labelled ``label``."""

    obj: str
    label: str
    span: Span = field(default=None, compare=False, repr=False)

    @property
    def name(self) -> str:
        """The proposition as written: ``obj@label``."""
        return f"{self.obj}@{self.label}"

    def _key(self) -> tuple:
        return (self.obj, self.label)


@dataclass(frozen=True, eq=False)
class _Unary(Formula):
    operand: Formula
    span: Span = field(default=None, compare=False, repr=False)

    def children(self) -> tuple[Formula, ...]:
        return (self.operand,)


@_adds_no_field
class Not(_Unary):
    """``!φ``."""


@_adds_no_field
class Next(_Unary):
    """``X φ`` (strong next: there is a next letter and φ holds from it)."""


@_adds_no_field
class Finally(_Unary):
    """``F φ``: φ holds at some point from now on."""


@_adds_no_field
class Globally(_Unary):
    """``G φ``: φ holds forever (never co-safe unless negated)."""


@dataclass(frozen=True, eq=False)
class _Binary(Formula):
    left: Formula
    right: Formula
    span: Span = field(default=None, compare=False, repr=False)

    def children(self) -> tuple[Formula, ...]:
        return (self.left, self.right)


@_adds_no_field
class And(_Binary):
    """``φ & ψ``."""


@_adds_no_field
class Or(_Binary):
    """``φ | ψ``."""


@_adds_no_field
class Implies(_Binary):
    """``φ -> ψ``."""


@_adds_no_field
class Iff(_Binary):
    """``φ <-> ψ``."""


@_adds_no_field
class Xor(_Binary):
    """``φ xor ψ`` (also ``^``): exactly one of φ and ψ holds."""


@_adds_no_field
class Until(_Binary):
    """``φ U ψ``: ψ holds at some point and φ holds at every point before."""


@_adds_no_field
class StrongRelease(_Binary):
    """``φ M ψ``: φ holds at some point and ψ at every point up to and including it.

    Co-safe: it is ``ψ U (φ & ψ)``.
    """


@_adds_no_field
class Release(_Binary):
    """``φ R ψ`` (also ``V``): ψ holds up to and including the first point where φ
    holds, or forever if φ never does (``!(!φ U !ψ)``; co-safe only when negated)."""


@_adds_no_field
class WeakUntil(_Binary):
    """``φ W ψ``: φ holds until ψ does, or forever (``(φ U ψ) | G φ``; co-safe only
    when negated)."""


def postorder(formula: Formula) -> list[Formula]:
    """Every distinct node (by identity) of ``formula``, each after its children, left to
    right; a subformula shared by several parents (as the NNF of ``<->`` shares) once."""
    out: list[Formula] = []
    seen: set[int] = set()
    stack: list[tuple[Formula, bool]] = [(formula, False)]
    while stack:
        node, done = stack.pop()
        if done:
            out.append(node)
        elif id(node) not in seen:
            seen.add(id(node))
            stack.append((node, True))
            stack.extend((c, False) for c in reversed(node.children()))
    return out


def atoms(formula: Formula) -> frozenset[str]:
    """The propositions (``obj@label`` names) occurring in ``formula``."""
    return frozenset(node.name for node in postorder(formula) if isinstance(node, Atom))


def conjuncts(formula: Formula) -> tuple[Formula, ...]:
    """The operands of ``formula``'s top-level ``&`` nodes, left to right (``formula``
    itself if it is not an ``&``); their conjunction is ``formula``."""
    out: list[Formula] = []
    stack = [formula]
    while stack:
        node = stack.pop()
        if isinstance(node, And):
            stack += (node.right, node.left)
        else:
            out.append(node)
    return tuple(out)
