"""Task planning: on-the-fly product of an abstraction and a DFA, searched for a guide.

:data:`SEARCHES` maps ``--search`` names to plain functions
``search(abstraction, dfa, weights=None, **opts) -> SearchResult``.
:func:`joint_search` searches the product of a ``JointAbstraction``
(several robots) with ``mode`` ``astar``, ``dijkstra`` or ``wastar``.

A lazy face (:mod:`ltlmanip._lazy`): the memory budget's names (a run's options name
its default) are imported with the package, the searches, the product and the
abstractions they import at their first use, so loading a problem to validate a plan
imports none of them.
"""

from typing import TYPE_CHECKING

from ltlmanip._lazy import lazy_face
from ltlmanip.planning._budget import DEFAULT_MAX_MEMORY, format_bytes, parse_bytes

if TYPE_CHECKING:
    from ltlmanip.planning._astar import WASTAR_WEIGHT, SearchContext, astar, wastar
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
    from ltlmanip.planning._searches import SEARCHES, bind_search
    from ltlmanip.planning._task import plan_task
    from ltlmanip.planning._weights import Weights

__getattr__, __dir__ = lazy_face(
    __name__,
    {
        "_astar": ("WASTAR_WEIGHT", "SearchContext", "astar", "wastar"),
        "_checker": ("check_guide", "letter_mask"),
        "_dijkstra": ("dijkstra",),
        "_greedy": ("gbfs",),
        "_guide": ("Guide", "GuideAction", "actions_of"),
        "_heuristic": ("dfa_states",),
        "_joint": (
            "JOINT_MODES",
            "JOINT_WASTAR_WEIGHT",
            "JointContext",
            "JointMode",
            "joint_search",
        ),
        "_joint_bound": ("JointBound",),
        "_product": ("Q_BITS", "Product"),
        "_relaxed": ("RelaxedGraph",),
        "_result": ("SearchResult", "SearchStats", "SearchStatus", "build_guide"),
        "_searches": ("SEARCHES", "bind_search"),
        "_task": ("plan_task",),
        "_weights": ("Weights",),
    },
)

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
