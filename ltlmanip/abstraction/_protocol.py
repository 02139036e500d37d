"""What every discrete abstraction of a scene offers the product search.

An abstraction is an implicit graph: nodes are ints (packed however the
abstraction likes), generated on demand from a start node. The product search
only ever calls :meth:`Abstraction.start`, :meth:`Abstraction.successors` and
:meth:`Abstraction.letter` (or reads the letter with one shift,
:attr:`Abstraction.letter_shift`); the synergy layer calls
:meth:`Abstraction.decode` to turn guide nodes back into world states. The
heuristics read :attr:`Abstraction.moves` to relax the robot's moves the way
the abstraction makes them.
"""

from __future__ import annotations

import enum
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol

if TYPE_CHECKING:
    from ltlmanip.abstraction._layout import Layout

GRIPPER = "@gripper"
"""The 'location' of an object that is held."""


class Action(enum.Enum):
    """Action field of a manipulation-abstraction node (thesis §4.1)."""

    GRASP = "grasp"
    HOLD = "hold"
    PLACE = "place"
    MOVE = "move"


class Moves(enum.Enum):
    """How an abstraction moves the robot: what a relaxation of it must keep."""

    GRAPH = "graph"
    """Along the edges of the location graph (locations and intermediate areas), weight 1
    each: the manipulation abstraction."""
    COMPLETE = "complete"
    """From any location (or the start area, never re-entered) to any other location, weight
    1: the naive abstraction."""


@dataclass(frozen=True)
class AbstractState:
    """A decoded abstraction node: where everything is."""

    objects: tuple[str, ...]
    """Location of each object, in scene order: a location name or :data:`GRIPPER`."""
    ee: str
    """Node of the location graph the end effector is at (location or area)."""
    grasped: str | None
    """Name of the grasped object, or None."""
    action: Action | None
    """The node's action (manipulation abstraction), or None (naive abstraction)."""


class SearchGraph(Protocol):
    """What a product search needs of an implicit graph: the one-robot abstractions and the
    joint (several-robot) one both offer it."""

    name: str
    """Registry name ('manip', 'naive', 'joint-manip', ...)."""
    propositions: tuple[str, ...]
    """Propositions ``obj@label`` the letters are over; bit i of a letter is propositions[i]."""
    object_names: tuple[str, ...]
    """Objects in scene order (the order of a decoded node's ``objects``)."""
    layout: Layout
    """Indices of the scene's objects, locations and graph nodes."""
    letter_shift: int
    """Letter layout: a node's letter is ``node >> letter_shift`` (the bits below hold the
    rest of the node), so the searches read it without a call."""
    robot_names: tuple[str, ...]
    """The robots that act, in the order of pair ids (:meth:`pairs_of`)."""

    def start(self) -> int:
        """The start node."""
        ...

    def successors(self, node: int) -> Sequence[tuple[int, float]]:
        """Successor nodes with their initial (unlearned) transition weight."""
        ...

    def letter(self, node: int) -> int:
        """Bit mask over :attr:`propositions` of the propositions that hold at ``node``
        (equal to ``node >> letter_shift``)."""
        ...

    def pairs_of(self, u: int, v: int) -> tuple[int, ...]:
        """Pair id of every grasp and place the transition u -> v does:
        ``robot * (n_objects * n_locations) + obj * n_locations + loc`` (indices in
        :attr:`robot_names` and the scene; one robot: ``obj * n_locations + loc``)."""
        ...


class Abstraction(SearchGraph, Protocol):
    """A one-robot implicit graph over world states, with letters over given propositions."""

    moves: Moves
    """How the robot moves between graph nodes (the relaxed graph of A*'s heuristic copies
    it)."""

    def pair_of(self, u: int, v: int) -> int:
        """``obj * len(layout.location_names) + loc`` (scene indices) when u -> v grasps
        object ``obj`` from location ``loc`` or places it there, else -1."""
        ...

    def decode(self, node: int) -> AbstractState:
        """The world state a node stands for."""
        ...

    def encode(self, state: AbstractState) -> int:
        """Inverse of :meth:`decode`."""
        ...
