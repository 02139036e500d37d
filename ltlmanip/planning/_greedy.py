"""Greedy best-first search over the product: a first guide fast, with a proven cost bound.

``gbfs`` orders the open list by h alone, the per-object bound
(:func:`~ltlmanip.planning._astar.per_object_bound`: read from the minimal
DFA's guards, or from a lazily stepped DFA's residual formulas; ties:
smaller g, then generation order), never reopens a node, and stops at the
first accepting node popped. Ignoring g makes it greedy: its guide is not
minimal, but the result carries the bound at the start
(``stats.lower_bound``), so the caller knows how far from the minimum it
can be at most. Nothing it needs grows with the arrangements of the named
objects, nor with the minimal DFA of a lazily stepped spec, so it answers
specs that name many objects, where A*'s relaxed product does not fit.
"""

from __future__ import annotations

import math
from heapq import heappop, heappush
from time import perf_counter

from ltlmanip.abstraction import Abstraction
from ltlmanip.planning._budget import CHECK_EVERY, DEFAULT_MAX_MEMORY, check_search
from ltlmanip.planning._expand import product_step, successors_of
from ltlmanip.planning._product import Q_BITS, Q_MASK, SteppableDfa
from ltlmanip.planning._result import SearchResult, search_result
from ltlmanip.planning._weights import Weights


def gbfs(
    abstraction: Abstraction,
    dfa: SteppableDfa,
    weights: Weights | None = None,
    *,
    deadline: float | None = None,
    max_memory: float | None = DEFAULT_MAX_MEMORY,
    context=None,
) -> SearchResult:
    """A guide found greedily (not minimal), with a proven lower bound on the minimum.

    ``deadline``, ``max_memory`` and ``context`` as for :func:`astar`.
    """
    from ltlmanip.planning._astar import SearchContext

    t0 = perf_counter()
    ctx = context if context is not None else SearchContext()
    model, prod = ctx.objects(abstraction, dfa)
    over = weights.overrides if weights is not None else {}
    bans = weights.banned_ids if weights is not None else frozenset()
    model.sync(over)
    h_of, states, accepting = model.cycle_bound, prod.states, prod.accepting
    inf = math.inf
    pairs = bool(bans)
    edges = product_step(prod, over, bans)

    start = prod.start()
    h0 = bound = h_of(start >> Q_BITS, states[start & Q_MASK])
    best = {start: 0.0}
    parent: dict[int, int] = {}
    closed: set[int] = set()
    heap = [(h0, 0.0, 0, start)] if h0 < inf else []
    counter = 1
    expanded = 0
    goal = -1
    # pn: product node (u << Q_BITS) | q; pv: a successor, nc: its g, h: its bound
    while heap:
        _, _, _, pn = heappop(heap)
        if pn in closed:
            continue
        closed.add(pn)
        q = pn & Q_MASK
        if accepting[q]:
            goal = pn
            break
        expanded += 1
        if expanded % CHECK_EVERY == 0:
            check_search("gbfs", prod, deadline, max_memory, len(best), expanded, len(heap))
        u = pn >> Q_BITS
        cost = best[pn]
        succ = successors_of(abstraction, u, pairs)
        for pv, w, _, q2 in edges(u, q, succ):
            nc = cost + w
            old = best.get(pv)
            if old is not None and (nc >= old or pv in closed):
                continue
            best[pv] = nc
            parent[pv] = pn
            h = h_of(pv >> Q_BITS, states[q2])
            if h == inf:  # proven dead: no DFA path of cubes the scene can satisfy
                continue
            heappush(heap, (h, nc, counter, pv))
            counter += 1
    ctx.searches += 1
    elapsed = perf_counter() - t0
    return search_result("gbfs", prod, goal, best, parent, expanded, elapsed, bound)
