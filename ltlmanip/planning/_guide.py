"""A guide: the product path a search found, decoded, with the actions it stands for."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Generic, Literal, TypeVar

from ltlmanip.abstraction import AbstractState

if TYPE_CHECKING:
    from ltlmanip.abstraction import JointStep

ActionKind = Literal["move", "hold", "grasp", "place"]
S = TypeVar("S")
"""A decoded node: :class:`AbstractState` (one robot) or ``JointState`` (several)."""


@dataclass(frozen=True)
class GuideAction:
    """One action of a guide: a grasp, a place, or a maximal run of moves/holds."""

    kind: ActionKind
    obj: str | None
    """Object grasped, held or placed (None for a move)."""
    location: str
    """Where a grasp/place happens, or the graph node a move/hold ends at."""
    source: str | None
    """Graph node a move/hold starts at (None for grasp/place)."""
    via: tuple[str, ...]
    """Graph nodes passed between ``source`` and ``location`` (intermediate areas)."""
    start: int
    """Index in the guide of the node the action starts at."""
    end: int
    """Index in the guide of the node the action ends at."""

    def describe(self) -> str:
        """'grasp can at T1', 'hold to trash', 'place can at trash', 'move to T2'."""
        if self.kind in ("grasp", "place"):
            return f"{self.kind} {self.obj} at {self.location}"
        return f"{self.kind} to {self.location}"


@dataclass(frozen=True)
class Guide(Generic[S]):
    """A path through the product from the start to an accepting node."""

    product_nodes: tuple[int, ...]
    """Packed product nodes, start first."""
    nodes: tuple[int, ...]
    """Abstraction nodes of the path."""
    states: tuple[S, ...]
    """The abstraction nodes decoded (``AbstractState``, or ``JointState`` for the joint
    abstraction)."""
    dfa_states: tuple[int, ...]
    """DFA state of each product node (after reading that node's letter)."""
    letters: tuple[int, ...]
    """Letter (bit mask over the DFA's propositions) of each node."""
    cost: float
    """Sum of the transition weights along the path."""
    actions: tuple[GuideAction, ...]
    """What the path does, in order (one robot; empty for a joint guide, see ``steps``)."""
    steps: tuple[JointStep, ...] = ()
    """What each transition does, per robot (a joint guide; empty for one robot)."""

    @property
    def transitions(self) -> tuple[tuple[int, int], ...]:
        """Abstraction transitions (u, v) of the path, the keys of a weight table."""
        return tuple(zip(self.nodes, self.nodes[1:], strict=False))

    def counts(self) -> dict[str, int]:
        """Number of actions of each kind: {"grasp": .., "place": .., "move": .., "hold": ..}."""
        out = {"grasp": 0, "place": 0, "move": 0, "hold": 0}
        for act in self.actions:
            out[act.kind] += 1
        return out


def actions_of(states: Sequence[AbstractState]) -> tuple[GuideAction, ...]:
    """Infer actions from what changes between consecutive states.

    Works for both abstractions: a change of the grasped object is a grasp or
    a place; a change of the end effector is a move (empty gripper) or a hold,
    and consecutive such steps of one kind merge into one action. Changes of
    the action field alone (move -> grasp, hold -> place) are not actions.
    """
    out: list[GuideAction] = []
    for k in range(1, len(states)):
        a, b = states[k - 1], states[k]
        if a.grasped is None and b.grasped is not None:
            out.append(_action("grasp", b.grasped, a.ee, None, (), k - 1, k))
        elif a.grasped is not None and b.grasped is None:
            out.append(_action("place", a.grasped, b.ee, None, (), k - 1, k))
        elif a.ee != b.ee:
            kind: ActionKind = "hold" if a.grasped is not None else "move"
            last = out[-1] if out else None
            if last is not None and last.kind == kind and last.end == k - 1:
                via = (*last.via, last.location)
                out[-1] = _action(kind, a.grasped, b.ee, last.source, via, last.start, k)
            else:
                out.append(_action(kind, a.grasped, b.ee, a.ee, (), k - 1, k))
    return tuple(out)


def _action(kind, obj, location, source, via, start, end) -> GuideAction:
    """A :class:`GuideAction` (built by keyword: it has seven fields)."""
    return GuideAction(
        kind=kind, obj=obj, location=location, source=source, via=via, start=start, end=end
    )
