"""Search of the joint (several-robot) product: exact (Dijkstra, A*) or bounded (weighted A*).

The same loop as ``_astar.py`` over the product of a
:class:`~ltlmanip.abstraction.JointAbstraction` and a DFA, with its own
expansion because a joint step may grasp or place more than once (one pair
id per robot): a step is dropped when its weight is inf or any of its pairs
is banned. ``mode`` picks the order: ``dijkstra`` (h = 0), ``astar``
(:class:`JointBound`, admissible and consistent: the first accepting node
popped has minimum cost) or ``wastar`` (f = g + W h, no reopening: cost <= W
x the minimum, the argument of ``docs/search.md``).

The bound assumes the synergy loop's rule for joint weights: a weight only
rises from its initial value or becomes inf. A* checks every override
against its step's initial weight and raises ValueError on one below it.

Heap entries are (f, h, counter, node, g): among equal f the deeper node
first, then generation order, so runs are deterministic.
"""

from __future__ import annotations

import math
from heapq import heappop, heappush
from time import perf_counter
from typing import Literal

from ltlmanip.abstraction import JointAbstraction, JointState, joint_steps
from ltlmanip.planning._budget import CHECK_EVERY, DEFAULT_MAX_MEMORY, check_search
from ltlmanip.planning._guide import Guide
from ltlmanip.planning._joint_bound import JointBound
from ltlmanip.planning._product import Q_BITS, Q_MASK, Product, SteppableDfa
from ltlmanip.planning._result import SearchResult, search_result, walk_back
from ltlmanip.planning._weights import Weights

JointMode = Literal["astar", "dijkstra", "wastar"]
JOINT_MODES: tuple[JointMode, ...] = ("astar", "dijkstra", "wastar")
JOINT_WASTAR_WEIGHT = 2.0
"""Default bound of ``mode="wastar"``: cost at most 2 x the minimum."""


class JointContext:
    """What the joint searches of one run share: create one per run, pass it as ``context=``.

    It keeps, for the last (abstraction, DFA) pair, the product's DFA-step
    memo, the heuristic of the last set of bans, and the overrides already
    checked against their initial weights. Successors are not kept: a joint
    node has about a hundred, and keeping them for every expanded node cost
    more memory than generating them again costs time.
    """

    def __init__(self) -> None:
        self.product: Product[JointAbstraction] | None = None
        self.bound: JointBound | None = None
        self.checked: set[tuple[tuple[int, int], float]] = set()
        """(transition, weight) overrides already found at or above the initial weight."""
        self.searches = 0

    def get(self, abstraction: JointAbstraction, dfa: SteppableDfa) -> Product[JointAbstraction]:
        """The product of this pair; a new pair drops what the context held."""
        prod = self.product
        if prod is None or prod.abstraction is not abstraction or prod.dfa is not dfa:
            prod = self.product = Product(abstraction, dfa)
            self.bound, self.checked = None, set()
        return prod

    def bound_for(self, bans: frozenset[int]) -> JointBound:
        """The heuristic under these bans (rebuilt when they change)."""
        prod = self.product
        assert prod is not None
        if self.bound is None or self.bound.bans != bans:
            self.bound = JointBound(prod.abstraction, prod.dfa, bans)
        return self.bound


def joint_search(
    abstraction: JointAbstraction,
    dfa: SteppableDfa,
    weights: Weights | None = None,
    *,
    mode: JointMode = "astar",
    weight: float | None = None,
    deadline: float | None = None,
    max_memory: float | None = DEFAULT_MAX_MEMORY,
    context: JointContext | None = None,
) -> SearchResult[JointState]:
    """Minimum-cost joint guide (``astar``, ``dijkstra``) or one within ``weight`` x the
    minimum (``wastar``, default :data:`JOINT_WASTAR_WEIGHT`), or a proof that none exists.

    ``deadline`` (a ``time.perf_counter()`` value) and ``max_memory`` (bytes, None for no
    limit) raise :class:`~ltlmanip.errors.PlanningTimeoutError` and
    :class:`~ltlmanip.errors.SearchMemoryError` as the one-robot searches do.
    """
    from ltlmanip.errors import UnknownNameError

    if mode not in JOINT_MODES:
        raise UnknownNameError("joint search mode", mode, JOINT_MODES)
    if weight is not None and mode != "wastar":
        raise ValueError(f"weight {weight:g} needs mode='wastar' (got {mode!r})")
    wh = (JOINT_WASTAR_WEIGHT if weight is None else weight) if mode == "wastar" else 1.0
    if not 1.0 <= wh < math.inf:
        raise ValueError(f"the heuristic weight must be >= 1 and finite, got {wh!r}")
    t0 = perf_counter()
    ctx = context if context is not None else JointContext()
    prod = ctx.get(abstraction, dfa)
    over = weights.overrides if weights is not None else {}
    bans = weights.banned_ids if weights is not None else frozenset()
    bound = None
    if mode != "dijkstra":
        _check_raised(ctx, abstraction, over)
        bound = ctx.bound_for(frozenset(bans))
    name = f"joint-{mode}"
    goal, best, parent, expanded = _run(prod, over, bans, bound, wh, name, deadline, max_memory)
    ctx.searches += 1
    return search_result(
        name, prod, goal, best, parent, expanded, perf_counter() - t0, build=build_joint_guide
    )


def _check_raised(ctx: JointContext, abstraction: JointAbstraction, over) -> None:
    """ValueError for an override below its step's initial weight (the bound needs none)."""
    for key, w in over.items():
        if (key, w) in ctx.checked:
            continue
        u, v = key
        initial = next((x for s, x in abstraction.successors(u) if s == v), None)
        if initial is not None and w < initial:
            raise ValueError(
                f"joint A* needs weights at or above their initial value: transition "
                f"{key} has {w:g} < {initial:g} (use mode='dijkstra')"
            )
        ctx.checked.add((key, w))


def _run(prod, over, bans, bound, wh: float, name: str, deadline, max_memory):
    transitions, shift = prod.abstraction.transitions, prod.abstraction.letter_shift
    accepting, dead, states, steps, step = (
        prod.accepting,
        prod.dead,
        prod.states,
        prod.steps,
        prod.step,
    )
    inf, qb = math.inf, Q_BITS
    reopen = wh == 1.0  # with a consistent h, A* never finds a cheaper path to a closed node
    start = prod.start()
    h0 = bound(start >> qb, states[start & Q_MASK]) if bound is not None else 0.0
    best = {start: 0.0}
    parent: dict[int, int] = {}
    closed: set[int] = set()
    heap = [(wh * h0, h0, 0, start, 0.0)] if h0 < inf else []
    counter = 1
    expanded = 0
    # pn: product node (u << Q_BITS) | q, cost: its g; v, w, pairs: a joint successor, its
    # initial weight and pair ids; q2: its DFA state id; pv, nc: the product successor, its g
    while heap:
        _, _, _, pn, cost = heappop(heap)
        if cost > best[pn]:
            continue
        q = pn & Q_MASK
        if accepting[q]:
            return pn, best, parent, expanded
        if not reopen:
            if pn in closed:
                continue
            closed.add(pn)
        expanded += 1
        if expanded % CHECK_EVERY == 0:
            check_search(name, prod, deadline, max_memory, len(best), expanded, len(heap))
        u = pn >> qb
        for v, w, pairs in transitions(u):
            if over:
                w = over.get((u, v), w)
                if w == inf:
                    continue
            if bans and pairs and any(p in bans for p in pairs):
                continue
            key = ((v >> shift) << qb) | q
            q2 = steps.get(key)
            if q2 is None:
                q2 = step(q, v >> shift)
            if dead[q2]:
                continue
            pv = (v << qb) | q2
            nc = cost + w
            old = best.get(pv)
            if old is None or nc < old:
                if not reopen and pv in closed:
                    continue
                best[pv] = nc
                h = bound(v, states[q2]) if bound is not None else 0.0
                if h == inf:
                    continue
                parent[pv] = pn
                heappush(heap, (nc + wh * h, h, counter, pv, nc))
                counter += 1
    return -1, best, parent, expanded


def build_joint_guide(
    prod: Product[JointAbstraction], parent: dict[int, int], goal: int, cost: float
) -> Guide[JointState]:
    """The joint guide ending at ``goal``: decoded states and what each step does."""
    path = walk_back(parent, goal)
    abstraction = prod.abstraction
    nodes = tuple(p >> Q_BITS for p in path)
    return Guide(
        product_nodes=tuple(path),
        nodes=nodes,
        states=tuple(abstraction.decode(u) for u in nodes),
        dfa_states=tuple(prod.states[p & Q_MASK] for p in path),
        letters=tuple(abstraction.letter(u) for u in nodes),
        cost=cost,
        actions=(),
        steps=joint_steps(abstraction, nodes),
    )
