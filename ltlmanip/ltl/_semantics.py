"""Direct evaluation of the finite-trace semantics on a word, without any automaton.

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

Every operator is monotone under extending the word (by induction: the end
position satisfies a subset of what any letter position does), so some
prefix satisfies the formula iff the whole word does, and :func:`evaluate`
checks the whole word once. It works bottom-up over the NNF's distinct
subformulas, each giving the set of positions where it holds as one int
(bit i = position i), so it costs O(|formula| x |word|) word operations and
no Python recursion: the way to validate a plan of a spec whose DFA is too
large to build.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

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
    postorder,
)
from ltlmanip.ltl._nnf import check_cosafe


def evaluate(formula: Formula, word: Sequence[Iterable[str]]) -> bool:
    """True iff some prefix of ``word`` satisfies the co-safe ``formula`` (see module doc).

    ``word`` is a sequence of letters (the propositions that hold). Raises
    :class:`~ltlmanip.errors.NotCoSafeError` for formulas that are not co-safe.
    """
    return bool(positions(check_cosafe(formula), word) & 1)


def positions(nnf: Formula, word: Sequence[Iterable[str]]) -> int:
    """Bit mask of the positions ``0 … len(word)`` of ``word`` where ``nnf`` (a co-safe
    NNF, as :func:`check_cosafe` returns) holds; bit ``len(word)`` is the end."""
    n = len(word)
    letters = (1 << n) - 1  # positions that carry a letter
    everywhere = (1 << (n + 1)) - 1
    holds: dict[str, int] = {}
    for i, letter in enumerate(word):
        for p in set(letter):
            holds[p] = holds.get(p, 0) | 1 << i
    value: dict[int, int] = {}
    for f in postorder(nnf):
        kids = [value[id(c)] for c in f.children()]
        if isinstance(f, TrueF):
            v = everywhere
        elif isinstance(f, FalseF):
            v = 0
        elif isinstance(f, Atom):
            v = holds.get(f.name, 0)
        elif isinstance(f, Not):
            assert isinstance(f.operand, Atom), "NNF negates atoms only"
            v = letters & ~kids[0]
        elif isinstance(f, And):
            v = kids[0] & kids[1]
        elif isinstance(f, Or):
            v = kids[0] | kids[1]
        elif isinstance(f, Next):
            v = (kids[0] >> 1) & letters
        elif isinstance(f, Finally):  # every position at or before the last one of φ
            v = (1 << kids[0].bit_length()) - 1
        elif isinstance(f, Until | StrongRelease):
            v = _until(kids[0], kids[1], n, isinstance(f, Until))
        else:
            raise TypeError(f"not an NNF co-safe node: {f!r}")
        value[id(f)] = v
    return value[id(nnf)]


def _until(left: int, right: int, n: int, until: bool) -> int:
    """Positions of ``left U right`` (or ``left M right``), scanning back from the end."""
    out, later = 0, False
    for i in range(n, -1, -1):
        a, b = bool(left >> i & 1), bool(right >> i & 1)
        # U: ψ now, or φ now and U next; M: ψ now and (φ now, or M next)
        now = (b or (a and later)) if until else (b and (a or later))
        if now:
            out |= 1 << i
        later = now
    return out
