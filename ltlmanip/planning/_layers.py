"""The relaxed product's cost-to-go, one strongly connected set of DFA states at a time.

A relaxed product node (a, q) has edges (a, q) -> (b, delta(q, L(b))) for
each relaxed edge a -> b and a free stutter (a, q) -> (a, delta(q, L(a))).
Its value is the cheapest cost from there to an accepting DFA state.

The DFA part of every edge goes from q to a state reachable from q, so the
values of the states in a strongly connected component (SCC) C depend only
on C's own values and on the values of the SCCs C leads to. Tarjan's
algorithm emits the SCCs in that order (sinks first), so each SCC is solved
once, by one Dijkstra over C x relaxed nodes, with every edge that leaves C
turned into a seed: an edge (a, q) -> (b, q') with q' outside C offers
(a, q) the value cost + V(b, q'), which is already final. The seeds enter
through one extra source node, so ``scipy.sparse.csgraph.dijkstra`` solves
the SCC from that node.

A co-safe formula's DFA is mostly such a chain of single states with
self-loops (bar phi2: 28 states, 28 SCCs), so each Dijkstra runs on the
relaxed graph alone, not on the product 28 times its size: the same values
as one Dijkstra over the whole product (the tests compare them with the
heap Dijkstra of ``_heuristic``), faster (``docs/benchmarks.md``), and the sparse matrix
never holds more than one SCC's edges.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np


def relaxed_values(
    src: np.ndarray,
    dst: np.ndarray,
    cost: np.ndarray,
    node_letter: np.ndarray,
    table: np.ndarray,
    accepting: np.ndarray,
    check: Callable[[], None] | None = None,
) -> np.ndarray:
    """Values V[q, a] of the relaxed product (shape: DFA states x relaxed nodes).

    ``src``/``dst``/``cost``: the relaxed edges (cost >= 0, inf for a banned
    edge); ``node_letter[a]``: the letter index of relaxed node a;
    ``table[q, l]``: the DFA step on letter index l; ``accepting[q]``.
    ``check`` is called before each SCC (a deadline check may raise there).
    """
    n_states, n = len(table), len(node_letter)
    values = np.full((n_states, n), np.inf)
    finite = np.isfinite(cost)
    order = np.argsort(src[finite], kind="stable")  # by source, for the seeds' reduceat
    edges = _Edges(src[finite][order], dst[finite][order], cost[finite][order], node_letter)
    single = _SingleState(edges, n)
    for scc in _sccs_sinks_first(table):
        if check is not None:
            check()
        if len(scc) > 1:
            _solve_scc(scc, edges, table, accepting, values)
        elif accepting[scc[0]]:
            values[scc[0]] = 0.0
        else:
            values[scc[0]] = single.solve(scc[0], table[scc[0]], values)
    return values


@dataclass(frozen=True)
class _Edges:
    """The finite relaxed edges, sorted by source, with the letter index of each target."""

    src: np.ndarray
    dst: np.ndarray
    cost: np.ndarray
    node_letter: np.ndarray

    @property
    def dst_letter(self) -> np.ndarray:
        return self.node_letter[self.dst]


def _solve_scc(scc: list[int], edges: _Edges, table, accepting, values: np.ndarray) -> None:
    """Write the values of an SCC of several DFA states: one Dijkstra over its product."""
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import dijkstra

    n_states, n = values.shape
    k = len(scc)
    local = np.full(n_states, -1, dtype=np.int64)
    local[scc] = np.arange(k)
    super_node = k * n
    seed = np.full(k * n, np.inf)
    rows: list[np.ndarray] = []  # backward: row = target of a product edge
    cols: list[np.ndarray] = []
    data: list[np.ndarray] = []
    dst_letter = edges.dst_letter
    for i, q in enumerate(scc):
        if accepting[q]:
            seed[i * n : (i + 1) * n] = 0.0
            continue
        stutter_next = table[q][edges.node_letter]
        moved = np.flatnonzero(stutter_next != q)  # a stutter that keeps q is a loop
        stutters = (moved, moved, np.zeros(len(moved)), stutter_next[moved])
        relaxed = (edges.src, edges.dst, edges.cost, table[q][dst_letter])
        for kind_src, kind_dst, kind_cost, nxt in (relaxed, stutters):
            to_local = local[nxt]
            inside = to_local >= 0
            out = ~inside
            # leaving C: the target's value is final; seed the source with it
            offer = kind_cost[out] + values[nxt[out], kind_dst[out]]
            np.minimum.at(seed, i * n + kind_src[out], offer)
            rows.append(to_local[inside] * n + kind_dst[inside])
            cols.append(i * n + kind_src[inside])
            data.append(kind_cost[inside])
    seeded = np.flatnonzero(np.isfinite(seed))
    if len(seeded) == 0:
        return  # nothing in C reaches acceptance
    rows.append(np.full(len(seeded), super_node))
    cols.append(seeded)
    data.append(seed[seeded])
    # Explicit zeros are edges to csgraph; (target, source) pairs are distinct (relaxed
    # edges are, stutters join two DFA states), so nothing is summed.
    matrix = csr_matrix(
        (np.concatenate(data), (np.concatenate(rows), np.concatenate(cols))),
        shape=(super_node + 1, super_node + 1),
    )
    dist = dijkstra(matrix, directed=True, indices=super_node)
    for i, q in enumerate(scc):
        values[q] = dist[i * n : (i + 1) * n]


class _SingleState:
    """The SCCs of one DFA state (most of them): one fixed backward matrix of the relaxed edges
    plus a row from the extra source to every node, whose entries alone change per state."""

    def __init__(self, edges: _Edges, n: int):
        from scipy.sparse import csr_matrix

        self.edges, self.n = edges, n
        self.dst_letter = edges.dst_letter
        src = edges.src
        change = np.flatnonzero(src[1:] != src[:-1]) + 1
        self.starts = np.concatenate([[0], change]) if len(src) else change
        """First edge of each source (edges are sorted by source)."""
        self.heads = src[self.starts]
        rows = np.concatenate([edges.dst, np.full(n, n)])
        cols = np.concatenate([src, np.arange(n)])
        slots = np.arange(1, len(rows) + 1, dtype=np.float64)  # 1-based: no zero is dropped
        self.matrix = csr_matrix((slots, (rows, cols)), shape=(n + 1, n + 1))
        self.perm = self.matrix.data.astype(np.int64) - 1
        """Edge (or extra-source entry) of each stored entry: (target, source) pairs are
        distinct, so the matrix stored every one of them once."""

    def solve(self, q: int, step: np.ndarray, values: np.ndarray) -> np.ndarray:
        """Values of non-accepting state q (``step``: its DFA row), given the values of every
        state it leads to."""
        from scipy.sparse.csgraph import dijkstra

        edge_next, stutter_next = step[self.dst_letter], step[self.edges.node_letter]
        inside = edge_next == q
        cost = self.edges.cost
        offer = np.where(inside, np.inf, cost + values[edge_next, self.edges.dst])
        seed = np.full(self.n, np.inf)
        if len(self.starts):
            seed[self.heads] = np.minimum.reduceat(offer, self.starts)
        moved = np.flatnonzero(stutter_next != q)  # a stutter that keeps q is a loop
        seed[moved] = np.minimum(seed[moved], values[stutter_next[moved], moved])
        if not np.isfinite(seed).any():
            return seed  # nothing here reaches acceptance
        data = np.concatenate([np.where(inside, cost, np.inf), seed])
        self.matrix.data = data[self.perm]  # inf entries relax nothing
        return dijkstra(self.matrix, directed=True, indices=self.n)[: self.n]


def _sccs_sinks_first(table: np.ndarray) -> list[list[int]]:
    """The DFA's SCCs (states reachable by ``table``), each after every SCC it leads to."""
    succ = [sorted(set(row.tolist())) for row in table]
    index: dict[int, int] = {}
    low: dict[int, int] = {}
    stack: list[int] = []
    on_stack: set[int] = set()
    out: list[list[int]] = []
    for root in range(len(table)):
        if root in index:
            continue
        work = [(root, 0)]  # iterative Tarjan: (state, next successor to look at)
        while work:
            q, i = work.pop()
            if i == 0:
                index[q] = low[q] = len(index)
                stack.append(q)
                on_stack.add(q)
            if i < len(succ[q]):
                work.append((q, i + 1))
                r = succ[q][i]
                if r not in index:
                    work.append((r, 0))
                elif r in on_stack:
                    low[q] = min(low[q], index[r])
                continue
            if work:
                parent = work[-1][0]
                low[parent] = min(low[parent], low[q])
            if low[q] == index[q]:
                scc = []
                while True:
                    r = stack.pop()
                    on_stack.discard(r)
                    scc.append(r)
                    if r == q:
                        break
                out.append(sorted(scc))
    return out
