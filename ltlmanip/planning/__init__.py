"""Task planning: on-the-fly product of an abstraction and a DFA, searched for a guide.

:data:`SEARCHES` maps ``--search`` names to plain functions
``search(abstraction, dfa, weights=None, **opts) -> SearchResult``.
"""

from __future__ import annotations

from collections.abc import Callable

from ltlmanip.planning._astar import WASTAR_WEIGHT, SearchContext, astar, wastar
from ltlmanip.planning._budget import DEFAULT_MAX_MEMORY, format_bytes, parse_bytes
from ltlmanip.planning._checker import check_guide, letter_of
from ltlmanip.planning._dijkstra import build_guide, dijkstra
from ltlmanip.planning._guide import Guide, GuideAction, actions_of
from ltlmanip.planning._product import Q_BITS, Product
from ltlmanip.planning._result import SearchResult, SearchStats, SearchStatus
from ltlmanip.planning._task import plan_task
from ltlmanip.planning._weights import Weights

SEARCHES: dict[str, Callable[..., SearchResult]] = {
    "dijkstra": dijkstra,
    "astar": astar,
    "wastar": wastar,
}
"""Search registry name -> search function."""

__all__ = [
    "DEFAULT_MAX_MEMORY",
    "Q_BITS",
    "SEARCHES",
    "WASTAR_WEIGHT",
    "Guide",
    "GuideAction",
    "Product",
    "SearchContext",
    "SearchResult",
    "SearchStats",
    "SearchStatus",
    "Weights",
    "actions_of",
    "astar",
    "build_guide",
    "check_guide",
    "dijkstra",
    "format_bytes",
    "letter_of",
    "parse_bytes",
    "plan_task",
    "wastar",
]
