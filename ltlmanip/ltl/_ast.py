"""Formulas of the spec language as frozen dataclasses.

Binary operators are binary nodes (``a & b & c`` is ``And(And(a, b), c)``),
so printing and re-parsing gives back the same tree. Every node may carry the
``span`` (line, column) where the parser found it; spans never take part in
equality or hashing.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field

Span = tuple[int, int] | None
"""1-based (line, column) of a node in its source text, or None if built in code."""


@dataclass(frozen=True)
class Formula:
    """Base of every formula node."""

    def __str__(self) -> str:
        from ltlmanip.ltl._printer import to_text

        return to_text(self)

    def children(self) -> tuple[Formula, ...]:
        """Direct subformulas, left to right."""
        return ()

    def walk(self) -> Iterator[Formula]:
        """This node and all its subformulas, pre-order."""
        yield self
        for child in self.children():
            yield from child.walk()


@dataclass(frozen=True)
class TrueF(Formula):
    """The constant ``true``."""

    span: Span = field(default=None, compare=False, repr=False)


@dataclass(frozen=True)
class FalseF(Formula):
    """The constant ``false``."""

    span: Span = field(default=None, compare=False, repr=False)


@dataclass(frozen=True)
class Atom(Formula):
    """The proposition ``obj@label``: object ``obj`` rests at a location labelled ``label``."""

    obj: str
    label: str
    span: Span = field(default=None, compare=False, repr=False)

    @property
    def name(self) -> str:
        """The proposition as written: ``obj@label``."""
        return f"{self.obj}@{self.label}"


@dataclass(frozen=True)
class _Unary(Formula):
    operand: Formula
    span: Span = field(default=None, compare=False, repr=False)

    def children(self) -> tuple[Formula, ...]:
        return (self.operand,)


@dataclass(frozen=True)
class Not(_Unary):
    """``!φ``."""


@dataclass(frozen=True)
class Next(_Unary):
    """``X φ`` (strong next: there is a next letter and φ holds from it)."""


@dataclass(frozen=True)
class Finally(_Unary):
    """``F φ``: φ holds at some point from now on."""


@dataclass(frozen=True)
class Globally(_Unary):
    """``G φ``: φ holds forever (never co-safe unless negated)."""


@dataclass(frozen=True)
class _Binary(Formula):
    left: Formula
    right: Formula
    span: Span = field(default=None, compare=False, repr=False)

    def children(self) -> tuple[Formula, ...]:
        return (self.left, self.right)


@dataclass(frozen=True)
class And(_Binary):
    """``φ & ψ``."""


@dataclass(frozen=True)
class Or(_Binary):
    """``φ | ψ``."""


@dataclass(frozen=True)
class Implies(_Binary):
    """``φ -> ψ``."""


@dataclass(frozen=True)
class Iff(_Binary):
    """``φ <-> ψ``."""


@dataclass(frozen=True)
class Xor(_Binary):
    """``φ xor ψ`` (also ``^``): exactly one of φ and ψ holds."""


@dataclass(frozen=True)
class Until(_Binary):
    """``φ U ψ``: ψ holds at some point and φ holds at every point before."""


@dataclass(frozen=True)
class StrongRelease(_Binary):
    """``φ M ψ``: φ holds at some point and ψ at every point up to and including it.

    Co-safe: it is ``ψ U (φ & ψ)``.
    """


@dataclass(frozen=True)
class Release(_Binary):
    """``φ R ψ`` (also ``V``): ψ holds up to and including the first point where φ
    holds, or forever if φ never does (``!(!φ U !ψ)``; co-safe only when negated)."""


@dataclass(frozen=True)
class WeakUntil(_Binary):
    """``φ W ψ``: φ holds until ψ does, or forever (``(φ U ψ) | G φ``; co-safe only
    when negated)."""


def atoms(formula: Formula) -> frozenset[str]:
    """The propositions (``obj@label`` names) occurring in ``formula``."""
    return frozenset(node.name for node in formula.walk() if isinstance(node, Atom))
