"""Heuristics polynomial in the named objects: per-object costs of the DFA's guard cubes.

A proposition ``obj@label`` depends on one object only, so a guard cube
(conjunction of literals) splits into one :class:`Need` per object it
mentions: the locations whose letter bits satisfy the cube on that object's
bits, and whether being held (no bits) does. Whether a world satisfies a
cube, and what it costs to make it, is then a sum over objects, each a
distance in the robot's move graph: nothing here grows with the number of
arrangements.

:class:`ObjectModel` holds those needs, the move graph's all-pairs
distances under the current weights, and the DFA's cubes, and gives a
heuristic of a product node (abstraction node u, DFA state q):

- :meth:`ObjectModel.bound`: admissible and consistent under the synergy
  loop's weights (0, positive, inf, pair bans; proof in ``docs/search.md``).
  Every accepted run ends on a letter satisfying a cube c of a transition
  into an accepting state, from a state reachable from q; the cost of
  reaching a world that satisfies c is at least the hold moves that carry
  each unsatisfied object to its nearest satisfying location, plus the
  empty moves between grasps of different objects (each at least the
  distance between two distinct locations). The minimum over those cubes.
  Greedy search (``gbfs``) orders its open list by it too.

It needs the DFA's guards (:class:`GuardedDfa`: the minimal ``Dfa`` has
them as ``transitions``). The move distances are :class:`MoveCosts`, and
the formula that turns the rows into h is :func:`object_bound`, both
shared with :class:`~ltlmanip.planning._residual.ResidualBound`, which
reads the rows from a lazily stepped DFA's residual formulas instead.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

from ltlmanip.abstraction import Abstraction
from ltlmanip.planning._cubes import CubeEdge, CubeNeeds, GuardedDfa, bottleneck
from ltlmanip.planning._cycles import Musts, cycle_extra
from ltlmanip.planning._moves import MoveCosts, object_bound

INF = math.inf


class ObjectModel:
    """Needs, move distances and DFA cubes of one (abstraction, DFA) pair."""

    def __init__(self, abstraction: Abstraction, dfa: GuardedDfa):
        self.abstraction = abstraction
        self.dfa = dfa
        self.moves = MoveCosts(abstraction)
        """Move distances under the lowest weights seen."""
        self._cubes = CubeNeeds(abstraction, dfa)
        self.cubes = self._cubes.cubes
        """DFA state -> (needs, target) of each satisfiable cube of its transitions."""
        self._paths: tuple[list, list] | None = None
        """Bottleneck carries and leaves per DFA state (:meth:`_bottlenecks`), on first use."""
        self._musts: Sequence[Musts] = ()
        """Per DFA state row: each object's must-rest set (:func:`must_rest`)."""
        self._row: dict[int, int] = {}

    def sync(self, overrides: Mapping[tuple[int, int], float]) -> bool:
        """Lower move costs to the overrides below them (:meth:`MoveCosts.sync`); returns
        whether the distances changed."""
        lowered = self.moves.sync(overrides)
        if lowered:
            self._paths = None
        return lowered

    def bound(self, node: int, state: int) -> float:
        """Admissible, consistent h of product node (abstraction node, DFA state)."""
        if self.dfa.is_accepting(state):
            return 0.0
        if self._paths is None:
            self._paths = self._bottlenecks()
        row = self._row.get(state)
        if row is None:
            return INF
        carry_at, waits_at = self._paths
        return object_bound(self.moves, node, (carry_at[row], waits_at[row]))

    def cycle_bound(self, node: int, state: int) -> float:
        """:meth:`bound` raised by the cycle term (:mod:`~ltlmanip.planning._cycles`):
        admissible, not consistent."""
        h = self.bound(node, state)
        if h == INF or self.dfa.is_accepting(state):
            return h
        row = self._row[state]
        assert self._paths is not None
        return h + cycle_extra(self.moves, node, self._paths[0][row], self._musts[row])

    def _bottlenecks(self) -> tuple[list, list]:
        """Per reachable DFA state, object and position: the least, over DFA paths to
        acceptance, of the largest carry any cube on the path asks of the object from there
        (and whether every path asks it to leave a resting location).

        Positions: resting at location l (index l), held at graph node e (``n_loc + e``).
        Every cube on an accepted run holds at its time, so the object visits each cube's
        spots: its hold moves are at least the largest of those carries on the run's path.
        """
        n, size = self.moves.n_loc, self.moves.size
        m = len(self._cubes.bits)
        index, edges = self._cubes.graph()
        accepting = [j for q, j in index.items() if self.dfa.is_accepting(q)]
        asks = [
            {need.obj: self.moves.asked(need.spots, need.held_ok) for need in needs}
            for _, _, needs in edges
        ]
        bounds = [((0.0,) * (n + size), (INF,) * (n + size)), ((False,) * n, (True,) * n)]
        carry, waits = bottleneck(len(index), accepting, edges, asks, bounds, m)
        self._row = index
        if not self._musts:  # they do not depend on the weights
            self._musts = must_rest(len(index), accepting, edges, m)
        return carry, waits


def must_rest(rows: int, accepting: list[int], edges: list[CubeEdge], m: int) -> Sequence[Musts]:
    """Per DFA state row and object: a set of locations it rests at on some later letter of
    every accepted run from there (None: no such set, e.g. from an accepting row).

    A run leaves a row over a cube edge: a cube with a positive literal on the object puts
    it in that cube's spots then; otherwise the run goes on from the edge's target. So the
    union over a row's edges of (the cube's spots, or the target's set) will do, and the
    least fixpoint (every accepted run is finite) is the smallest such union.
    """
    out: list[list[frozenset[int] | None]] = [[frozenset()] * m for _ in range(rows)]
    done = set(accepting)
    for j in done:
        out[j] = [None] * m
    own = [{need.obj: need.spots for need in needs if not need.held_ok} for _, _, needs in edges]
    changed = True
    while changed:
        changed = False
        for (src, dst, _), spots in zip(edges, own, strict=True):
            if src in done:
                continue
            sets = out[src]
            for i in range(m):
                have = sets[i]
                if have is None:
                    continue
                add = spots.get(i, out[dst][i])
                new = None if add is None else have | add
                if new != have:
                    sets[i] = new
                    changed = True
    return out
