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

from ltlmanip.abstraction import Abstraction
from ltlmanip.planning._product import Q_BITS, Product

Successor = tuple[int, float, int, int, int]
"""(successor v, initial weight, letter of v, relaxed node of v or 0, pair id or -1).

A plain tuple, not a NamedTuple: the searches build and unpack millions of
them, and a NamedTuple's constructor costs several times a tuple display."""
Edge = tuple[int, float, int, int]
"""(product successor ``(v << Q_BITS) | q'``, weight, relaxed node of v, DFA state id q')."""


def successors_of(abstraction: Abstraction, u: int, pairs: bool) -> list[Successor]:
    """The successor records of u without a relaxed node (0); pair ids only if ``pairs``."""
    shift, pair_of = abstraction.letter_shift, abstraction.pair_of
    if pairs:
        return [(v, w, v >> shift, 0, pair_of(u, v)) for v, w in abstraction.successors(u)]
    return [(v, w, v >> shift, 0, -1) for v, w in abstraction.successors(u)]


def product_edges(
    prod: Product,
    u: int,
    q: int,
    succ: list[Successor],
    overrides: dict[tuple[int, int], float],
    bans: frozenset[int],
) -> list[Edge]:
    """The product edges out of (u, q) under the current weights and bans."""
    steps, step, dead = prod.steps, prod.step, prod.dead
    out: list[Edge] = []
    # v: successor, w: its weight, letter: L(v), a: its relaxed node, pair: grasp/place id
    if not overrides and not bans:  # the initial weights: the first search of a run
        for v, w, letter, a, _ in succ:
            q2 = steps.get((letter << Q_BITS) | q)
            if q2 is None:
                q2 = step(q, letter)
            if not dead[q2]:
                out.append(((v << Q_BITS) | q2, w, a, q2))
        return out
    inf = math.inf
    for v, w, letter, a, pair in succ:
        if overrides:
            w = overrides.get((u, v), w)
            if w == inf:
                continue
        if bans and pair in bans:
            continue
        q2 = steps.get((letter << Q_BITS) | q)
        if q2 is None:
            q2 = step(q, letter)
        if dead[q2]:
            continue
        out.append(((v << Q_BITS) | q2, w, a, q2))
    return out
