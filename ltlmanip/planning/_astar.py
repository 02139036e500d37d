"""A* and bounded-suboptimal weighted A* over the on-the-fly product.

Heap entries are (f, h, counter, node, g): among equal f the deeper node
(smaller h) comes first, then generation order, so runs are deterministic.
With the consistent :class:`ProductHeuristic` the first accepting node
popped has minimum cost, the same as :func:`dijkstra`'s.

With ``weight`` w > 1 (``f = g + w h``) on the relaxed product each node
is expanded at most once: a cheaper path found to an already expanded node
is ignored, not reopened. With a consistent h this still returns a guide of
cost <= w x the minimum (Likhachev et al., ARA*, 2003; proof in
``docs/search.md``), and it bounds the work by the number of distinct
nodes. On the per-object bound, whose cycle term is admissible but not
consistent, every search reopens, which keeps the same guarantee.

Reuse: the caller that owns a run (the synergy loop, a CLI invocation)
creates one :class:`SearchContext` and passes it as ``context=`` to every
search of the run. It keeps, per (abstraction, DFA) pair, the heuristic
(relaxed product distances, repaired where weights dropped, rebuilt when
pairs are banned), the product's DFA-step memo and every expanded node's
successor list (successor, initial weight, letter, relaxed node, pair id),
so a later search re-expands a node with list reads instead of
abstraction calls. Without a context a search builds everything afresh.
"""

from __future__ import annotations

import math
from heapq import heappop, heappush
from time import perf_counter
from typing import TYPE_CHECKING, Literal

from ltlmanip.abstraction import Abstraction
from ltlmanip.planning._budget import (
    CHECK_EVERY,
    DEFAULT_MAX_MEMORY,
    NO_LIMITS,
    BuildLimits,
    check_search,
    problem_size,
)
from ltlmanip.planning._expand import Successors, product_step
from ltlmanip.planning._moves import ProductBound
from ltlmanip.planning._objects import ObjectModel
from ltlmanip.planning._product import Q_BITS, Q_MASK, Product, SteppableDfa
from ltlmanip.planning._residual import ResidualBound
from ltlmanip.planning._result import SearchResult, search_result
from ltlmanip.planning._weights import Weights

if TYPE_CHECKING:
    from ltlmanip.planning._heuristic import ProductHeuristic

WASTAR_WEIGHT = 2.0
"""Default heuristic weight of ``wastar``: guides cost at most 2x the minimum."""
RELAXED_CONFIGS = 5_000
"""Bound on (label classes + 1) ** named objects, the relaxed product's configs at most, up
to which A* uses the relaxed product (:class:`ProductHeuristic`); past it the per-object
bound (:func:`per_object_bound`), whose size does not grow with the arrangements. Below it
the relaxed product is small and at least as tight."""


def relaxed_configs(abstraction: Abstraction) -> int:
    """(label classes + 1) ** named objects: at least the relaxed graph's configs."""
    lay = abstraction.layout
    named = [i for i, row in enumerate(lay.masks) if any(row)]
    classes = {tuple(lay.masks[i][loc] for i in named) for loc in range(len(lay.location_names))}
    return (len(classes) + 1) ** len(named)


HeuristicChoice = Literal["auto", "relaxed", "objects"]
"""Which heuristic A* uses: chosen by size (:func:`use_objects`), or one forced (tests)."""


def use_objects(abstraction: Abstraction, choice: HeuristicChoice) -> bool:
    """Whether A* takes the per-object bound: forced, or (``auto``) a large relaxed product."""
    if choice != "auto":
        return choice == "objects"
    return relaxed_configs(abstraction) > RELAXED_CONFIGS


def per_object_bound(abstraction: Abstraction, dfa: SteppableDfa) -> ProductBound:
    """The per-object bound of this pair, the one place that chooses its source: the minimal
    DFA's guards (:class:`ObjectModel`) where they are known, else the residual formulas of
    a lazily stepped DFA's states (:class:`ResidualBound`). Both admissible and consistent;
    A* and ``gbfs`` both take it."""
    from ltlmanip.automaton import Dfa

    if isinstance(dfa, Dfa):
        return ObjectModel(abstraction, dfa)
    return ResidualBound(abstraction, dfa)  # type: ignore[arg-type]


class SharedSearch:
    """What the searches of one (abstraction, DFA) pair share across calls."""

    def __init__(
        self,
        abstraction: Abstraction,
        dfa: SteppableDfa,
        limits: BuildLimits = NO_LIMITS,
        choice: HeuristicChoice = "auto",
    ):
        self.abstraction = abstraction
        self.dfa = dfa
        self.product = Product(abstraction, dfa)
        self.objects: ProductBound | None = None
        """The per-object bound, when chosen (:func:`use_objects`), else None."""
        self.heuristic: ProductHeuristic | None = None
        """The relaxed product, when chosen, else None."""
        if use_objects(abstraction, choice):
            self.objects = per_object_bound(abstraction, dfa)
        else:  # here, not at the top: it needs numpy, the per-object bound does not
            from ltlmanip.planning._heuristic import ProductHeuristic

            self.heuristic = ProductHeuristic(abstraction, dfa, limits)
        self.successors: dict[int, Successors] = {}
        """Expanded abstraction node -> its successors."""
        self.cached = 0
        """Successor entries held in :attr:`successors` (for the memory budget)."""
        self.rows: list[int] = []
        """Product DFA-state id -> offset of its row in the heuristic's values."""

    def row(self, q: int) -> int:
        """Offset into ``heuristic.values`` of product DFA-state id ``q``."""
        rows, h = self.rows, self.heuristic
        assert h is not None
        while len(rows) <= q:
            rows.append(h.state_index[self.product.states[len(rows)]] * h.num_nodes)
        return rows[q]

    def expand(self, u: int) -> Successors:
        abstraction = self.abstraction
        shift, pair_of, qb = abstraction.letter_shift, abstraction.pair_of, Q_BITS
        alpha = self.heuristic.alpha if self.heuristic is not None else lambda v: 0
        out = tuple(
            [
                (v << qb, w, (v >> shift) << qb, alpha(v), pair_of(u, v))
                for v, w in abstraction.successors(u)
            ]
        )
        self.successors[u] = out
        self.cached += len(out)
        return out


class SearchContext:
    """The search state one run owns: create one per run, pass it as ``context=``.

    It holds the :class:`SharedSearch` of the last (abstraction, DFA) pair
    searched, so a run that changes neither reuses it, and nothing outlives
    the run that created the context.
    """

    def __init__(self, heuristic: HeuristicChoice = "auto") -> None:
        self.heuristic = heuristic
        """A*'s heuristic: ``auto`` chooses by size; ``relaxed``/``objects`` force one."""
        self.shared: SharedSearch | None = None
        """The reused state, None until the first search."""
        self._objects: tuple[Abstraction, SteppableDfa, ProductBound, Product] | None = None
        self.searches = 0
        """Searches run with this context."""

    def get(
        self, abstraction: Abstraction, dfa: SteppableDfa, limits: BuildLimits = NO_LIMITS
    ) -> SharedSearch:
        """The shared state of this (abstraction, DFA) pair, built on first use (within
        ``limits``: the first search's deadline and memory budget)."""
        shared = self.shared
        if shared is None or shared.abstraction is not abstraction or shared.dfa is not dfa:
            shared = self.shared = SharedSearch(abstraction, dfa, limits, self.heuristic)
        return shared

    def objects(self, abstraction: Abstraction, dfa: SteppableDfa) -> tuple[ProductBound, Product]:
        """The per-object bound (:func:`per_object_bound`) and product of this pair (greedy
        search), built on first use."""
        found = self._objects
        if found is None or found[0] is not abstraction or found[1] is not dfa:
            found = self._objects = (
                abstraction,
                dfa,
                per_object_bound(abstraction, dfa),
                Product(abstraction, dfa),
            )
        return found[2], found[3]


def astar(
    abstraction: Abstraction,
    dfa: SteppableDfa,
    weights: Weights | None = None,
    *,
    weight: float = 1.0,
    deadline: float | None = None,
    max_memory: float | None = DEFAULT_MAX_MEMORY,
    context: SearchContext | None = None,
) -> SearchResult:
    """Minimum-cost guide (``weight`` 1) or one within ``weight`` x the minimum.

    ``deadline`` is a ``time.perf_counter()`` value; passing it raises
    :class:`~ltlmanip.errors.PlanningTimeoutError` once it is reached.
    ``max_memory`` (bytes, None for no limit) raises
    :class:`~ltlmanip.errors.SearchMemoryError` when the estimated memory
    of the search passes it. ``context`` carries reusable work between the
    searches of one run (see :class:`SearchContext`).
    """
    if not weight >= 1.0 or weight == math.inf:
        raise ValueError(f"the heuristic weight must be >= 1 and finite, got {weight!r}")
    t0 = perf_counter()
    ctx = context if context is not None else SearchContext()
    limits = BuildLimits(deadline, max_memory, problem_size(abstraction))
    shared = ctx.get(abstraction, dfa, limits)
    over = weights.overrides if weights is not None else {}
    bans = weights.banned_ids if weights is not None else frozenset()
    if shared.heuristic is not None:
        shared.heuristic.sync(over, bans, limits)
    elif shared.objects is not None:
        shared.objects.sync(over)  # bans and raised weights keep it a lower bound
    name = "astar" if weight == 1.0 else "wastar"
    goal, best, parent, expanded = _run(shared, over, bans, weight, deadline, max_memory, name)
    ctx.searches += 1
    return search_result(name, shared.product, goal, best, parent, expanded, perf_counter() - t0)


def wastar(
    abstraction: Abstraction,
    dfa: SteppableDfa,
    weights: Weights | None = None,
    *,
    weight: float = WASTAR_WEIGHT,
    deadline: float | None = None,
    max_memory: float | None = DEFAULT_MAX_MEMORY,
    context: SearchContext | None = None,
) -> SearchResult:
    """Weighted A*: a guide costing at most ``weight`` (default 2) x the minimum."""
    return astar(
        abstraction,
        dfa,
        weights,
        weight=weight,
        deadline=deadline,
        max_memory=max_memory,
        context=context,
    )


def _run(shared: SharedSearch, over, bans, wh: float, deadline, max_memory, name: str):
    prod = shared.product
    cache, expand, row = shared.successors, shared.expand, shared.row
    accepting, states = prod.accepting, prod.states
    edges = product_step(prod, over, bans)
    inf = math.inf
    # A*, and any search on the per-object bound with its cycle term (admissible, not
    # consistent), reopens a node when a cheaper path to it turns up: that keeps A* exact and
    # weighted A* within its weight. Weighted A* on the consistent relaxed product does not.
    reopen = wh == 1.0 or shared.objects is not None

    start = prod.start()
    if shared.heuristic is not None:
        values = shared.heuristic.values
        bound = None
        h0 = values[row(start & Q_MASK) + shared.heuristic.alpha(start >> Q_BITS)]
    else:
        assert shared.objects is not None
        values, bound = [], shared.objects.cycle_bound
        h0 = bound(start >> Q_BITS, states[start & Q_MASK])
    best = {start: 0.0}
    parent: dict[int, int] = {}
    closed: set[int] = set()
    heap = [(wh * h0, h0, 0, start, 0.0)] if h0 < inf else []
    counter = 1
    expanded = 0
    # pn: product node (u << Q_BITS) | q, cost: its g; pv, nc: a successor and its g;
    # a: the successor's relaxed node, q2: its DFA state id, h: its heuristic value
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
            check_search(
                name, prod, deadline, max_memory, len(best), expanded, len(heap), shared.cached
            )
        u = pn >> Q_BITS
        succ = cache.get(u)
        if succ is None:
            succ = expand(u)
        for pv, w, a, q2 in edges(u, q, succ):
            nc = cost + w
            old = best.get(pv)
            if old is None or nc < old:
                if not reopen and pv in closed:
                    continue
                best[pv] = nc
                h = values[row(q2) + a] if bound is None else bound(pv >> Q_BITS, states[q2])
                if h == inf:
                    continue
                parent[pv] = pn
                heappush(heap, (nc + wh * h, h, counter, pv, nc))
                counter += 1
    return -1, best, parent, expanded
