"""Dijkstra over the on-the-fly product (the thesis' task planner, our reference search).

Heap entries are (cost, counter, product node): the counter breaks ties in
generation order, so runs are deterministic. A node is the goal when it is
popped with an accepting DFA state, so the guide has minimum cost.
"""

from __future__ import annotations

from heapq import heappop, heappush
from time import perf_counter

from ltlmanip.abstraction import Abstraction
from ltlmanip.planning._budget import CHECK_EVERY, DEFAULT_MAX_MEMORY, check_search
from ltlmanip.planning._expand import Successors, product_step, successors_of
from ltlmanip.planning._product import Q_BITS, Q_MASK, Product, SteppableDfa
from ltlmanip.planning._result import SearchResult, search_result
from ltlmanip.planning._weights import Weights


def dijkstra(
    abstraction: Abstraction,
    dfa: SteppableDfa,
    weights: Weights | None = None,
    *,
    deadline: float | None = None,
    max_memory: float | None = DEFAULT_MAX_MEMORY,
    context=None,
) -> SearchResult:
    """Minimum-cost guide through abstraction x DFA, or a proof that none exists.

    ``deadline`` is a ``time.perf_counter()`` value; passing it raises
    :class:`~ltlmanip.errors.PlanningTimeoutError` once it is reached.
    ``max_memory`` (bytes, None for no limit) raises
    :class:`~ltlmanip.errors.SearchMemoryError` once the search's estimated
    memory passes it. ``context`` is accepted for a uniform signature and
    unused (Dijkstra keeps nothing between calls).
    """
    t0 = perf_counter()
    prod = Product(abstraction, dfa)
    over = weights.overrides if weights is not None else {}
    bans = weights.banned_ids if weights is not None else frozenset()
    accepting = prod.accepting
    edges = product_step(prod, over, bans)

    start = prod.start()
    best = {start: 0.0}
    parent: dict[int, int] = {}
    heap = [(0.0, 0, start)]
    cache: dict[int, Successors] = {}  # u -> its successor records (u recurs with many q)
    cached = 0
    pairs = bool(bans)
    counter = 1
    expanded = 0
    goal = -1
    # cost: g of pn; pn: product node (u << Q_BITS) | q; pv: a successor, nc: its g
    while heap:
        cost, _, pn = heappop(heap)
        if cost > best[pn]:
            continue
        q = pn & Q_MASK
        if accepting[q]:
            goal = pn
            break
        expanded += 1
        if expanded % CHECK_EVERY == 0:
            check_search(
                "dijkstra", prod, deadline, max_memory, len(best), expanded, len(heap), cached
            )
        u = pn >> Q_BITS
        succ = cache.get(u)
        if succ is None:
            succ = cache[u] = successors_of(abstraction, u, pairs)
            cached += len(succ)
        for pv, w, _, _ in edges(u, q, succ):
            nc = cost + w
            old = best.get(pv)
            if old is None or nc < old:
                best[pv] = nc
                parent[pv] = pn
                heappush(heap, (nc, counter, pv))
                counter += 1
    return search_result("dijkstra", prod, goal, best, parent, expanded, perf_counter() - t0)
