"""Edge weights of an abstraction, keyed by transitions (u, v) (thesis §4.2.3).

A transition's weight is its initial weight from ``successors()`` (0 into or
out of grasp/place, 1 otherwise) until the synergy loop sets it: 0 once a
segment is solved, heavier after a timeout, ``math.inf`` when infeasible
(the search then skips the edge).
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

    def initial(self, u: int, v: int) -> float:
        """The initial weight of transition (u, v); KeyError if it is not an edge."""
        for node, weight in self.abstraction.successors(u):
            if node == v:
                return weight
        raise KeyError((u, v))

    def weight(self, u: int, v: int) -> float:
        """The current weight of transition (u, v)."""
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
