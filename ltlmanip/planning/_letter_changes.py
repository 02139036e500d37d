"""The least number of letter changes from a product node to acceptance (joint heuristic).

A letter changes only by a grasp or place of object i at a location l whose
mask ``masks[i][l]`` is non-zero, and the joint abstraction allows one such
change per step: a change turns i's bits from a pattern to 0 (grasp) or from
0 to one of the patterns i has somewhere (place). :class:`LetterChanges` walks
that relaxation over pairs (DFA state, letter), every other step being a
stutter (the DFA reads the same letter again), and counts the changes on a
cheapest path to an accepting state. It needs only ``step_mask``, so it
works for lazily stepped DFAs too.
"""

from __future__ import annotations

import math
from collections import deque

from ltlmanip.abstraction import SearchGraph
from ltlmanip.planning._product import SteppableDfa

LETTER_NODES = 200_000
"""Pairs (DFA state, letter) past which the count is given up (then it bounds nothing)."""


class LetterChanges:
    """Changes of letter needed from (DFA state after reading letter L, L) to acceptance."""

    def __init__(self, graph: SearchGraph, dfa: SteppableDfa, limit: int = LETTER_NODES):
        lay = graph.layout
        owner = {name: i for i, name in enumerate(lay.object_names)}
        bits = [0] * len(lay.object_names)
        for b, prop in enumerate(graph.propositions):
            bits[owner[prop.partition("@")[0]]] |= 1 << b
        self._bits = [b for b in bits if b]
        self._patterns = [
            sorted({m for m in row if m}) for row, b in zip(lay.masks, bits, strict=True) if b
        ]
        self._dfa = dfa
        self.distance: dict[tuple[int, int], float] | None = None
        """(DFA state, letter) -> least changes to acceptance (inf: none), for every pair
        reachable from the start; None when there were more than ``limit``."""
        start = graph.letter(graph.start())
        self._build(dfa.step_mask(dfa.initial, start), start, limit)

    def __call__(self, state: int, letter: int) -> float:
        """Least letter changes from (state, letter); 0 when unknown (past the limit)."""
        if self.distance is None:
            return 0.0
        return self.distance.get((state, letter), 0.0)

    def _changes(self, letter: int) -> list[int]:
        """Letters one grasp or place away from ``letter``."""
        out = []
        for b, patterns in zip(self._bits, self._patterns, strict=True):
            if letter & b:
                out.append(letter & ~b)
            else:
                out.extend(letter | p for p in patterns)
        return out

    def _build(self, state: int, letter: int, limit: int) -> None:
        dfa = self._dfa
        back: dict[tuple[int, int], list[tuple[tuple[int, int], int]]] = {(state, letter): []}
        queue = deque([(state, letter)])
        while queue:
            node = queue.popleft()
            q, lt = node
            if dfa.is_accepting(q):
                continue
            for nxt, cost in [(lt, 0), *((c, 1) for c in self._changes(lt))]:
                q2 = dfa.step_mask(q, nxt)
                if dfa.is_rejecting(q2):
                    continue
                key = (q2, nxt)
                if key not in back:
                    if len(back) >= limit:
                        return
                    back[key] = []
                    queue.append(key)
                back[key].append((node, cost))
        dist = {key: math.inf for key in back}
        todo: deque[tuple[int, int]] = deque()
        for key in back:
            if dfa.is_accepting(key[0]):
                dist[key] = 0.0
                todo.append(key)
        while todo:  # 0-1 breadth-first search backwards from the accepting pairs
            node = todo.popleft()
            for prev, cost in back[node]:
                if dist[node] + cost < dist[prev]:
                    dist[prev] = dist[node] + cost
                    (todo.appendleft if cost == 0 else todo.append)(prev)
        self.distance = dist
