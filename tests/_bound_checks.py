"""A product heuristic checked edge by edge (the per-object bounds' consistency walk)."""

from __future__ import annotations

import math
from collections.abc import Callable

from ltlmanip.planning._product import Q_BITS, Q_MASK


def assert_consistent(graph, prod, weights, h: Callable[[int], float], limit: int = 3000) -> None:
    """On every product edge reachable from the start (up to ``limit`` nodes, depth first):
    h(s) <= w + h(s') under ``weights``, and h = 0 on every accepting node."""
    start = prod.start()
    seen, stack = {start}, [start]
    while stack and len(seen) < limit:
        pn = stack.pop()
        u, q = pn >> Q_BITS, pn & Q_MASK
        if prod.accepting[q]:
            assert h(pn) == 0.0, graph.decode(u)
            continue
        for v, _ in graph.successors(u):
            w = weights.weight(u, v)
            if w == math.inf:
                continue
            pv = (v << Q_BITS) | prod.step(q, graph.letter(v))
            assert h(pn) <= w + h(pv) + 1e-9, (graph.decode(u), graph.decode(v), prod.states[q])
            if pv not in seen:
                seen.add(pv)
                stack.append(pv)
