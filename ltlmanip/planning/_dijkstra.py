"""Dijkstra over the on-the-fly product (the thesis' task planner, our reference search).

Heap entries are (cost, counter, product node): the counter breaks ties in
generation order, so runs are deterministic. A node is the goal when it is
popped with an accepting DFA state, so the guide has minimum cost.
"""

from __future__ import annotations

import math
from heapq import heappop, heappush
from time import perf_counter

from ltlmanip.abstraction import Abstraction
from ltlmanip.planning._budget import (
    CHECK_EVERY,
    DEFAULT_MAX_MEMORY,
    check_search,
)
from ltlmanip.planning._guide import Guide, actions_of
from ltlmanip.planning._product import Q_BITS, Q_MASK, Product, SteppableDfa
from ltlmanip.planning._result import SearchResult, SearchStats, SearchStatus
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
    pair_of = abstraction.pair_of
    shift = getattr(abstraction, "letter_shift", None)
    letter_of = abstraction.letter
    successors = abstraction.successors
    steps, step, accepting, dead = prod.steps, prod.step, prod.accepting, prod.dead
    inf = math.inf

    start = prod.start()
    best = {start: 0.0}
    parent: dict[int, int] = {}
    heap = [(0.0, 0, start)]
    counter = 1
    expanded = 0
    goal = -1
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
            check_search("dijkstra", prod, deadline, max_memory, len(best), expanded, len(heap))
        u = pn >> Q_BITS
        for v, w in successors(u):
            if over:
                w = over.get((u, v), w)
                if w == inf:
                    continue
            if bans and pair_of(u, v) in bans:
                continue
            letter = v >> shift if shift is not None else letter_of(v)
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
                parent[pv] = pn
                heappush(heap, (nc, counter, pv))
                counter += 1
    return search_result("dijkstra", prod, goal, best, parent, expanded, perf_counter() - t0)


def search_result(
    name: str,
    prod: Product,
    goal: int,
    best: dict[int, float],
    parent: dict[int, int],
    expanded: int,
    elapsed: float,
) -> SearchResult:
    """The result of a product search that stopped at ``goal`` (-1: none found)."""
    abstraction = prod.abstraction.name
    if goal < 0:
        stats = SearchStats(len(best), expanded, elapsed, math.inf)
        return SearchResult(SearchStatus.UNSATISFIABLE, None, stats, name, abstraction)
    guide = build_guide(prod, parent, goal, best[goal])
    stats = SearchStats(len(best), expanded, elapsed, best[goal])
    return SearchResult(SearchStatus.FOUND, guide, stats, name, abstraction)


def build_guide(prod: Product, parent: dict[int, int], goal: int, cost: float) -> Guide:
    """Walk parent links back from ``goal`` and decode the path (shared by every search)."""
    path = [goal]
    while path[-1] in parent:
        path.append(parent[path[-1]])
    path.reverse()
    abstraction = prod.abstraction
    nodes = tuple(p >> Q_BITS for p in path)
    states = tuple(abstraction.decode(u) for u in nodes)
    return Guide(
        product_nodes=tuple(path),
        nodes=nodes,
        states=states,
        dfa_states=tuple(prod.states[p & Q_MASK] for p in path),
        letters=tuple(abstraction.letter(u) for u in nodes),
        cost=cost,
        actions=actions_of(states),
    )
