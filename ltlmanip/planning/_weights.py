"""Edge weights of an abstraction, keyed by transitions (u, v) (thesis §4.2.3).

A transition's weight is its initial weight from ``successors()`` (0 into or
out of grasp/place, 1 otherwise) until the synergy loop sets it: 0 once a
segment is solved, heavier after a timeout, ``math.inf`` when infeasible
(the search then skips the edge).

:meth:`Weights.ban_pair` forbids every grasp of an object from a location
and every place of it there at once (per-pair learning): the searches skip
those transitions and the heuristic drops the relaxed edges whose every
concrete transition is banned.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from itertools import pairwise

from ltlmanip.abstraction import Abstraction


class Weights:
    """Per-transition weight overrides over an abstraction's initial weights."""

    def __init__(self, abstraction: Abstraction):
        self.abstraction = abstraction
        self.overrides: dict[tuple[int, int], float] = {}
        """(u, v) -> weight, for transitions whose weight was set."""
        self._banned: set[tuple[str, str]] = set()
        self.banned_ids: frozenset[int] = frozenset()
        """Banned pairs as ``abstraction.pair_of`` ids (``obj * n_locations + loc``)."""

    @property
    def banned_pairs(self) -> frozenset[tuple[str, str]]:
        """(object, location) pairs whose grasps and places are forbidden."""
        return frozenset(self._banned)

    def ban_pair(self, obj: str, location: str) -> None:
        """Forbid (weight inf) every grasp of ``obj`` from ``location`` and place of it there."""
        from ltlmanip.errors import UnknownNameError

        lay = self.abstraction.layout
        if obj not in lay.object_names:
            raise UnknownNameError("object", obj, lay.object_names, where="ban_pair")
        if location not in lay.location_names:
            raise UnknownNameError("location", location, lay.location_names, where="ban_pair")
        self._banned.add((obj, location))
        n = len(lay.location_names)
        pid = lay.object_names.index(obj) * n + lay.location_names.index(location)
        self.banned_ids = self.banned_ids | {pid}

    def banned(self, u: int, v: int) -> bool:
        """Whether (u, v) grasps or places a banned (object, location) pair."""
        return bool(self.banned_ids) and self.abstraction.pair_of(u, v) in self.banned_ids

    def initial(self, u: int, v: int) -> float:
        """The initial weight of transition (u, v); KeyError if it is not an edge."""
        for node, weight in self.abstraction.successors(u):
            if node == v:
                return weight
        raise KeyError((u, v))

    def weight(self, u: int, v: int) -> float:
        """The current weight of transition (u, v) (inf for a banned pair)."""
        if self.banned(u, v):
            return math.inf
        found = self.overrides.get((u, v))
        return self.initial(u, v) if found is None else found

    def set(self, u: int, v: int, weight: float) -> None:
        """Set the weight of (u, v): any value >= 0, ``math.inf`` to forbid the edge."""
        if math.isnan(weight) or weight < 0:
            raise ValueError(f"a weight must be >= 0 or inf, got {weight!r}")
        self.initial(u, v)  # raises KeyError for a non-edge
        self.overrides[(u, v)] = float(weight)

    def set_many(self, transitions: Iterable[tuple[int, int]], weight: float) -> None:
        for u, v in transitions:
            self.set(u, v, weight)

    def add(self, u: int, v: int, extra: float) -> float:
        """Increase the weight of (u, v) by ``extra``; returns the new weight."""
        new = self.weight(u, v) + extra
        self.set(u, v, new)
        return new

    def reset(self, u: int, v: int) -> None:
        """Back to the initial weight."""
        self.overrides.pop((u, v), None)

    def path_cost(self, nodes: Iterable[int]) -> float:
        """Sum of the current weights along a node path."""
        seq = list(nodes)
        return sum(self.weight(u, v) for u, v in pairwise(seq))
