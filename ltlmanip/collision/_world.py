"""The scene in FCL: static obstacles, objects at locations, other robots standing still,
the robot's shapes."""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Set
from dataclasses import dataclass
from typing import TYPE_CHECKING

import fcl
import numpy as np

from ltlmanip.collision._parts import (
    Body,
    RobotPart,
    held_part,
    link_part,
    posed_bodies,
    scene_body,
)
from ltlmanip.collision._shapes import (
    body_form,
    collide,
    geometry_spheres,
    link_geometry,
    scene_geometry,
)
from ltlmanip.errors import RobotError, UnknownNameError
from ltlmanip.robot import RobotModel
from ltlmanip.scene import SOLE_ROBOT, Scene
from ltlmanip.world import Parked, WorldState

if TYPE_CHECKING:
    from ltlmanip.collision._checker import StateChecker
    from ltlmanip.collision._fast import SphereChecker, _SphereSet
    from ltlmanip.collision._pair import RobotPairChecker

Held = tuple[str, str | None]
"""(object, grasp name) of an object a robot holds (grasp None: the object's first)."""


@dataclass(frozen=True)
class Allowance:
    """Contacts a grasp/place controller may make (empty for ordinary motion)."""

    gripper_touches: str | None = None
    """Object (at its location) the gripper shapes may touch: the one being grasped."""
    held_support: str | None = None
    """Location whose supporting obstacles the held object may touch: where it is placed."""


NO_ALLOWANCE = Allowance()


class CollisionWorld:
    """FCL geometry of one scene and one robot; hands out :class:`StateChecker` objects.

    Robot shapes on the end effector's moving frame form the *gripper*: a held
    object is never checked against them (they move rigidly together), and
    during a grasp approach they may touch the object being grasped.

    The scene's other robots (:attr:`others`) are static bodies where a world state's
    :class:`~ltlmanip.world.Parked` entries (and :attr:`parked`) put them: every
    collision shape of theirs, and the object each holds, kept at the same clearance
    as any obstacle.
    """

    def __init__(
        self,
        scene: Scene,
        model: RobotModel,
        self_pairs: tuple[tuple[str, str], ...],
        *,
        clearance: float = 0.0,
        name: str = SOLE_ROBOT,
        others: Mapping[str, RobotModel] | None = None,
        parked: tuple[Parked, ...] = (),
        compiled: bool = True,
    ):
        self.scene, self.model, self.name = scene, model, name
        self.compiled = compiled
        """Whether the checkers handed out compute FK with the compiled kernels (numba,
        loaded at their first call) or with numpy (the same numbers, no numba start-up,
        slower per call; see :mod:`ltlmanip.robot._fk`)."""
        """The scene, the model of the robot checked, and that robot's name."""
        self.clearance = float(clearance)
        """Default margin (m) of the checkers handed out for free motion (see
        :class:`StateChecker` and :meth:`default_margin`)."""
        self.others: dict[str, RobotModel] = dict(others or {})
        """The scene's other robots: name -> model (its base pose included)."""
        self.obstacles = []
        for ob in scene.obstacles:
            shape = scene_geometry(ob.geometry)
            self.obstacles.append(
                scene_body(ob.name, shape, body_form(ob.geometry), ob.pose.matrix())
            )
        self.object_geom = {o.name: scene_geometry(o.geometry) for o in scene.objects}
        self.object_form = {o.name: body_form(o.geometry) for o in scene.objects}
        self._object_spheres: dict[str, tuple[np.ndarray, np.ndarray]] = {}
        self.T_gripper_object = {
            (o.name, g.name): np.linalg.inv(g.pose.matrix())
            for o in scene.objects
            for g in o.grasps
        }
        """(object, grasp name) -> ``T_gripper_object`` of the object held by that grasp."""
        self.ee_frame = model.link_frame[model.ee_link][0]
        self.gripper_mask = np.array([s.frame == self.ee_frame for s in model.shapes])
        self.self_pairs = self._shape_pairs(self_pairs)
        self._supports: dict[tuple[str, str], tuple[str, ...]] = {}
        self._checkers: dict[tuple, StateChecker] = {}
        self._fast: dict[tuple, SphereChecker] = {}
        self._link_spheres: tuple[np.ndarray, np.ndarray] | None = None
        self._parts: dict[tuple[str, Held | None], tuple[RobotPart, ...]] = {}
        self._parked_bodies: dict[Parked, tuple[Body, ...]] = {}
        self._pairs: dict[tuple, RobotPairChecker] = {}
        self.motion_rates: dict[tuple, tuple[np.ndarray, np.ndarray]] = {}
        """(held object, grasp) -> the fast checkers' motion bounds (see
        :class:`~ltlmanip.collision._fast.SphereChecker`), shared by every world state."""
        self.sphere_sets: dict[tuple, _SphereSet] = {}
        """(held object, grasp) -> the fast checkers' fitted spheres of the robot and the
        held object, grouped by moving frame (the same for every world state)."""
        for p in parked:
            self.parked_bodies(p)  # a parked robot that is unknown or misconfigured fails here
        self.parked = tuple(sorted(parked, key=lambda p: p.robot))
        """Robots standing still in every check (sorted by name): :meth:`resolve` adds
        each to a world state that does not name that robot."""

    def link_spheres(self) -> tuple[np.ndarray, np.ndarray]:
        """Covering spheres of every robot shape in its moving frame, padded to the same
        count per shape: centres (n_shapes, k, 3) and radii (n_shapes, k), -inf radius
        for padding (a sphere that is never near anything)."""
        if self._link_spheres is None:
            from ltlmanip.collision._shapes import shape_spheres

            fits = [shape_spheres(s) for s in self.model.shapes]
            self._link_spheres = _padded(fits)
        return self._link_spheres

    def object_spheres(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """Covering spheres (centres (k, 3), radii (k,)) of an object in its own frame."""
        if name not in self._object_spheres:
            self._object_spheres[name] = geometry_spheres(self.scene.object(name).geometry)
        return self._object_spheres[name]

    def _shape_pairs(self, link_pairs) -> np.ndarray:
        wanted = {frozenset(p) for p in link_pairs}
        shapes = self.model.shapes
        pairs = [
            (i, j)
            for i in range(len(shapes))
            for j in range(i + 1, len(shapes))
            if frozenset((shapes[i].link, shapes[j].link)) in wanted
        ]
        return np.array(pairs, dtype=int).reshape(-1, 2)

    def held_transform(self, obj: str, grasp: str | None) -> np.ndarray:
        """``T_gripper_object`` of ``obj`` held by ``grasp`` (None: its first grasp)."""
        return self.T_gripper_object[(obj, self.scene.object(obj).grasp_named(grasp).name)]

    def object_body(self, name: str, location: str) -> Body:
        T = self.scene.location(location).pose.matrix()
        return scene_body(name, self.object_geom[name], self.object_form[name], T)

    # -- other robots -------------------------------------------------------------------------
    def model_of(self, robot: str) -> RobotModel:
        """The model of ``robot``: this world's own, or one of :attr:`others`."""
        if robot == self.name:
            return self.model
        if robot not in self.others:
            raise UnknownNameError("robot", robot, [self.name, *self.others])
        return self.others[robot]

    def robot_parts(self, robot: str, held: Held | None = None) -> tuple[RobotPart, ...]:
        """Every collision shape of ``robot`` (this world's or another), then the object it
        holds, as :class:`RobotPart` objects on its moving frames (cached)."""
        key = (robot, held)
        if key not in self._parts:
            model = self.model_of(robot)
            parts = [link_part(robot, s) for s in model.shapes]
            if held is not None:
                obj, grasp = held
                parts.append(
                    held_part(
                        robot,
                        model,
                        obj,
                        self.object_geom[obj],
                        self.object_form[obj],
                        self.object_spheres(obj),
                        self.held_transform(obj, grasp),
                    )
                )
            self._parts[key] = tuple(parts)
        return self._parts[key]

    def parked_bodies(self, parked: Parked) -> tuple[Body, ...]:
        """Static bodies of another robot standing still (memoised per :class:`Parked`)."""
        if parked not in self._parked_bodies:
            if parked.robot not in self.others:
                raise UnknownNameError(
                    "robot", parked.robot, self.others, where=f"robot {self.name!r} sees parked"
                )
            model = self.others[parked.robot]
            if len(parked.config) != model.n_joints:
                raise RobotError(
                    f"robot {parked.robot!r} parked at {len(parked.config)} joint values; "
                    f"its joints are {', '.join(model.joint_names)}"
                )
            held = None if parked.held is None else (parked.held, parked.grasp)
            parts = self.robot_parts(parked.robot, held)
            self._parked_bodies[parked] = posed_bodies(model, parts, parked.config)
        return self._parked_bodies[parked]

    def resolve(self, world: WorldState) -> WorldState:
        """``world`` with every robot of :attr:`parked` that it does not name added to its
        ``others`` (the world's own entries win)."""
        named = {p.robot for p in world.others}
        extra = [p for p in self.parked if p.robot not in named]
        if not extra:
            return world
        others = tuple(sorted((*world.others, *extra), key=lambda p: p.robot))
        return dataclasses.replace(world, others=others)

    def supports(self, obj: str, location: str) -> tuple[str, ...]:
        """Obstacles an object resting at ``location`` touches or is within 1 um of (it may
        touch them; FCL's collide misses some exact contacts that its distance reports)."""
        key = (obj, location)
        if key not in self._supports:
            body = self.object_body(obj, location)
            self._supports[key] = tuple(
                o.name
                for o in self.obstacles
                if collide(body.obj, o.obj)
                or fcl.distance(body.obj, o.obj, fcl.DistanceRequest(), fcl.DistanceResult()) < 1e-6
            )
        return self._supports[key]

    def env_bodies(self, world: WorldState, *, without: Set[str] = frozenset()) -> list[Body]:
        """The static bodies of ``world`` (:meth:`resolve`-d): obstacles, objects at rest,
        other robots standing still and what they hold; none named in ``without``."""
        world = self.resolve(world)
        held = {world.held} | {p.held for p in world.others}
        bodies = [o for o in self.obstacles if o.name not in without]
        bodies += [
            self.object_body(o, loc)
            for o, loc in world.placements
            if o not in held and o not in without
        ]
        for p in world.others:
            bodies += [b for b in self.parked_bodies(p) if b.name not in without]
        return bodies

    def default_margin(self, allow: Allowance) -> float:
        """:attr:`clearance` for free motion; 0 under an allowance: a grasp/place approach
        ends in contact by design, and is checked for contact only."""
        return self.clearance if allow == NO_ALLOWANCE else 0.0

    def checker(
        self, world: WorldState, allow: Allowance | None = None, *, margin: float | None = None
    ) -> StateChecker:
        """A (cached) reference validity checker for the robot in ``world``, keeping
        ``margin`` metres of clearance (None: :meth:`default_margin`)."""
        from ltlmanip.collision._checker import StateChecker

        allow = allow or NO_ALLOWANCE
        margin = self.default_margin(allow) if margin is None else float(margin)
        world = self.resolve(world)
        key = (world, allow, margin)
        if key not in self._checkers:
            self._checkers[key] = StateChecker(self, world, allow, margin)
        return self._checkers[key]

    def fast_checker(
        self, world: WorldState, allow: Allowance | None = None, *, margin: float | None = None
    ) -> SphereChecker:
        """Like :meth:`checker`, with the sphere broad phase in front of FCL (the planner's)."""
        from ltlmanip.collision._fast import SphereChecker

        allow = allow or NO_ALLOWANCE
        margin = self.default_margin(allow) if margin is None else float(margin)
        world = self.resolve(world)
        key = (world, allow, margin)
        if key not in self._fast:
            self._fast[key] = SphereChecker(self, world, allow, margin)
        return self._fast[key]

    def pair_checker(
        self,
        other: str,
        *,
        held: Held | None = None,
        held_other: Held | None = None,
        margin: float | None = None,
        reference: bool = True,
    ) -> RobotPairChecker:
        """A (cached) check of this world's robot holding ``held`` against robot ``other``
        holding ``held_other``, both moving, at ``margin`` metres (None: :attr:`clearance`).
        ``reference`` False adds the fitted spheres to the broad phase."""
        from ltlmanip.collision._pair import RobotPairChecker

        if other == self.name or other not in self.others:
            where = f"robot {self.name!r} checked against"
            raise UnknownNameError("robot", other, self.others, where=where)
        margin = self.clearance if margin is None else float(margin)
        key = (other, held, held_other, margin, reference)
        if key not in self._pairs:
            self._pairs[key] = RobotPairChecker(
                (self.model, self.robot_parts(self.name, held)),
                (self.others[other], self.robot_parts(other, held_other)),
                margin,
                fitted=not reference,
                compiled=self.compiled,
            )
        return self._pairs[key]

    def check_counts(self) -> tuple[int, int]:
        """(configurations checked, of them sent to FCL) by the fast checkers so far."""
        fast = self._fast.values()
        return sum(c.states for c in fast), sum(c.narrow for c in fast)

    def link_objects(self) -> list[fcl.CollisionObject]:
        return [fcl.CollisionObject(link_geometry(s), fcl.Transform()) for s in self.model.shapes]


def _padded(fits) -> tuple[np.ndarray, np.ndarray]:
    k = max((len(r) for _, r in fits), default=1)
    C = np.zeros((len(fits), k, 3))
    R = np.full((len(fits), k), -np.inf)
    for i, (c, r) in enumerate(fits):
        C[i, : len(r)], R[i, : len(r)] = c, r
    return C, R


__all__ = ["NO_ALLOWANCE", "Allowance", "Body", "CollisionWorld", "Held"]
