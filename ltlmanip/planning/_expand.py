"""The expansion step every product search shares: weights, bans, the DFA step, dead states.

A search hands :func:`product_edges` the successor records of an abstraction
node u (see :data:`Successor`) and the DFA state id q of the product node it
expands; it gets back the product edges that survive: the transition's
current weight (an override, else the initial one; ``inf`` drops it), no
banned grasp or place, and a DFA successor that is not the rejecting sink.
Dijkstra, A* and weighted A* differ only in how they order and keep what
this returns.
"""

from __future__ import annotations

import math
from collections.abc import Callable

from ltlmanip.abstraction import Abstraction
from ltlmanip.planning._product import Q_BITS, Product

Successor = tuple[int, float, int, int, int]
"""(successor v << Q_BITS, initial weight, letter of v << Q_BITS, relaxed node of v or 0,
pair id or -1): the shifts are done once, when the record is made.

A plain tuple, not a NamedTuple: the searches build and unpack millions of
them, and a NamedTuple's constructor costs several times a tuple display."""
Successors = tuple[Successor, ...]
"""The records of one node's successors: a tuple, not a list, because searches keep them for
every expanded node and the garbage collector stops tracking a tuple of plain numbers (it
scans every list, at each collection)."""
Edge = tuple[int, float, int, int]
"""(product successor ``(v << Q_BITS) | q'``, weight, relaxed node of v, DFA state id q')."""
EdgesOf = Callable[[int, int, Successors], list[Edge]]
"""``edges(u, q, successor records of u)``: the product edges out of (u, q)."""


def successors_of(abstraction: Abstraction, u: int, pairs: bool) -> Successors:
    """The successor records of u without a relaxed node (0); pair ids only if ``pairs``."""
    shift, pair_of, out = abstraction.letter_shift, abstraction.pair_of, Q_BITS
    if pairs:
        return tuple(
            [
                (v << out, w, (v >> shift) << out, 0, pair_of(u, v))
                for v, w in abstraction.successors(u)
            ]
        )
    return tuple([(v << out, w, (v >> shift) << out, 0, -1) for v, w in abstraction.successors(u)])


def product_step(
    prod: Product, overrides: dict[tuple[int, int], float], bans: frozenset[int]
) -> EdgesOf:
    """The expansion step of one search: the product edges out of (u, q) under these
    weights and bans (the closure binds them once, not per expansion)."""
    steps, step, dead = prod.steps, prod.step, prod.dead
    inf = math.inf

    # vs: successor << Q_BITS, w: its weight, lk: L(v) << Q_BITS, a: its relaxed node,
    # pair: its grasp/place id
    def initial(u: int, q: int, succ: Successors) -> list[Edge]:
        out: list[Edge] = []
        for vs, w, lk, a, _ in succ:
            q2 = steps.get(lk | q)
            if q2 is None:
                q2 = step(q, lk >> Q_BITS)
            if not dead[q2]:
                out.append((vs | q2, w, a, q2))
        return out

    def weighted(u: int, q: int, succ: Successors) -> list[Edge]:
        out: list[Edge] = []
        for vs, w, lk, a, pair in succ:
            if overrides:
                w = overrides.get((u, vs >> Q_BITS), w)
                if w == inf:
                    continue
            if bans and pair in bans:
                continue
            q2 = steps.get(lk | q)
            if q2 is None:
                q2 = step(q, lk >> Q_BITS)
            if dead[q2]:
                continue
            out.append((vs | q2, w, a, q2))
        return out

    return weighted if overrides or bans else initial
