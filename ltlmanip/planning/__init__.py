"""Task planning: on-the-fly product of an abstraction and a DFA, searched for a guide.

:data:`SEARCHES` maps ``--search`` names to plain functions
``search(abstraction, dfa, weights=None, **opts) -> SearchResult``.
:func:`joint_search` searches the product of a ``JointAbstraction``
(several robots) with ``mode`` ``astar``, ``dijkstra`` or ``wastar``.
"""

from __future__ import annotations

from collections.abc import Callable

from ltlmanip.planning._astar import WASTAR_WEIGHT, SearchContext, astar, wastar
from ltlmanip.planning._budget import DEFAULT_MAX_MEMORY, format_bytes, parse_bytes
from ltlmanip.planning._checker import check_guide, letter_mask
from ltlmanip.planning._dijkstra import dijkstra
from ltlmanip.planning._greedy import gbfs
from ltlmanip.planning._guide import Guide, GuideAction, actions_of
from ltlmanip.planning._heuristic import dfa_states
from ltlmanip.planning._joint import (
    JOINT_MODES,
    JOINT_WASTAR_WEIGHT,
    JointContext,
    JointMode,
    joint_search,
)
from ltlmanip.planning._joint_bound import JointBound
from ltlmanip.planning._product import Q_BITS, Product
from ltlmanip.planning._relaxed import RelaxedGraph
from ltlmanip.planning._result import SearchResult, SearchStats, SearchStatus, build_guide
from ltlmanip.planning._task import plan_task
from ltlmanip.planning._weights import Weights

SEARCHES: dict[str, Callable[..., SearchResult]] = {
    "dijkstra": dijkstra,
    "astar": astar,
    "wastar": wastar,
    "gbfs": gbfs,
}
"""Search registry name -> search function."""


def bind_search(
    name: str, *, weight: float | None = None, max_memory: float | None = DEFAULT_MAX_MEMORY
) -> Callable[..., SearchResult]:
    """Search ``name`` with its options and a new :class:`SearchContext`, for one run.

    The run that calls this (the synergy loop's owner, a CLI invocation)
    owns the context: every call of the returned function reuses it, and
    it goes when the function does. ``weight`` is the bound of ``wastar``.
    """
    from functools import partial

    from ltlmanip.errors import InputError, UnknownNameError

    if name not in SEARCHES:
        raise UnknownNameError("search", name, SEARCHES)
    options: dict[str, object] = {"max_memory": max_memory, "context": SearchContext()}
    if weight is not None:
        if name != "wastar":
            raise InputError(f"--weight {weight:g} needs --search wastar (got --search {name})")
        if not 1.0 <= weight < float("inf"):
            raise InputError(f"--weight must be a number >= 1, got {weight:g}")
        options["weight"] = float(weight)
    return partial(SEARCHES[name], **options)


__all__ = [
    "DEFAULT_MAX_MEMORY",
    "JOINT_MODES",
    "JOINT_WASTAR_WEIGHT",
    "Q_BITS",
    "SEARCHES",
    "WASTAR_WEIGHT",
    "Guide",
    "GuideAction",
    "JointBound",
    "JointContext",
    "JointMode",
    "Product",
    "RelaxedGraph",
    "SearchContext",
    "SearchResult",
    "SearchStats",
    "SearchStatus",
    "Weights",
    "actions_of",
    "astar",
    "bind_search",
    "build_guide",
    "check_guide",
    "dfa_states",
    "dijkstra",
    "format_bytes",
    "gbfs",
    "joint_search",
    "letter_mask",
    "parse_bytes",
    "plan_task",
    "wastar",
]
