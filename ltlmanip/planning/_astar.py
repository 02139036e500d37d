"""A* (and weighted A*) over the on-the-fly product, reusing its work across synergy iterations.

Heap entries are (f, h, counter, node, g): among equal f the deeper node
(smaller h) comes first, then generation order, so runs are deterministic.
With the consistent :class:`ProductHeuristic` the first accepting node
popped has minimum cost, the same as :func:`dijkstra`'s. With ``weight`` w > 1
(``f = g + w h``, nodes reopened when a cheaper path shows up) the guide
costs at most w times the minimum.

Reuse: the synergy loop calls ``search(abstraction, dfa, weights)`` once per
iteration with the same objects. A :class:`SearchContext` per (abstraction,
DFA) keeps the heuristic (relaxed product distances, repaired only where
weights dropped), the product's DFA-step memo and every expanded node's
successor list (successor, initial weight, letter, relaxed node), so a later
iteration re-expands a node with list reads instead of abstraction calls.
The context is held weakly by the abstraction object, so it goes when the
run's abstraction does; :func:`search_context` returns it for inspection.
"""

from __future__ import annotations

import math
import weakref
from heapq import heappop, heappush
from time import perf_counter

from ltlmanip.abstraction import Abstraction
from ltlmanip.errors import PlanningTimeoutError
from ltlmanip.planning._dijkstra import _CHECK_EVERY, search_result
from ltlmanip.planning._heuristic import ProductHeuristic
from ltlmanip.planning._product import Q_BITS, Q_MASK, Product, SteppableDfa
from ltlmanip.planning._result import SearchResult
from ltlmanip.planning._weights import Weights

WASTAR_WEIGHT = 2.0
"""Heuristic weight of the ``wastar`` registry entry: guides cost at most 2x the minimum."""


class SearchContext:
    """What one (abstraction, DFA) pair's searches share across calls."""

    def __init__(self, abstraction: Abstraction, dfa: SteppableDfa):
        t0 = perf_counter()
        self.dfa = dfa
        self.product = Product(abstraction, dfa)
        self.heuristic = ProductHeuristic(abstraction, dfa)
        self.successors: dict[int, list[tuple[int, float, int, int]]] = {}
        """Expanded abstraction node -> [(successor, initial weight, letter, relaxed node)]."""
        self.rows: list[int] = []
        """Product DFA-state id -> offset of its row in the heuristic's values."""
        self.build_time = perf_counter() - t0
        """Seconds spent building the heuristic (charged to the first search)."""
        self.searches = 0

    def row(self, q: int) -> int:
        """Offset into ``heuristic.values`` of product DFA-state id ``q``."""
        rows, h = self.rows, self.heuristic
        while len(rows) <= q:
            rows.append(h.state_index[self.product.states[len(rows)]] * h.num_nodes)
        return rows[q]

    def expand(self, u: int) -> list[tuple[int, float, int, int]]:
        abstraction, alpha = self.product.abstraction, self.heuristic.alpha
        letter = abstraction.letter
        out = [(v, w, letter(v), alpha(v)) for v, w in abstraction.successors(u)]
        self.successors[u] = out
        return out


_CONTEXTS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def search_context(abstraction: Abstraction, dfa: SteppableDfa) -> SearchContext:
    """The shared context of this (abstraction, DFA) pair, built on first use."""
    ctx = _CONTEXTS.get(abstraction)
    if ctx is None or ctx.dfa is not dfa:
        ctx = _CONTEXTS[abstraction] = SearchContext(abstraction, dfa)
    return ctx


def astar(
    abstraction: Abstraction,
    dfa: SteppableDfa,
    weights: Weights | None = None,
    *,
    weight: float = 1.0,
    deadline: float | None = None,
) -> SearchResult:
    """Minimum-cost guide (``weight`` 1) or one within ``weight`` x the minimum.

    ``deadline`` is a ``time.perf_counter()`` value; passing it raises
    :class:`~ltlmanip.errors.PlanningTimeoutError` once it is reached.
    """
    if not weight >= 1.0:
        raise ValueError(f"the heuristic weight must be >= 1, got {weight!r}")
    t0 = perf_counter()
    ctx = search_context(abstraction, dfa)
    over = weights.overrides if weights is not None else {}
    ctx.heuristic.sync(over)
    goal, best, parent, expanded = _run(ctx, over, weight, deadline)
    ctx.searches += 1
    name = "astar" if weight == 1.0 else "wastar"
    return search_result(name, ctx.product, goal, best, parent, expanded, perf_counter() - t0)


def wastar(
    abstraction: Abstraction,
    dfa: SteppableDfa,
    weights: Weights | None = None,
    *,
    weight: float = WASTAR_WEIGHT,
    deadline: float | None = None,
) -> SearchResult:
    """Weighted A*: a guide costing at most ``weight`` (default 2) x the minimum."""
    return astar(abstraction, dfa, weights, weight=weight, deadline=deadline)


def _run(ctx: SearchContext, over, wh: float, deadline: float | None):
    prod = ctx.product
    values = ctx.heuristic.values
    cache, expand, row = ctx.successors, ctx.expand, ctx.row
    steps, step, accepting, dead = prod.steps, prod.step, prod.accepting, prod.dead
    inf = math.inf

    start = prod.start()
    h0 = values[row(start & Q_MASK) + ctx.heuristic.alpha(start >> Q_BITS)]
    best = {start: 0.0}
    parent: dict[int, int] = {}
    heap = [(wh * h0, h0, 0, start, 0.0)] if h0 < inf else []
    counter = 1
    expanded = 0
    while heap:
        _, _, _, pn, cost = heappop(heap)
        if cost > best[pn]:
            continue
        q = pn & Q_MASK
        if accepting[q]:
            return pn, best, parent, expanded
        expanded += 1
        if deadline is not None and expanded % _CHECK_EVERY == 0 and perf_counter() > deadline:
            raise PlanningTimeoutError(
                f"product search ran out of time after {len(best)} nodes generated"
            )
        u = pn >> Q_BITS
        succ = cache.get(u)
        if succ is None:
            succ = expand(u)
        for v, w, letter, a in succ:
            if over:
                w = over.get((u, v), w)
                if w == inf:
                    continue
            q2 = steps.get((letter << Q_BITS) | q)
            if q2 is None:
                q2 = step(q, letter)
            if dead[q2]:
                continue
            pv = (v << Q_BITS) | q2
            nc = cost + w
            old = best.get(pv)
            if old is None or nc < old:
                best[pv] = nc
                h = values[row(q2) + a]
                if h == inf:
                    continue
                parent[pv] = pn
                heappush(heap, (nc + wh * h, h, counter, pv, nc))
                counter += 1
    return -1, best, parent, expanded
