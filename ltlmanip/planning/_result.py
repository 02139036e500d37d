"""What a product search returns: a status, the guide if one exists, statistics."""

from __future__ import annotations

import enum
from dataclasses import dataclass

from ltlmanip.planning._guide import Guide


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


@dataclass(frozen=True)
class SearchResult:
    """Outcome of one product search."""

    status: SearchStatus
    guide: Guide | None
    """The guide when ``status`` is FOUND, else None."""
    stats: SearchStats
    search: str = "dijkstra"
    """Registry name of the search that produced this result."""
    abstraction: str = "manip"
    """Registry name of the abstraction searched."""

    @property
    def found(self) -> bool:
        return self.status is SearchStatus.FOUND
