"""One call from (scene, formula) to a checked first guide at initial weights."""

from __future__ import annotations

from typing import Literal

from ltlmanip.planning._budget import DEFAULT_MAX_MEMORY
from ltlmanip.planning._result import SearchResult
from ltlmanip.scene import Scene


def plan_task(
    scene: Scene,
    formula,
    *,
    abstraction: Literal["manip", "naive"] | str = "manip",
    search: str = "dijkstra",
    dfa=None,
    weight: float | None = None,
    max_memory: float | None = DEFAULT_MAX_MEMORY,
) -> SearchResult:
    """Build the DFA of ``formula`` (unless given) and search the product once.

    ``weight`` is the bound of ``wastar``; ``max_memory`` the search's budget
    in bytes. A found guide is replayed by :func:`check_guide` before it is
    returned.
    """
    from ltlmanip.abstraction import ABSTRACTIONS
    from ltlmanip.errors import UnknownNameError
    from ltlmanip.planning import SEARCHES, bind_search
    from ltlmanip.planning._checker import check_guide

    if abstraction not in ABSTRACTIONS:
        raise UnknownNameError("abstraction", abstraction, ABSTRACTIONS)
    if search not in SEARCHES:
        raise UnknownNameError("search", search, SEARCHES)
    if dfa is None:
        from ltlmanip.automaton import build_dfa

        dfa = build_dfa(formula)
    graph = ABSTRACTIONS[abstraction](scene, tuple(dfa.propositions))
    result = bind_search(search, weight=weight, max_memory=max_memory)(graph, dfa)
    if result.guide is not None:
        check_guide(scene, dfa, result.guide, abstraction=abstraction)
    return result
