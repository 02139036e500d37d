"""Cutting a guide into grasp/place actions and the motion segments between them.

Works on decoded abstraction states, so it serves every abstraction: a
transition that takes an object into the gripper is a grasp, one that puts it
down is a place, anything else is motion (the naive abstraction's moves, the
manipulation abstraction's move/hold steps and action switches). A segment is
a maximal run of motion transitions; it becomes one motion query from the
post-image of the action before it (or the start configuration) to the
pre-image of the action after it (thesis §4.2.1).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from ltlmanip.abstraction import GRIPPER, AbstractState
from ltlmanip.world import WorldState

Transition = tuple[int, int]


@dataclass(frozen=True)
class GuideAction:
    """A grasp or place the guide performs."""

    kind: str
    """'grasp' or 'place'."""
    obj: str
    location: str
    transition: Transition
    """The abstraction transition that performs it."""
    position: int
    """Index of the guide node the action leads to."""


@dataclass(frozen=True)
class Segment:
    """A run of motion transitions between two actions."""

    transitions: tuple[Transition, ...]
    """Abstraction transitions of the run (their weights are what the loop learns)."""
    before: GuideAction | None
    """The action the motion starts from (None: the robot's start configuration)."""
    after: GuideAction
    """The action whose pre-image the motion must reach."""
    world: WorldState
    """Objects at rest and the held object during the run."""

    @property
    def held(self) -> str | None:
        return self.world.held


def classify(names: Sequence[str], s: AbstractState, t: AbstractState) -> GuideAction | None:
    """The grasp/place between two consecutive states (position and transition left 0)."""
    if s.grasped is None and t.grasped is not None:
        i = names.index(t.grasped)
        return GuideAction(
            kind="grasp", obj=t.grasped, location=s.objects[i], transition=(0, 0), position=0
        )
    if s.grasped is not None and t.grasped is None:
        i = names.index(s.grasped)
        return GuideAction(
            kind="place", obj=s.grasped, location=t.objects[i], transition=(0, 0), position=0
        )
    return None


def world_of(names: Sequence[str], state: AbstractState) -> WorldState:
    """Objects at rest and the held object of a state."""
    placements = tuple(
        sorted((obj, loc) for obj, loc in zip(names, state.objects, strict=True) if loc != GRIPPER)
    )
    return WorldState(placements=placements, held=state.grasped)


def cut_guide(
    names: Sequence[str], nodes: Sequence[int], states: Sequence[AbstractState]
) -> list[GuideAction | Segment]:
    """Actions and segments of a guide, in order.

    Motion after the last action is dropped: once the last object is down the
    word is complete and the robot need not move on.
    """
    items: list[GuideAction | Segment] = []
    run: list[Transition] = []
    before: GuideAction | None = None
    run_world = world_of(names, states[0])
    for k in range(1, len(nodes)):
        transition = (nodes[k - 1], nodes[k])
        found = classify(names, states[k - 1], states[k])
        if found is None:
            if not run:
                run_world = world_of(names, states[k - 1])
            run.append(transition)
            continue
        action = GuideAction(
            kind=found.kind,
            obj=found.obj,
            location=found.location,
            transition=transition,
            position=k,
        )
        world = run_world if run else world_of(names, states[k - 1])
        items.append(Segment(tuple(run), before, action, world))
        items.append(action)
        run, before = [], action
    return items
