"""An admissible, consistent heuristic for the product search: exact distances in a relaxed product.

:class:`ProductHeuristic` maps each concrete product node (u, q) to a node
(alpha(u), q) of the product of the relaxed graph (:mod:`._relaxed`) with
the DFA, and returns the cost of a cheapest path from there to an accepting
DFA state in that small product, computed once by a backward Dijkstra.

Each relaxed edge costs the minimum, under the *current* weights, of every
concrete transition mapped onto it: its initial cost (1 for a move, else 0,
the same for every concrete transition it stands for) lowered by any
weight override of such a transition (a solved segment's 0, say). Every
relaxed node also has a free "stutter" edge that reads its own letter again,
standing in for concrete transitions that stay inside one relaxed node. So
every concrete product edge e = (u,q) -> (v,q') has a relaxed product edge
(alpha(u),q) -> (alpha(v),q') of cost <= w(e), and

    h(u, q) <= w(e) + h(v, q')          (consistent)
    h(goal) = 0                         (so admissible)

at every iteration of the synergy loop, whatever the weights became, since
:meth:`ProductHeuristic.sync` lowers relaxed costs when overrides go below
them and keeps the old lower cost when an override goes up (still a lower
bound). Lowering costs only lowers distances; :meth:`sync` repairs them
with a decrease-only Dijkstra from the changed edges. Relaxed product nodes
with no accepting continuation get ``inf``: no concrete node mapped onto
them can reach acceptance either, so the search prunes them.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Mapping
from heapq import heappop, heappush

import numpy as np

from ltlmanip.planning._budget import NO_LIMITS, VALUE_BYTES, BuildLimits
from ltlmanip.planning._layers import relaxed_values
from ltlmanip.planning._product import SteppableDfa
from ltlmanip.planning._relaxed import RelaxedGraph

SMALL_PRODUCT = 100_000
"""Relaxed product size (DFA states x (nodes + edges)) up to which the initial values come
from the heap Dijkstra of :meth:`ProductHeuristic._propagate` once scipy is imported (by IK,
say); larger ones go to ``scipy.sparse.csgraph`` (:mod:`._layers`, faster per node)."""
COLD_SMALL_PRODUCT = 600_000
"""The same bound while ``scipy.sparse.csgraph`` is not imported yet: up to it the heap
Dijkstra costs less than that import (``docs/benchmarks.md``; bar_k3_occupied phi2, Table
5.2's rows, stays below it)."""


class ProductHeuristic:
    """h(u, q) for one (abstraction, DFA) pair; :meth:`sync` it with the weights before a search."""

    def __init__(self, abstraction, dfa: SteppableDfa, limits: BuildLimits = NO_LIMITS):
        self.abstraction = abstraction
        self.limits = limits
        """Deadline and memory budget of building (and, after a ban, rebuilding) the values."""
        self.graph = graph = RelaxedGraph(abstraction, limits)
        self.num_nodes = graph.num_nodes
        """Relaxed nodes (the stride of :attr:`values`)."""
        node_letters = graph.letters.tolist()
        letters = sorted(set(node_letters))  # not np.unique: it imports numpy.ma
        letter_index = {letter: i for i, letter in enumerate(letters)}
        self._node_letter = [letter_index[letter] for letter in node_letters]
        self.states, self._table = dfa_states(dfa, letters)
        """DFA states reachable on the relaxed letters; ``_table[qi][li]`` is the step."""
        self.state_index: dict[int, int] = {q: i for i, q in enumerate(self.states)}
        self._accepting = [bool(dfa.is_accepting(q)) for q in self.states]
        self._n_letters = len(letters)
        n_edges = len(graph.src)
        self.base = [1.0] * graph.n_moves + [0.0] * (n_edges - graph.n_moves)
        """Lowest weight seen of each relaxed edge's concrete transitions (overrides included)."""
        self.cost = list(self.base)
        """Current cost of each relaxed edge: :attr:`base`, or inf when all its pairs are banned."""
        self.bans: frozenset[int] = frozenset()
        """Banned pair ids the costs reflect."""
        self._stale = False
        """Whether the costs were raised since :attr:`values` were built."""
        self._pair_ids: dict[tuple[int, int], frozenset[int]] = {}
        self._edge: dict[int, int] | None = None
        """``a * num_nodes + b`` -> index of relaxed edge a -> b, built on the first override."""
        self._ends: tuple[list[int], list[int]] | None = None
        self._preds: list[list[tuple[int, int]]] | None = None
        self._inverse: list[list[list[int]]] | None = None
        """Edge ends, predecessor lists and inverse DFA table, built on the first repair."""
        self._alpha: dict[int, int] = {}
        self._seen: dict[tuple[int, int], float] = {}
        self.values: list[float] = self._initial_values()
        """h of relaxed product node (a, qi) at ``qi * num_nodes + a``."""

    # -- lookups ------------------------------------------------------------

    def alpha(self, node: int) -> int:
        """Relaxed node index of a concrete abstraction node (memoised)."""
        found = self._alpha.get(node)
        if found is None:
            state = self.abstraction.decode(node)
            found = self._alpha[node] = self.graph.index_of(self.graph.alpha_state(state))
        return found

    def __call__(self, node: int, state: int) -> float:
        """h of concrete product node (abstraction node, DFA state)."""
        qi = self.state_index[state]
        return self.values[qi * self.num_nodes + self.alpha(node)]

    # -- weights ------------------------------------------------------------

    def sync(
        self,
        overrides: Mapping[tuple[int, int], float],
        bans: frozenset[int] = frozenset(),
        limits: BuildLimits | None = None,
    ) -> int:
        """Lower relaxed costs to the overrides seen since the last call and apply new pair
        bans (an edge all of whose grasps/places are banned gets cost inf; if one does, the
        values are recomputed, since bans raise distances, within ``limits``: the calling
        search's). Returns the edges lowered (a lifted ban's included)."""
        if limits is not None:
            self.limits = limits
        lowered: list[int] = []
        seen = self._seen
        for key, w in overrides.items():
            if seen.get(key) == w:
                continue
            seen[key] = w
            a, b = self.alpha(key[0]), self.alpha(key[1])
            if a == b:
                continue
            if self._edge is None:
                keys = self.graph.src * self.num_nodes + self.graph.dst
                self._edge = dict(zip(keys.tolist(), range(len(keys)), strict=True))
            e = self._edge[a * self.num_nodes + b]  # a missing edge would break the relaxation
            if w < self.base[e]:
                self.base[e] = w
                if self.cost[e] != math.inf:
                    self.cost[e] = w
                    lowered.append(e)
        if bans != self.bans:
            raised, freed = self._ban(bans)
            self._stale |= raised  # bans raise distances: a repair cannot, so build anew
            lowered += freed
        if self._stale:  # still set if the last rebuild stopped at the deadline or budget
            self.values = self._initial_values()
            self._stale = False
        elif lowered:
            self._repair(lowered)
        return len(lowered)

    def _ban(self, bans: frozenset[int]) -> tuple[bool, list[int]]:
        """Costs from :attr:`base` with every fully banned grasp/place edge at inf. Returns
        whether an edge went to inf, and the edges that came back from inf (a ban lifted).

        Most bans change no relaxed edge: a relaxed grasp or place stands for
        every location of a class, and only when all of them are banned for
        the object does its cost become inf. Then the values stay as they are.
        """
        self.bans = bans
        lay, ids = self.abstraction.layout, self._pair_ids
        raised, freed = False, []
        for k, key in enumerate(self.graph.edge_pairs):
            e = self.graph.n_moves + k
            pairs = ids.get(key)
            if pairs is None:
                pairs = ids[key] = self.graph.pair_ids(key, lay)
            cost = math.inf if pairs <= bans else self.base[e]
            if cost != self.cost[e]:
                if cost == math.inf:
                    raised = True
                else:
                    freed.append(e)
                self.cost[e] = cost
        return raised, freed

    def _repair(self, lowered: list[int]) -> None:
        n, values, table = self.num_nodes, self.values, self._table
        src, dst = self._edge_ends()
        seeds = []
        for e in lowered:
            a, b = src[e], dst[e]
            c, lb = self.cost[e], self._node_letter[b]
            for qi, row in enumerate(table):
                nd = c + values[row[lb] * n + b]
                if nd < values[qi * n + a]:
                    values[qi * n + a] = nd
                    seeds.append((nd, qi * n + a))
        self._propagate(seeds)

    def _edge_ends(self) -> tuple[list[int], list[int]]:
        if self._ends is None:
            self._ends = (self.graph.src.tolist(), self.graph.dst.tolist())
        return self._ends

    def _propagate(self, heap: list[tuple[float, int]]) -> None:
        """Backward Dijkstra from ``heap`` (labels already written to :attr:`values`)."""
        n, values, cost = self.num_nodes, self.values, self.cost
        if self._preds is None or self._inverse is None:
            self._preds = [[] for _ in range(n)]
            for e, (a, b) in enumerate(zip(*self._edge_ends(), strict=True)):
                self._preds[b].append((a, e))
            self._inverse = _inverse(self._table, self._n_letters)
        preds, inverse, node_letter = self._preds, self._inverse, self._node_letter
        heap.sort()
        while heap:
            d, idx = heappop(heap)
            if d > values[idx]:
                continue
            qj, b = divmod(idx, n)
            sources = inverse[node_letter[b]][qj]
            if not sources:
                continue
            for qi in sources:  # stutter: (b, qi) reads L(b) again for free
                k = qi * n + b
                if d < values[k]:
                    values[k] = d
                    heappush(heap, (d, k))
            for a, e in preds[b]:
                nd = d + cost[e]
                for qi in sources:
                    k = qi * n + a
                    if nd < values[k]:
                        values[k] = nd
                        heappush(heap, (nd, k))

    def _initial_values(self) -> list[float]:
        """The backward Dijkstra from every accepting (a, qi): for small products the heap
        Dijkstra of :meth:`_propagate`, for larger ones ``scipy.sparse.csgraph``, one SCC of
        DFA states at a time (:func:`._layers.relaxed_values`; the tests compare the two)."""
        n, n_states = self.num_nodes, len(self.states)
        what = f"the relaxed product ({n_states} DFA states x {n:,} relaxed nodes)"
        self.limits.check(what, self.graph.bytes + n_states * n * VALUE_BYTES)
        if not any(self._accepting):
            return [math.inf] * (n_states * n)
        small = COLD_SMALL_PRODUCT if "scipy.sparse.csgraph" not in sys.modules else SMALL_PRODUCT
        if n_states * (n + len(self.graph.src)) <= small:
            self.values = [0.0 if acc else math.inf for acc in self._accepting for _ in range(n)]
            self._propagate([(0.0, i) for i, v in enumerate(self.values) if v == 0.0])
            return self.values
        values = relaxed_values(
            self.graph.src,
            self.graph.dst,
            np.asarray(self.cost, dtype=np.float64),
            np.asarray(self._node_letter, dtype=np.int64),
            np.asarray(self._table, dtype=np.int64),
            np.asarray(self._accepting, dtype=bool),
            check=lambda: self.limits.check(what, 0),  # the deadline, between two SCCs
        )
        return values.ravel().tolist()


def dfa_states(dfa: SteppableDfa, letters: list[int]) -> tuple[list[int], list[list[int]]]:
    """DFA states reachable from the initial one on ``letters``, and the step table."""
    states: list[int] = [dfa.initial]
    index = {dfa.initial: 0}
    table: list[list[int]] = []
    i = 0
    while i < len(states):
        row = []
        for letter in letters:
            nxt = dfa.step_mask(states[i], letter)
            j = index.get(nxt)
            if j is None:
                j = index[nxt] = len(states)
                states.append(nxt)
            row.append(j)
        table.append(row)
        i += 1
    return states, table


def _inverse(table: list[list[int]], n_letters: int) -> list[list[list[int]]]:
    """``inverse[li][qj]``: the states qi with ``table[qi][li] == qj``."""
    out: list[list[list[int]]] = [[[] for _ in table] for _ in range(n_letters)]
    for qi, row in enumerate(table):
        for li, qj in enumerate(row):
            out[li][qj].append(qi)
    return out
