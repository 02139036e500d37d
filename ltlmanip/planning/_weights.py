"""Edge weights of an abstraction, keyed by transitions (u, v) (thesis §4.2.3).

A transition's weight is its initial weight from ``successors()`` (0 into or
out of grasp/place, 1 otherwise) until the synergy loop sets it: 0 once a
segment is solved, heavier after a timeout, ``math.inf`` when infeasible
(the search then skips the edge).

:meth:`Weights.ban_pair` forbids every grasp of an object from a location
and every place of it there at once (per-pair learning): the searches skip
those transitions and the heuristic drops the relaxed edges whose every
concrete transition is banned. With several robots (the joint abstraction) a
ban is per robot (``robot=``), or for every robot (``robot=None``); a joint
step is banned when any of its grasps and places is.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from itertools import pairwise

from ltlmanip.abstraction import SearchGraph


class Weights:
    """Per-transition weight overrides over an abstraction's initial weights."""

    def __init__(self, abstraction: SearchGraph):
        self.abstraction = abstraction
        self.overrides: dict[tuple[int, int], float] = {}
        """(u, v) -> weight, for transitions whose weight was set."""
        self._banned: set[tuple[str, str, str]] = set()
        self.banned_ids: frozenset[int] = frozenset()
        """Banned pairs as ``abstraction.pairs_of`` ids (``robot * n_objects * n_locations +
        obj * n_locations + loc``; one robot: ``obj * n_locations + loc``)."""

    @property
    def banned_pairs(self) -> frozenset[tuple[str, str]]:
        """(object, location) pairs whose grasps and places are forbidden for every robot."""
        robots = self.abstraction.robot_names
        return frozenset(
            (obj, loc)
            for _, obj, loc in self._banned
            if all((r, obj, loc) in self._banned for r in robots)
        )

    @property
    def banned_by_robot(self) -> frozenset[tuple[str, str, str]]:
        """(robot, object, location) triples whose grasps and places are forbidden."""
        return frozenset(self._banned)

    def ban_pair(self, obj: str, location: str, robot: str | None = None) -> None:
        """Forbid (weight inf) every grasp of ``obj`` from ``location`` and place of it there,
        by ``robot`` (a name in ``abstraction.robot_names``) or, when None, by every robot."""
        from ltlmanip.errors import UnknownNameError

        lay, robots = self.abstraction.layout, self.abstraction.robot_names
        if obj not in lay.object_names:
            raise UnknownNameError("object", obj, lay.object_names, where="ban_pair")
        if location not in lay.location_names:
            raise UnknownNameError("location", location, lay.location_names, where="ban_pair")
        if robot is not None and robot not in robots:
            raise UnknownNameError("robot", robot, robots, where="ban_pair")
        n, m = len(lay.location_names), len(lay.object_names)
        pair = lay.object_names.index(obj) * n + lay.location_names.index(location)
        ids = set()
        for r, name in enumerate(robots):
            if robot is None or name == robot:
                self._banned.add((name, obj, location))
                ids.add(r * m * n + pair)
        self.banned_ids = self.banned_ids | ids

    def banned(self, u: int, v: int) -> bool:
        """Whether (u, v) grasps or places a banned pair."""
        bans = self.banned_ids
        return bool(bans) and any(p in bans for p in self.abstraction.pairs_of(u, v))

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
