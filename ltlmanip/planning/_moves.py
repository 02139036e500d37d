"""The robot's move costs as the per-object bounds see them, and the bound they share.

A proposition ``obj@label`` depends on one object only, so what a spec
still asks of the world splits into one row per object: the least hold
moves that carry it from each position to where the spec wants it, and
whether it must leave each location at least once. :class:`MoveCosts`
holds the move graph's all-pairs distances under the current weights;
:func:`object_bound` turns one node's rows into the bound (the formula and
its proof in ``docs/search.md``, "The bound"). Two models build the rows:
:class:`~ltlmanip.planning._objects.ObjectModel` from the minimal DFA's
guards, :class:`~ltlmanip.planning._residual.ResidualBound` from a lazily
stepped DFA's residual formulas.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Protocol

from ltlmanip.abstraction import GRIPPER, Abstraction, Moves

INF = math.inf
CarryRow = tuple[float, ...]
"""Per position of one object (see :meth:`MoveCosts.asked`): moves to carry it somewhere."""
LeaveRow = tuple[bool, ...]
"""Per location: whether one object must leave it."""

Rows = tuple[Sequence[Sequence[float]], Sequence[Sequence[bool]]]
"""Per object (scene order): its carry per position, and whether it must leave each
location. Positions: resting at location l (index l), held at graph node e (index
``n_loc + e``)."""


class ProductBound(Protocol):
    """An admissible, consistent h of a product node that follows the synergy loop's weights,
    and a tighter admissible one."""

    def sync(self, overrides: Mapping[tuple[int, int], float]) -> bool:
        """Take in the weights (only lowered move costs change it); whether it changed."""
        ...

    def bound(self, node: int, state: int) -> float:
        """h of product node (abstraction node, DFA state); inf: no accepted continuation."""
        ...

    def cycle_bound(self, node: int, state: int) -> float:
        """At least :meth:`bound`, raised by the cycle term: admissible, not consistent (for
        searches that reopen nodes, or make no promise of cost)."""
        ...


class MoveCosts:
    """All-pairs move distances of one abstraction under the lowest weights seen.

    Plain lists, no numpy (a task-only run imports none): the distances start as one
    breadth-first search per graph node (every move costs 1), and a lowered move cost
    (:meth:`sync`) updates them in place, one O(size^2) pass per lowered move: a
    decrease-only change keeps all-pairs distances exact through the new edge alone.
    """

    def __init__(self, abstraction: Abstraction):
        self.abstraction = abstraction
        lay = abstraction.layout
        self._node = {name: i for i, name in enumerate(lay.node_names)}
        self._loc = {name: i for i, name in enumerate(lay.location_names)}
        self.n_loc = n = len(lay.location_names)
        """Locations (graph nodes ``0 .. n_loc - 1``; the areas follow)."""
        self.size = size = len(lay.node_names)
        """Graph nodes (locations and areas)."""
        if abstraction.moves is Moves.GRAPH:
            succ = [sorted(set(nbs) - {a}) for a, nbs in enumerate(lay.neighbours)]
        else:  # any location (or the start area) to any other location
            succ = [[b for b in range(n) if b != a] for a in range(size)]
        self._cost: dict[tuple[int, int], float] = {
            (a, b): 1.0 for a, nbs in enumerate(succ) for b in nbs
        }
        """Lowest weight seen of each move between two graph nodes (1, or an override below)."""
        self._seen: dict[tuple[int, int], float] = {}
        self._carry: dict[frozenset[int], list[float]] = {}
        self._asked: dict[tuple[frozenset[int], bool], tuple[CarryRow, LeaveRow]] = {}
        self.d: list[list[float]] = [_unit_distances(succ, a) for a in range(size)]
        """``d[a][b]``: cheapest moves from graph node a to b under the current weights."""
        self.step = INF
        """Least cost between two distinct locations: the least approach to another object."""
        self._least_step()

    def sync(self, overrides: Mapping[tuple[int, int], float]) -> bool:
        """Lower move costs to the overrides below them (a solved segment's 0); returns
        whether the distances changed. Raised weights, inf and bans keep the lower costs."""
        lowered = False
        decode = self.abstraction.decode
        for key, w in overrides.items():
            if self._seen.get(key) == w:
                continue
            self._seen[key] = w
            a, b = decode(key[0]), decode(key[1])
            if a.ee == b.ee or a.objects != b.objects:  # not a move
                continue
            i, j = self._node[a.ee], self._node[b.ee]
            if w < self._cost.get((i, j), INF):
                self._cost[i, j] = w
                lowered = self._lower(i, j, w) or lowered
        if lowered:
            self._least_step()
            self._carry.clear()
            self._asked.clear()
        return lowered

    def _lower(self, i: int, j: int, w: float) -> bool:
        """Distances after move i -> j got cost ``w`` (a path that gets cheaper uses it);
        whether any changed."""
        d = self.d
        after = d[j]
        changed = False
        for a, row in enumerate(d):
            via = row[i] + w
            if via < row[j]:
                d[a] = [x if x <= via + y else via + y for x, y in zip(row, after, strict=True)]
                changed = True
        return changed

    def _least_step(self) -> None:
        n, d = self.n_loc, self.d
        self.step = min((d[a][b] for a in range(n) for b in range(n) if a != b), default=INF)

    def carry(self, spots: frozenset[int]) -> list[float]:
        """Per graph node: the cheapest moves from there to one of the locations ``spots``."""
        found = self._carry.get(spots)
        if found is None:
            d, ordered = self.d, sorted(spots)
            found = self._carry[spots] = [min((row[s] for s in ordered), default=INF) for row in d]
        return found

    def asked(self, spots: frozenset[int], held_ok: bool) -> tuple[CarryRow, LeaveRow]:
        """What a need asks of its object (to rest at one of ``spots``, or be held if
        ``held_ok``), memoised so that equal asks are one tuple: per position (resting at
        location l, index l; held at graph node e, ``n_loc + e``) the cheapest carry to a
        spot, 0 everywhere when being held satisfies it; and whether it must leave each
        location."""
        key = (spots, held_ok)
        found = self._asked.get(key)
        if found is None:
            n = self.n_loc
            if held_ok:
                carry: CarryRow = (0.0,) * (n + self.size)
            else:
                to = self.carry(spots)
                carry = (*to[:n], *to)
            found = self._asked[key] = (carry, tuple(loc not in spots for loc in range(n)))
        return found

    def world(self, node: int) -> tuple[int, bool, list[int]]:
        """(end-effector graph node, whether something is held, location index of each
        object or -1 when held) of an abstraction node."""
        s = self.abstraction.decode(node)
        loc = self._loc
        locs = [-1 if w == GRIPPER else loc[w] for w in s.objects]
        return self._node[s.ee], s.grasped is not None, locs


def object_bound(moves: MoveCosts, node: int, rows: Rows) -> float:
    """The per-object bound of an abstraction node from its objects' rows.

    carry = the sum of each object's carry from where it is; W = the objects that rest
    where they must leave (each needs a grasp); ``near`` = the distance from the end
    effector to the nearest of them. ``carry + W step`` when something is held, ``carry +
    (W - 1) step + min(step, near)`` when nothing is and W > 0, else ``carry``.
    """
    ee, held, locs = moves.world(node)
    n = moves.n_loc
    carry = 0.0
    waiting = 0  # objects that must be grasped at least once
    near = INF  # moves from the end effector to the nearest of them
    row_d = moves.d[ee]
    carries, waits = rows
    for i, loc in enumerate(locs):
        if loc < 0:
            carry += carries[i][n + ee]
        else:
            carry += carries[i][loc]
            if waits[i][loc]:
                waiting += 1
                near = min(near, row_d[loc])
    if carry == INF or not waiting:
        return carry
    step = moves.step if moves.step < INF else 0.0
    if held:  # place first, then reach each waiting object from another location
        return carry + waiting * step
    return carry + (waiting - 1) * step + min(step, near)


def _unit_distances(succ: Sequence[Sequence[int]], source: int) -> list[float]:
    """Moves from ``source`` to every graph node when each move costs 1 (breadth first)."""
    dist = [INF] * len(succ)
    dist[source] = 0.0
    frontier = [source]
    level = 0.0
    while frontier:
        level += 1.0
        nxt = []
        for a in frontier:
            for b in succ[a]:
                if dist[b] == INF:
                    dist[b] = level
                    nxt.append(b)
        frontier = nxt
    return dist
