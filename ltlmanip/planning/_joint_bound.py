"""An admissible, consistent heuristic for the joint product (proof in ``docs/search.md``).

For a product node (joint node u, DFA state q) it bounds what every
accepted continuation still costs, from two counts of work:

- **carry** of object i (:meth:`JointBound.carry`): the cheapest work on i
  alone that visits, along some DFA path from q to acceptance, a position
  satisfying each cube of the path in turn. Work on i: its grasps and
  places (``manipulation_cost``, only those the bans leave to each robot),
  its holds (their move cost), and the move that brings a grasping robot
  to it (at least ``step`` from another location, or the cost from the
  robot's start area), free only for a robot that already stands there
  with an empty gripper. Positions: resting at l (no robot there),
  resting at l with robot r there (empty), held by r at l;
- **letter changes** (:class:`LetterChanges`): each step changes the letter
  at most once, by a grasp or place costing ``manipulation_cost``.

With ``total`` the sum of the carries and k the acting robots: h = max(total,
c_m D) for ``cost="sum"``; h = max(max_i carry_i, total / k, c_m D) for
``makespan``. A DFA without guards (``LazyDfa``) gets the letter-change term
alone.
"""

from __future__ import annotations

import math

import numpy as np

from ltlmanip.abstraction import JointAbstraction
from ltlmanip.planning._cubes import CubeNeeds, GuardedDfa, Needs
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
        step = abstraction.step
        starts = [abstraction.move_costs[abstraction.start_nodes[r]] for r in range(self._k)]
        self._approach = [list(row) if step == INF else [step] * self._n for row in starts]
        """``_approach[r][l]``: what a move of r to location l costs at least, counted in the
        carries: ``step`` (from another location), or, with one location only, the cost from
        r's start area."""
        self._first = [0.0 if step == INF else max(0.0, step - min(row)) for row in starts]
        """Per robot, how much less than ``step`` its first move (from its start area) may
        cost: taken off the carries while the robot is at its start area."""
        self._rows: dict[int, list | None] = {}
        self._tables: tuple[dict[int, int], list] | None = None
        if isinstance(dfa, Dfa):
            self._tables = self._carries(dfa)

    def _allowed(self, r: int, i: int, loc: int) -> bool:
        return (r * self._m + i) * self._n + loc not in self.bans

    # -- per-object carries -------------------------------------------------

    def _moves(self, i: int) -> np.ndarray:
        """Cheapest work on object i between two of its positions with no DFA step: resting
        at l (index l), held by robot r at l (``n + r n + l``), resting at l with robot r
        there (``n + k n + r n + l``); all pairs."""
        n, k, c_m = self._n, self._k, self._c_m
        size = n * (1 + 2 * k)
        d = np.full((size, size), INF)
        moves = np.array(self.abstraction.move_costs[:n], dtype=float).reshape(n, n)
        near = self._approach
        for r in range(k):
            held = slice(n + r * n, n + (r + 1) * n)
            d[held, held] = moves
            for x in range(n):
                if not self._allowed(r, i, x):
                    continue
                h, there = n + r * n + x, n + k * n + r * n + x
                d[x, h] = c_m + near[r][x]  # a grasp, after the move that brings r to x
                d[h, there] = c_m  # a place, r staying at x
                for r2 in range(k):  # a grasp where r2 stands, or after r2 comes
                    d[n + k * n + r2 * n + x, h] = c_m + (0.0 if r2 == r else near[r][x])
        np.fill_diagonal(d, 0.0)
        for x in range(size):  # Floyd-Warshall, one numpy row operation per position
            np.minimum(d, d[:, x, None] + d[None, x, :], out=d)
        return d

    def _satisfied(self, needs: Needs, i: int) -> np.ndarray:
        """Positions of object i at which a cube with these needs holds for i."""
        n, k = self._n, self._k
        need = next((x for x in needs if x.obj == i), None)
        if need is None:
            return np.ones(n * (1 + 2 * k), dtype=bool)
        rest = np.array([x in need.spots for x in range(n)])
        return np.concatenate([rest, np.full(k * n, need.held_ok), np.tile(rest, k)])

    def _carries(self, dfa: GuardedDfa) -> tuple[dict[int, int], list]:
        """Row of each DFA state, and per row, object and position the carry: the least
        work on the object along a DFA path to acceptance (a Bellman-Ford over the rows)."""
        index, edges = CubeNeeds(self.abstraction, dfa).graph()
        rows, size = len(index), self._n * (1 + 2 * self._k)
        out = np.full((rows, self._m, size), INF)
        for q, j in index.items():
            if dfa.is_accepting(q):
                out[j] = 0.0
        for i in range(self._m):
            d = self._moves(i)
            steps = [
                (src, dst, np.flatnonzero(self._satisfied(needs, i))) for src, dst, needs in edges
            ]
            value = out[:, i, :]
            for _ in range(rows):
                changed = False
                for src, dst, sat in steps:
                    if not len(sat):
                        continue
                    through = (d[:, sat] + value[dst, sat][None, :]).min(axis=1)
                    if (through < value[src]).any():
                        np.minimum(value[src], through, out=value[src])
                        changed = True
                if not changed:
                    break
        return index, out.tolist()

    # -- the heuristic ------------------------------------------------------

    def __call__(self, node: int, state: int) -> float:
        """Admissible, consistent h of product node (joint node, DFA state)."""
        if self.dfa.is_accepting(state):
            return 0.0
        letter_term = self._c_m * self.letters(state, node >> self.abstraction.letter_shift)
        if self._tables is None:
            return letter_term
        carries = self._row(state)
        if carries is None:
            return INF
        total = chain = 0.0
        for i, x in enumerate(self.positions(node)):
            c = carries[i][x]
            total += c
            if c > chain:
                chain = c
        if total == INF:
            return INF
        first = self._first
        if any(first):
            n, shifts, mask = (
                self._n,
                self.abstraction.position_shifts,
                self.abstraction.position_mask,
            )
            off = sum(f for f, s in zip(first, shifts, strict=True) if (node >> s) & mask == n)
            total -= off
            chain -= off
        h = max(chain, total / self._k) if self._makespan else total
        return h if h >= letter_term else letter_term

    def positions(self, node: int) -> list[int]:
        """Each object's position in the carry tables (see :meth:`_moves`)."""
        n, m, k = self._n, self._m, self._k
        pos, held, locs = self.abstraction.fields(node)
        there = [-1] * n  # location -> the robot standing there with an empty gripper
        for r, (p, g) in enumerate(zip(pos, held, strict=True)):
            if g < m:
                locs[g] = n + r * n + p
            elif p < n:
                there[p] = r
        for i, x in enumerate(locs):
            if x < n and there[x] >= 0:
                locs[i] = n + k * n + there[x] * n + x
        return locs

    def carry(self, node: int, state: int) -> list[float]:
        """Each object's carry at product node (node, DFA state): inf when no DFA path is
        left, 0 at an accepting state (a DFA without guards: all 0)."""
        if self._tables is None or self.dfa.is_accepting(state):
            return [0.0] * self._m
        carries = self._row(state)
        if carries is None:
            return [INF] * self._m
        return [carries[i][x] for i, x in enumerate(self.positions(node))]

    def _row(self, state: int) -> list | None:
        found = self._rows.get(state, False)
        if found is False:
            assert self._tables is not None
            index, carry = self._tables
            j = index.get(state)
            found = self._rows[state] = None if j is None else carry[j]
        return found  # type: ignore[return-value]
