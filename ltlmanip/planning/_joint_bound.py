"""An admissible, consistent heuristic for the joint product (proof in ``docs/search.md``).

For a product node (joint node u, DFA state q) it bounds what every
accepted continuation still costs, from three counts of work:

- **carry** of object i: the least, over DFA paths from q to acceptance, of
  the largest cost any cube on the path asks of i: the cheapest grasps,
  holds and places that take i from where it is to a position satisfying
  the cube, in a small per-object graph of positions (resting at a
  location, or held by robot r at a location) whose edges are the grasps
  and places the bans leave to each robot (``manipulation_cost`` each) and
  the holds (their move cost);
- **approach** of a waiting object j (resting at l, and every DFA path has a
  cube l violates, so j must be grasped): 0 when a robot allowed to grasp
  it there stands at l with an empty gripper, else the least move into l
  (``step`` from a location, or the cost from a robot's start area);
- **letter changes** (:class:`LetterChanges`): each step changes the letter
  at most once, by a grasp or place costing ``manipulation_cost``.

With ``total`` the sum of carries and approaches and k the acting robots:
h = max(total, c_m D) for ``cost="sum"``; h = max(max_i (carry_i +
approach_i), total / k, c_m D) for ``makespan``. A DFA without guards
(``LazyDfa``) gets the letter-change term alone.
"""

from __future__ import annotations

import math

import numpy as np

from ltlmanip.abstraction import JointAbstraction
from ltlmanip.planning._cubes import CubeNeeds, GuardedDfa, Need, Needs, bottleneck
from ltlmanip.planning._letter_changes import LetterChanges
from ltlmanip.planning._product import SteppableDfa

INF = math.inf


class JointBound:
    """h(joint node, DFA state) for one (joint abstraction, DFA, pair bans)."""

    def __init__(self, abstraction: JointAbstraction, dfa: SteppableDfa, bans: frozenset[int]):
        from ltlmanip.automaton import Dfa

        self.abstraction = abstraction
        self.dfa = dfa
        self.bans = bans
        lay = abstraction.layout
        self._n, self._m = len(lay.location_names), len(lay.object_names)
        self._k = len(abstraction.robot_names)
        self._c_m = abstraction.manipulation_cost
        self._makespan = abstraction.cost == "makespan"
        self.letters = LetterChanges(abstraction, dfa)
        """The letter-change count."""
        n, m = self._n, self._m
        self._graspers = [
            [tuple(r for r in range(self._k) if self._allowed(r, i, loc)) for loc in range(n)]
            for i in range(m)
        ]
        """``_graspers[i][l]``: robots allowed to grasp object i at location l."""
        self._from_start = [
            abstraction.move_costs[abstraction.start_nodes[r]] for r in range(self._k)
        ]
        self._rows: dict[int, tuple[list, list] | None] = {}
        self._tables: tuple[dict[int, int], list, list] | None = None
        if isinstance(dfa, Dfa):
            self._tables = self._carries(dfa)

    def _allowed(self, r: int, i: int, loc: int) -> bool:
        return (r * self._m + i) * self._n + loc not in self.bans

    # -- per-object carries -------------------------------------------------

    def _metric(self, i: int) -> np.ndarray:
        """All-pairs cheapest work on object i between its positions: resting at l (index
        l) and held by robot r at l (``n + r n + l``)."""
        n, k, c_m = self._n, self._k, self._c_m
        size = n + k * n
        d = np.full((size, size), INF)
        moves = np.array(self.abstraction.move_costs[:n], dtype=float).reshape(n, n)
        np.fill_diagonal(moves, 0.0)
        for r in range(k):
            block = slice(n + r * n, n + (r + 1) * n)
            d[block, block] = moves
            for loc in range(n):
                if self._allowed(r, i, loc):
                    d[loc, n + r * n + loc] = d[n + r * n + loc, loc] = c_m
        np.fill_diagonal(d, 0.0)
        for x in range(size):  # Floyd-Warshall, one numpy row operation per position
            np.minimum(d, d[:, x, None] + d[None, x, :], out=d)
        return d

    def _carries(self, dfa: GuardedDfa) -> tuple[dict[int, int], list, list]:
        cubes = CubeNeeds(self.abstraction, dfa)
        index, edges = cubes.graph()
        metrics = [self._metric(i) for i in range(self._m)]
        accepting = [j for q, j in index.items() if dfa.is_accepting(q)]
        asks = [self._asks(needs, metrics) for _, _, needs in edges]
        size = self._n + self._k * self._n
        shapes = [(self._m, size), (self._m, self._n)]
        carry, waits = bottleneck(len(index), accepting, edges, asks, shapes)
        return index, carry.tolist(), (waits >= 1.0).tolist()

    def _asks(self, needs: Needs, metrics: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
        """What one cube asks: work per (object, position), leave per (object, location)."""
        n = self._n
        carry = np.zeros((self._m, n + self._k * n))
        leave = np.zeros((self._m, n))
        for need in needs:
            carry[need.obj] = metrics[need.obj][:, self._targets(need)].min(axis=1)
            leave[need.obj] = [0.0 if loc in need.spots else 1.0 for loc in range(n)]
        return carry, leave

    def _targets(self, need: Need) -> list[int]:
        """Positions of the object that satisfy the need."""
        held = range(self._n, self._n + self._k * self._n) if need.held_ok else ()
        return [*sorted(need.spots), *held]

    # -- the heuristic ------------------------------------------------------

    def __call__(self, node: int, state: int) -> float:
        """Admissible, consistent h of product node (joint node, DFA state)."""
        if self.dfa.is_accepting(state):
            return 0.0
        letter_term = self._c_m * self.letters(state, node >> self.abstraction.letter_shift)
        if self._tables is None:
            return letter_term
        row = self._row(state)
        if row is None:
            return INF
        carries, waits = row
        n, m = self._n, self._m
        pos, held, locs = self.abstraction.fields(node)
        for r, g in enumerate(held):
            if g < m:
                locs[g] = n + r * n + pos[r]
        total = chain = 0.0
        for i, x in enumerate(locs):
            c = carries[i][x]
            if x < n and waits[i][x]:
                c += self._approach(i, x, pos, held)
            total += c
            if c > chain:
                chain = c
        if total == INF:
            return INF
        h = max(chain, total / self._k) if self._makespan else total
        return h if h >= letter_term else letter_term

    def _row(self, state: int) -> tuple[list, list] | None:
        found = self._rows.get(state, False)
        if found is False:
            assert self._tables is not None
            index, carry, waits = self._tables
            j = index.get(state)
            found = self._rows[state] = None if j is None else (carry[j], waits[j])
        return found  # type: ignore[return-value]

    def _approach(self, i: int, loc: int, pos: list[int], held: list[int]) -> float:
        """Least cost of the move that brings a robot allowed to grasp object i at ``loc``
        there with an empty gripper (0 if one stands there already)."""
        n, m = self._n, self._m
        best: float = self.abstraction.step
        for r in self._graspers[i][loc]:
            p = pos[r]
            if p == loc and held[r] == m:
                return 0.0
            if p == n and self._from_start[r][loc] < best:
                best = self._from_start[r][loc]
        return best if self._graspers[i][loc] else INF
