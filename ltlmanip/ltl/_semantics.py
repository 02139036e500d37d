"""Direct recursive evaluator of the finite-trace semantics (the reference for tests).

For a finite word ``w = w_0 … w_{n-1}`` the positions are ``0 … n``, where
``n`` is the end of the trace (no letter). On the NNF of a co-safe formula:

- ``true`` holds at every position, including the end; ``false`` nowhere;
- ``p`` / ``!p`` hold at ``i < n`` when ``p`` is / is not in ``w_i``;
- ``&``, ``|`` as usual;
- ``X φ`` holds at ``i < n`` when φ holds at ``i + 1`` (strong next);
- ``φ U ψ`` holds at ``i`` when ψ holds at some ``j`` in ``[i, n]`` and φ at
  every position of ``[i, j)``; ``F φ`` is ``true U φ``;
- ``φ M ψ`` holds at ``i`` when φ holds at some ``j`` in ``[i, n]`` and ψ at
  every position of ``[i, j]`` (evaluated directly here; the DFA builds it as
  ``ψ U (φ & ψ)``).

A word *satisfies* a formula when some prefix ``w_0 … w_{k-1}`` (``0 <= k <=
n``) satisfies it at position 0: that prefix is an informative good prefix,
every continuation satisfies the formula. This is exactly the language of the
progression DFA (whose only accepting residual is ``true``).
"""

from __future__ import annotations

from collections.abc import Sequence

from ltlmanip.ltl._ast import (
    And,
    Atom,
    FalseF,
    Finally,
    Formula,
    Next,
    Not,
    Or,
    StrongRelease,
    TrueF,
    Until,
)
from ltlmanip.ltl._nnf import check_cosafe


def evaluate(formula: Formula, word: Sequence[frozenset[str]]) -> bool:
    """True iff some prefix of ``word`` satisfies the co-safe ``formula`` (see module doc).

    Raises :class:`~ltlmanip.errors.NotCoSafeError` for formulas that are not co-safe.
    """
    nnf = check_cosafe(formula)
    return any(_Prefix(word[:k]).holds(nnf, 0) for k in range(len(word) + 1))


class _Prefix:
    def __init__(self, word: Sequence[frozenset[str]]):
        self.word = word
        self.memo: dict[tuple[int, int], bool] = {}

    def holds(self, f: Formula, i: int) -> bool:
        key = (id(f), i)
        if key not in self.memo:
            self.memo[key] = self._holds(f, i)
        return self.memo[key]

    def _holds(self, f: Formula, i: int) -> bool:
        n = len(self.word)
        if isinstance(f, TrueF):
            return True
        if isinstance(f, FalseF):
            return False
        if isinstance(f, Atom):
            return i < n and f.name in self.word[i]
        if isinstance(f, Not):
            assert isinstance(f.operand, Atom), "NNF negates atoms only"
            return i < n and f.operand.name not in self.word[i]
        if isinstance(f, And):
            return self.holds(f.left, i) and self.holds(f.right, i)
        if isinstance(f, Or):
            return self.holds(f.left, i) or self.holds(f.right, i)
        if isinstance(f, Next):
            return i < n and self.holds(f.operand, i + 1)
        if isinstance(f, Finally):
            return any(self.holds(f.operand, j) for j in range(i, n + 1))
        if isinstance(f, Until):
            for j in range(i, n + 1):
                if self.holds(f.right, j):
                    return True
                if not self.holds(f.left, j):
                    return False
            return False
        if isinstance(f, StrongRelease):
            for j in range(i, n + 1):
                if not self.holds(f.right, j):
                    return False
                if self.holds(f.left, j):
                    return True
            return False
        raise TypeError(f"not an NNF co-safe node: {f!r}")
