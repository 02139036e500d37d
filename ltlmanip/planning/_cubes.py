"""A guarded DFA's cubes as per-object needs, and bottleneck paths over them to acceptance.

A proposition ``obj@label`` depends on one object only, so a guard cube
(conjunction of literals) splits into one :class:`Need` per object it
mentions: the locations whose letter bits satisfy the cube on that object's
bits, and whether being held (no bits) does. The per-object bounds of one
robot (``_objects.py``) and of several (``_joint_bound.py``) both read
these, and both take, per object, the least over DFA paths to acceptance of
the largest thing any cube on the path asks (:func:`bottleneck`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Protocol

from ltlmanip.abstraction import SearchGraph

INF = math.inf


class _Cube(Protocol):
    @property
    def pos(self) -> frozenset[str]: ...
    @property
    def neg(self) -> frozenset[str]: ...


class _Transition(Protocol):
    @property
    def src(self) -> int: ...
    @property
    def dst(self) -> int: ...
    @property
    def guard(self) -> Sequence[_Cube]: ...


class GuardedDfa(Protocol):
    """A DFA whose guards are known: what the per-object bounds read (``automaton.Dfa``)."""

    @property
    def propositions(self) -> tuple[str, ...]: ...
    @property
    def initial(self) -> int: ...
    @property
    def transitions(self) -> Sequence[_Transition]: ...
    def is_accepting(self, state: int) -> bool: ...
    def is_rejecting(self, state: int) -> bool: ...


@dataclass(frozen=True)
class Need:
    """What one cube asks of one object."""

    obj: int
    """Object index (scene order)."""
    spots: frozenset[int]
    """Location indices where the object's letter bits satisfy the cube."""
    held_ok: bool
    """Whether the object satisfies the cube while held (the cube has no positive literal
    on it)."""


Needs = tuple[Need, ...]
"""A cube as the needs of the objects it mentions (a cube on no object: ``()``, true)."""
CubeEdge = tuple[int, int, Needs]
"""(source row, target row, needs of the cube) of a DFA transition between two states."""


class NeedTable:
    """Cubes over an abstraction's propositions as per-object needs, memoised per object."""

    def __init__(self, abstraction: SearchGraph):
        layout, propositions = abstraction.layout, abstraction.propositions
        owner = {name: i for i, name in enumerate(layout.object_names)}
        self.bits = [0] * len(layout.object_names)
        """Letter bits of each object's propositions."""
        for b, prop in enumerate(propositions):
            self.bits[owner[prop.partition("@")[0]]] |= 1 << b
        self.index = {p: i for i, p in enumerate(propositions)}
        """Proposition -> its letter bit."""
        self._masks = layout.masks
        self._memo: dict[tuple[int, int, int], Need | None] = {}

    def needs(self, pos: int, neg: int) -> Needs | None:
        """The cube with positive literals ``pos`` and negative ones ``neg`` (letter bit
        masks) as per-object needs; None if some object can satisfy it nowhere."""
        out = []
        for i, bits in enumerate(self.bits):
            p, q = pos & bits, neg & bits
            if not p and not q:
                continue
            key = (i, p, q)
            if key not in self._memo:
                spots = frozenset(
                    loc for loc, m in enumerate(self._masks[i]) if m & p == p and not m & q
                )
                ok = not p
                self._memo[key] = Need(i, spots, ok) if spots or ok else None
            need = self._memo[key]
            if need is None:
                return None
            out.append(need)
        return tuple(out)


class CubeNeeds:
    """The cubes of a guarded DFA's transitions as per-object needs over an abstraction's
    objects and locations."""

    def __init__(self, abstraction: SearchGraph, dfa: GuardedDfa):
        self.dfa = dfa
        self._table = NeedTable(abstraction)
        self.bits = self._table.bits
        """Letter bits of each object's propositions."""
        self._index = {p: i for i, p in enumerate(dfa.propositions)}
        self.cubes: dict[int, list[tuple[Needs, int]]] = {}
        """DFA state -> (needs, target) of each satisfiable cube of its transitions."""
        for t in dfa.transitions:
            for cube in t.guard:
                needs = self.needs(cube)
                if needs is not None:
                    self.cubes.setdefault(t.src, []).append((needs, t.dst))

    def needs(self, cube: _Cube) -> Needs | None:
        """The cube as per-object needs; None if some object can satisfy it nowhere."""
        pos = sum(1 << self._index[p] for p in cube.pos)
        neg = sum(1 << self._index[p] for p in cube.neg)
        return self._table.needs(pos, neg)

    def graph(self) -> tuple[dict[int, int], list[CubeEdge]]:
        """DFA states reachable from the initial one over satisfiable cubes, never through
        the rejecting sink (state -> row, initial first), and the cube edges between two
        different states."""
        dfa = self.dfa
        states = [dfa.initial]
        index = {dfa.initial: 0}
        edges: list[CubeEdge] = []
        i = 0
        while i < len(states):
            for needs, dst in self.cubes.get(states[i], ()):
                if dst == states[i] or dfa.is_rejecting(dst):
                    continue
                if dst not in index:
                    index[dst] = len(states)
                    states.append(dst)
                edges.append((i, index[dst], needs))
            i += 1
        return index, edges


Row = tuple
"""One object's values of one quantity, per position (floats, or bools for a yes/no one)."""
Asks = Mapping[int, Sequence[Row]]
"""What one edge asks: object -> one row per quantity (an object left out asks the least)."""


def bottleneck(
    rows: int,
    accepting: Sequence[int],
    edges: Sequence[CubeEdge],
    asks: Sequence[Asks],
    bounds: Sequence[tuple[Row, Row]],
    m: int,
) -> list[list[list[Row]]]:
    """Per quantity, row (DFA state) and object: the least, over paths to an accepting row,
    of the largest value any edge on the path asks (elementwise; the top row where no path
    exists).

    ``asks[e]`` holds, for each object edge ``edges[e]`` names, one row per quantity;
    ``bounds[k]`` is quantity k's (least, top) row: what an object left out asks, and the
    value of no path. A bottleneck Bellman-Ford, edges nearest acceptance first. Rows are
    tuples shared wherever they are equal, so the elementwise max and min run only where
    two paths ask different things of an object (plain Python: no numpy on this path).
    """
    out = [[[top] * m for _ in range(rows)] for _, top in bounds]
    for row in accepting:
        for k, (least, _) in enumerate(bounds):
            out[k][row] = [least] * m
    ops = _RowOps(bounds)
    order = list(zip(edges, asks, strict=True))[::-1]
    for _ in range(rows):
        changed = False
        for (src, dst, _), ask in order:
            for k, values in enumerate(out):
                have, there = values[src], values[dst]
                for i in range(m):
                    through = there[i]
                    asked = ask.get(i)
                    if asked is not None:
                        through = ops.maximum(k, asked[k], through)
                    now = have[i]
                    if now is through:
                        continue
                    new = ops.minimum(k, now, through)
                    if new is not now:
                        have[i] = new
                        changed = True
        if not changed:
            break
    return out


class _RowOps:
    """Elementwise max and min of rows, memoised, keeping a result identical to an argument
    it equals (so :func:`bottleneck` sees "unchanged" by identity)."""

    def __init__(self, bounds: Sequence[tuple[Row, Row]]):
        self.bounds = bounds
        self._memo: dict[tuple[int, int, int, int], tuple[Row, Row, Row]] = {}
        """(quantity, op, id a, id b) -> (a, b, result): a and b kept alive for their ids."""

    def maximum(self, k: int, a: Row, b: Row) -> Row:
        least, top = self.bounds[k]
        return self._apply(k, 0, a, b, max, least, top)

    def minimum(self, k: int, a: Row, b: Row) -> Row:
        least, top = self.bounds[k]
        return self._apply(k, 1, a, b, min, top, least)

    def _apply(self, k: int, op: int, a: Row, b: Row, f, unit: Row, zero: Row) -> Row:
        """``f`` elementwise over ``a`` and ``b``; ``unit`` is the row ``f`` leaves the
        other unchanged for, ``zero`` the row it always gives (the least and the top row
        for max, the other way round for min)."""
        if a is unit or b is zero or a is b:
            return b
        if b is unit or a is zero:
            return a
        key = (k, op, id(a), id(b))
        found = self._memo.get(key)
        if found is None:
            out = tuple(map(f, a, b))
            if out == a:
                out = a
            elif out == b:
                out = b
            found = self._memo[key] = (a, b, out)
        return found[2]
