"""Distances to acceptance, for search heuristics.

``letters_to_accept[q]``: the fewest letters a word must have to lead from
``q`` to an accepting state (0 if ``q`` accepts).

``changes_to_accept[q]``: the fewest *letter changes* on any continuation
from ``q`` that reaches acceptance. A letter change is a position where the
letter differs from the letter before it; the letter before the first one is
the letter ``q`` was entered with, and since that is not known here the value
is the minimum over all of them. So it equals ``B(q) - 1`` where ``B(q)`` is
the fewest *blocks* (maximal runs of one repeated letter, each of length >= 1)
of an accepted continuation, and 0 for accepting states. Repeating the current
letter is free even when it moves the DFA (as ``X`` does). It is a lower bound
on the changes needed from any (q, current letter) pair.

Both are :data:`UNREACHABLE` for states that never accept (the rejecting sink).
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable

UNREACHABLE = 2**31 - 1
"""Distance of states from which no word is accepted."""


def _reverse_bfs(n: int, goals: Iterable[int], edges: Iterable[tuple[int, int]]) -> tuple[int, ...]:
    preds: list[set[int]] = [set() for _ in range(n)]
    for src, dst in edges:
        preds[dst].add(src)
    dist = [UNREACHABLE] * n
    queue: deque[int] = deque()
    for g in goals:
        dist[g] = 0
        queue.append(g)
    while queue:
        q = queue.popleft()
        for p in preds[q]:
            if dist[p] == UNREACHABLE:
                dist[p] = dist[q] + 1
                queue.append(p)
    return tuple(dist)


def letters_to_accept(
    n: int, accepting: frozenset[int], edges: Iterable[tuple[int, int]]
) -> tuple[int, ...]:
    """Shortest accepted continuation length per state (``edges``: (src, dst) pairs)."""
    return _reverse_bfs(n, accepting, edges)


def _same_letter_reach(q: int, cubes: list[list[tuple[int, int, int]]]) -> set[int]:
    """States reachable from ``q`` by repeating one letter one or more times."""
    reach: set[int] = set()
    seen = {(q, 0, 0)}
    stack = [(q, 0, 0)]
    while stack:
        s, pos, neg = stack.pop()
        for cpos, cneg, dst in cubes[s]:
            p, m = pos | cpos, neg | cneg
            if p & m or (dst, p, m) in seen:
                continue
            seen.add((dst, p, m))
            reach.add(dst)
            stack.append((dst, p, m))
    return reach


def changes_to_accept(
    n: int, accepting: frozenset[int], cubes: list[list[tuple[int, int, int]]]
) -> tuple[int, ...]:
    """Fewest letter changes per state (``cubes[q]``: (pos mask, neg mask, dst) of q's guards)."""
    blocks = _reverse_bfs(
        n,
        accepting,
        ((q, r) for q in range(n) if q not in accepting for r in _same_letter_reach(q, cubes)),
    )
    return tuple(b if b == UNREACHABLE else max(b - 1, 0) for b in blocks)
