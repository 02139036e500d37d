"""The scene in FCL: static obstacles, objects at locations, the robot's shapes."""

from __future__ import annotations

from collections.abc import Set
from dataclasses import dataclass
from typing import TYPE_CHECKING

import fcl
import numpy as np

from ltlmanip.collision._shapes import (
    body_form,
    collide,
    geometry_spheres,
    link_geometry,
    placed,
    scene_geometry,
    world_half_extents,
)
from ltlmanip.robot import RobotModel
from ltlmanip.scene import Scene
from ltlmanip.world import WorldState

if TYPE_CHECKING:
    from ltlmanip.collision._checker import StateChecker
    from ltlmanip.collision._fast import SphereChecker


@dataclass(frozen=True)
class Allowance:
    """Contacts a grasp/place controller may make (empty for ordinary motion)."""

    gripper_touches: str | None = None
    """Object (at its location) the gripper shapes may touch: the one being grasped."""
    held_support: str | None = None
    """Location whose supporting obstacles the held object may touch: where it is placed."""


NO_ALLOWANCE = Allowance()


@dataclass
class Body:
    name: str
    """Obstacle name, or object name."""
    obj: fcl.CollisionObject
    center: np.ndarray
    """World centre of the box ``center ± half`` that contains the body."""
    half: np.ndarray
    """Half extents of that world-axis-aligned box. Shape: (3,)."""
    pose: np.ndarray
    """``T_world_body``. Shape: (4, 4)."""
    form: int
    """:data:`~ltlmanip.collision._shapes.BOX`, ``CYLINDER`` or ``SPHERE`` (meshes: a box)."""
    dims: np.ndarray
    """Dimensions of the form in the body frame (see :func:`body_form`). Shape: (3,)."""


class CollisionWorld:
    """FCL geometry of one scene and one robot; hands out :class:`StateChecker` objects.

    Robot shapes on the end effector's moving frame form the *gripper*: a held
    object is never checked against them (they move rigidly together), and
    during a grasp approach they may touch the object being grasped.
    """

    def __init__(
        self,
        scene: Scene,
        model: RobotModel,
        self_pairs: tuple[tuple[str, str], ...],
        *,
        clearance: float = 0.0,
    ):
        self.scene, self.model = scene, model
        self.clearance = float(clearance)
        """Default margin (m) of the checkers handed out for free motion (see
        :class:`StateChecker` and :meth:`default_margin`)."""
        self.obstacles = []
        for ob in scene.obstacles:
            shape = scene_geometry(ob.geometry)
            self.obstacles.append(_body(ob.name, shape, body_form(ob.geometry), ob.pose.matrix()))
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
        return _body(name, self.object_geom[name], self.object_form[name], T)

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
        bodies = [o for o in self.obstacles if o.name not in without]
        bodies += [
            self.object_body(o, loc)
            for o, loc in world.placements
            if o != world.held and o not in without
        ]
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
        key = (world, allow, margin)
        if key not in self._fast:
            self._fast[key] = SphereChecker(self, world, allow, margin)
        return self._fast[key]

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


__all__ = ["NO_ALLOWANCE", "Allowance", "Body", "CollisionWorld"]


def _body(name: str, shape, form_dims, T: np.ndarray) -> Body:
    """The :class:`Body` of a scene shape (``scene_geometry``'s triple) placed at ``T``."""
    geom, _, half = shape
    form, dims = form_dims
    return Body(
        name=name,
        obj=placed(geom, T),
        center=T[:3, 3],
        half=world_half_extents(half, T),
        pose=T,
        form=form,
        dims=dims,
    )
