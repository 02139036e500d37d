"""What a product search returns: a status, the guide if one exists, statistics."""

from __future__ import annotations

import enum
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Generic, TypeVar

from ltlmanip.abstraction import Abstraction, AbstractState
from ltlmanip.planning._guide import Guide, actions_of
from ltlmanip.planning._product import Q_BITS, Q_MASK, Product


class SearchStatus(enum.Enum):
    FOUND = "found"
    """A guide reaching an accepting DFA state was found."""
    UNSATISFIABLE = "unsatisfiable"
    """No accepting node is reachable: every reachable node was generated (Dijkstra) or
    generated or pruned by a heuristic that proves it cannot reach one (A*: h = inf)."""


@dataclass(frozen=True)
class SearchStats:
    """Counters of one search."""

    generated: int
    """Distinct product nodes generated (|P|), the start included."""
    expanded: int
    """Product nodes popped and expanded."""
    time: float
    """Seconds of wall time in the search."""
    cost: float
    """Cost of the guide (``math.inf`` when none exists)."""
    lower_bound: float | None = None
    """A proven lower bound on the minimum cost (satisficing searches: the admissible
    per-object bound at the start), None when the search proves none beyond its own
    optimality (exact searches) or its weight (bounded ones)."""


S = TypeVar("S")


@dataclass(frozen=True)
class SearchResult(Generic[S]):
    """Outcome of one product search."""

    status: SearchStatus
    guide: Guide[S] | None
    """The guide when ``status`` is FOUND, else None."""
    stats: SearchStats
    search: str = "dijkstra"
    """Registry name of the search that produced this result."""
    abstraction: str = "manip"
    """Registry name of the abstraction searched."""

    @property
    def found(self) -> bool:
        return self.status is SearchStatus.FOUND


def search_result(
    name: str,
    prod: Product,
    goal: int,
    best: dict[int, float],
    parent: dict[int, int],
    expanded: int,
    elapsed: float,
    lower_bound: float | None = None,
    build: Callable[[Any, dict[int, int], int, float], Guide] | None = None,
) -> SearchResult:
    """The result of a product search that stopped at ``goal`` (-1: none found); ``build``
    makes the guide (default :func:`build_guide`)."""
    abstraction = prod.abstraction.name
    found = goal >= 0
    stats = SearchStats(
        generated=len(best),
        expanded=expanded,
        time=elapsed,
        cost=best[goal] if found else math.inf,
        lower_bound=lower_bound if found else None,
    )
    return SearchResult(
        status=SearchStatus.FOUND if found else SearchStatus.UNSATISFIABLE,
        guide=(build or build_guide)(prod, parent, goal, best[goal]) if found else None,
        stats=stats,
        search=name,
        abstraction=abstraction,
    )


def walk_back(parent: dict[int, int], goal: int) -> list[int]:
    """The product path from the start to ``goal``, by parent links."""
    path = [goal]
    while path[-1] in parent:
        path.append(parent[path[-1]])
    path.reverse()
    return path


def build_guide(
    prod: Product[Abstraction], parent: dict[int, int], goal: int, cost: float
) -> Guide[AbstractState]:
    """Walk parent links back from ``goal`` and decode the path (shared by every search)."""
    path = walk_back(parent, goal)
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
