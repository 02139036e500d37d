"""The ``--search`` registry and :func:`bind_search`, which binds one run's options."""

from __future__ import annotations

from collections.abc import Callable

from ltlmanip.planning._astar import SearchContext, astar, wastar
from ltlmanip.planning._budget import DEFAULT_MAX_MEMORY
from ltlmanip.planning._dijkstra import dijkstra
from ltlmanip.planning._greedy import gbfs
from ltlmanip.planning._result import SearchResult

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
