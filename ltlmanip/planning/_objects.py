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
them as ``transitions``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from ltlmanip.abstraction import GRIPPER, Abstraction, Moves
from ltlmanip.planning._cubes import CubeNeeds, GuardedDfa, Need, Needs, bottleneck

INF = math.inf


class ObjectModel:
    """Needs, move distances and DFA cubes of one (abstraction, DFA) pair."""

    def __init__(self, abstraction: Abstraction, dfa: GuardedDfa):
        self.abstraction = abstraction
        self.dfa = dfa
        lay = abstraction.layout
        self._node = {name: i for i, name in enumerate(lay.node_names)}
        self._loc = {name: i for i, name in enumerate(lay.location_names)}
        self._grasped = {name: i for i, name in enumerate(lay.object_names)}
        self.n_loc = n = len(lay.location_names)
        self._cubes = CubeNeeds(abstraction, dfa)
        size = len(lay.node_names)
        self._cost = np.full((size, size), INF)
        """Lowest weight seen of a move between two graph nodes (1, or an override below)."""
        np.fill_diagonal(self._cost, 0.0)
        if abstraction.moves is Moves.GRAPH:
            for a, nbs in enumerate(lay.neighbours):
                self._cost[a, list(nbs)] = 1.0
        else:  # any location (or the start area) to any other location
            self._cost[:, :n] = 1.0
            np.fill_diagonal(self._cost, 0.0)
        self._seen: dict[tuple[int, int], float] = {}
        self._distances()
        self._carry: dict[Need, list[float]] = {}
        self.cubes = self._cubes.cubes
        """DFA state -> (needs, target) of each satisfiable cube of its transitions."""
        self._paths: tuple[list, list] | None = None
        """Bottleneck carries and leaves per DFA state (:meth:`_bottlenecks`), on first use."""
        self._row: dict[int, int] = {}

    # -- weights ------------------------------------------------------------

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
            if w < self._cost[i, j]:
                self._cost[i, j] = w
                lowered = True
        if lowered:
            self._distances()
            self._carry.clear()
            self._paths = None
        return lowered

    def _distances(self) -> None:
        d = self._cost.copy()
        for k in range(len(d)):  # Floyd-Warshall, one numpy row operation per node
            np.minimum(d, d[:, k, None] + d[None, k, :], out=d)
        self._d = d.tolist()
        """``_d[a][b]``: cheapest moves from graph node a to b under the current weights."""
        n = self.n_loc
        off = d[:n, :n] + np.diag(np.full(n, INF))
        self.step = float(off.min()) if n > 1 else INF
        """Least cost between two distinct locations: the least approach to another object."""

    # -- cubes --------------------------------------------------------------

    def carry(self, need: Need) -> list[float]:
        """Per graph node: the cheapest moves from there to a location of ``need``."""
        found = self._carry.get(need)
        if found is None:
            d, spots = self._d, sorted(need.spots)
            found = self._carry[need] = [min((row[s] for s in spots), default=INF) for row in d]
        return found

    # -- the world of a node ------------------------------------------------

    def world(self, node: int) -> tuple[int, bool, list[int]]:
        """(end-effector graph node, whether something is held, location index of each
        object or -1 when held) of an abstraction node."""
        s = self.abstraction.decode(node)
        loc = self._loc
        locs = [-1 if w == GRIPPER else loc[w] for w in s.objects]
        return self._node[s.ee], s.grasped is not None, locs

    # -- the two heuristics -------------------------------------------------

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
        carries, waits = carry_at[row], waits_at[row]
        ee, held, locs = self.world(node)
        n = self.n_loc
        carry = 0.0
        waiting = 0  # objects that must be grasped at least once
        near = INF  # moves from the end effector to the nearest of them
        row_d = self._d[ee]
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
        step = self.step if self.step < INF else 0.0
        if held:  # place first, then reach each waiting object from another location
            return carry + waiting * step
        return carry + (waiting - 1) * step + min(step, near)

    def _bottlenecks(self) -> tuple[list, list]:
        """Per reachable DFA state, object and position: the least, over DFA paths to
        acceptance, of the largest carry any cube on the path asks of the object from there
        (and whether every path asks it to leave a resting location).

        Positions: resting at location l (index l), held at graph node e (``n_loc + e``).
        Every cube on an accepted run holds at its time, so the object visits each cube's
        spots: its hold moves are at least the largest of those carries on the run's path.
        """
        n, size = self.n_loc, len(self._d)
        m = len(self._cubes.bits)
        index, edges = self._cubes.graph()
        accepting = [j for q, j in index.items() if self.dfa.is_accepting(q)]
        asks = [self._asks(needs, m, n + size) for _, _, needs in edges]
        shapes = [(m, n + size), (m, n)]
        carry, waits = bottleneck(len(index), accepting, edges, asks, shapes)
        self._row = index
        return carry.tolist(), (waits >= 1.0).tolist()

    def _asks(self, needs: Needs, m: int, width: int) -> tuple[np.ndarray, np.ndarray]:
        """What one cube asks: carry per (object, position), leave per (object, location)."""
        n = self.n_loc
        carry = np.zeros((m, width))
        leave = np.zeros((m, n))
        for need in needs:
            if not need.held_ok:
                to = self.carry(need)
                carry[need.obj, :n] = to[:n]
                carry[need.obj, n:] = to
            leave[need.obj] = [0.0 if loc in need.spots else 1.0 for loc in range(n)]
        return carry, leave
