"""The world between actions: where every object rests and what each robot holds.

:class:`World` is the one home of the rule "apply an action to the world":
plan assembly, the word replay, the validator and the physics replay all step
it with :meth:`World.apply` (the validator asks :meth:`World.problems` first).
:class:`WorldState` is what one robot's motion sees of it: the objects at rest
and the object that robot carries, the key motion queries are cached by.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Literal, Protocol

from ltlmanip.scene import SOLE_ROBOT  # the robot of a scene with one [robot]

Config = tuple[float, ...]
"""A configuration over the planning joints (radians / metres)."""

Manipulation = Literal["grasp", "place"]


@dataclass(frozen=True)
class Parked:
    """Another robot of the scene, standing still during one robot's motion."""

    robot: str
    config: Config
    """Its configuration over its own planning joints."""
    held: str | None = None
    """The object it holds (moving rigidly with its end effector), or None."""
    grasp: str | None = None
    """Name of the grasp ``held`` is held by (None: the object's first grasp)."""


@dataclass(frozen=True)
class WorldState:
    """Where the manipulable objects (and the other robots) are during one robot's motion."""

    placements: tuple[tuple[str, str], ...]
    """(object, location) of every object resting at a location, sorted by object name."""
    held: str | None
    """Object attached to the end effector (with its grasp transform), or None."""
    grasp: str | None = None
    """Name of the grasp ``held`` is held by (None: the object's first grasp)."""
    others: tuple[Parked, ...] = ()
    """The scene's other robots, at rest where the motion sees them, sorted by name (empty
    in a one-robot scene)."""


@dataclass(frozen=True)
class Holding:
    """One robot holding one object."""

    robot: str
    obj: str
    grasp: str | None
    """Name of the grasp it is held by (None: the object's first grasp)."""


class Labels(Protocol):
    """What a letter needs of a scene: the propositions objects at rest make true."""

    def true_propositions(self, placements: Mapping[str, str]) -> frozenset[str]: ...


@dataclass(frozen=True)
class World:
    """Every object either rests at a location or is held by exactly one robot."""

    placements: tuple[tuple[str, str], ...]
    """(object, location) of every object at rest, sorted by object name."""
    holdings: tuple[Holding, ...] = ()
    """What each robot that holds something holds, sorted by robot name."""

    @classmethod
    def initial(cls, placements: Iterable[tuple[str, str]]) -> World:
        """Every object at rest where ``placements`` (object, location) put it."""
        return cls(tuple(sorted(placements)))

    # -- reading ----------------------------------------------------------------------
    @property
    def resting(self) -> dict[str, str]:
        """Object -> location of every object at rest."""
        return dict(self.placements)

    def holding(self, robot: str = SOLE_ROBOT) -> Holding | None:
        """What ``robot`` holds, or None."""
        return next((h for h in self.holdings if h.robot == robot), None)

    def holder(self, obj: str) -> Holding | None:
        """Who holds ``obj``, or None."""
        return next((h for h in self.holdings if h.obj == obj), None)

    def knows(self, obj: str) -> bool:
        """``obj`` is one of the world's objects (at rest or held)."""
        return obj in self.resting or self.holder(obj) is not None

    def view(
        self, robot: str = SOLE_ROBOT, parked: Mapping[str, Config] | None = None
    ) -> WorldState:
        """What a motion of ``robot`` sees: every object at rest, what it carries, and the
        other robots at rest at their ``parked`` configurations (robot name -> config)."""
        h = self.holding(robot)
        others = []
        for name, config in sorted((parked or {}).items()):
            if name == robot:
                continue
            o = self.holding(name)
            others.append(Parked(name, tuple(config), o.obj if o else None, o.grasp if o else None))
        return WorldState(
            self.placements, h.obj if h else None, h.grasp if h else None, tuple(others)
        )

    def letter(self, labels: Labels, propositions: Sequence[str]) -> tuple[str, ...]:
        """Sorted propositions (of ``propositions``) that hold: held objects make none."""
        true = labels.true_propositions(self.resting)
        return tuple(p for p in sorted(propositions) if p in true)

    # -- stepping ---------------------------------------------------------------------
    def problems(
        self,
        kind: str,
        obj: str | None,
        location: str | None,
        *,
        grasp: str | None = None,
        robot: str = SOLE_ROBOT,
    ) -> tuple[str, ...]:
        """Why ``robot`` cannot do this action in this world (empty: it can).

        Names and grasps are the caller's to check against the scene; this
        checks the action against where the objects are and who holds what.
        """
        h = self.holding(robot)
        held = h.obj if h else None
        if kind in ("move", "hold"):
            if kind == "move" and held is not None:
                return (f"moves with an empty gripper but {held!r} is held",)
            if kind == "hold" and held != obj:
                return (f"holds {obj!r} but the gripper holds {held!r}",)
            if kind == "hold" and h is not None and grasp not in (None, h.grasp):
                return (f"holds by grasp {grasp!r} but grasped by {h.grasp!r}",)
            return ()
        assert obj is not None and location is not None
        found = []
        if kind == "grasp":
            if held is not None:
                found.append(f"grasps {obj!r} while holding {held!r}")
            other = self.holder(obj)
            at = self.resting.get(obj)
            if other is not None and other.robot != robot:
                found.append(f"grasps {obj!r} but robot {other.robot!r} holds it")
            elif at != location and other is None:
                found.append(f"grasps {obj!r} at {location!r} but it is at {at!r}")
            return tuple(found)
        if held != obj:
            found.append(f"places {obj!r} but the gripper holds {held!r}")
        elif h is not None and grasp is not None and grasp != h.grasp:
            found.append(f"places by grasp {grasp!r} but {obj!r} was grasped by {h.grasp!r}")
        others = [o for o, at in self.placements if at == location and o != obj]
        if others:
            found.append(f"places {obj!r} at {location!r}, occupied by {others[0]!r}")
        return tuple(found)

    def apply(
        self,
        kind: str,
        obj: str | None,
        location: str | None,
        *,
        grasp: str | None = None,
        robot: str = SOLE_ROBOT,
    ) -> World:
        """The world after ``robot`` does this action (a move or hold changes nothing).

        A grasp takes ``obj`` off its location into ``robot``'s hand by
        ``grasp``; a place puts what ``robot`` holds down at ``location``.
        The action is taken as given: ask :meth:`problems` first to judge it.
        """
        if kind not in ("grasp", "place"):
            return self
        assert obj is not None and location is not None
        rest = {o: at for o, at in self.placements if o != obj}
        hands = [h for h in self.holdings if h.robot != robot and h.obj != obj]
        if kind == "grasp":
            hands.append(Holding(robot, obj, grasp))
        else:
            rest[obj] = location
        return World(tuple(sorted(rest.items())), tuple(sorted(hands, key=lambda h: h.robot)))
