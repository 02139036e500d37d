"""Gaps that planning ignores but physics does not (``ltlmanip check`` warns about them).

- The planner lets the gripper touch the object it grasps (``Allowance.gripper_touches``),
  so an object as wide as the open hand plans fine; in the physics replay the fingers then
  press on it and carry it off after a place.
- An object at a location that no obstacle is under plans fine; in the physics replay it
  falls.
"""

from __future__ import annotations

import fcl
import numpy as np

from ltlmanip.collision._shapes import link_geometry, placed
from ltlmanip.collision._world import CollisionWorld


def _distance(a: fcl.CollisionObject, b: fcl.CollisionObject) -> float:
    """Least distance (m) between two collision objects; 0.0 when they touch or overlap."""
    if fcl.collide(a, b, fcl.CollisionRequest(), fcl.CollisionResult()) > 0:
        return 0.0
    return max(0.0, float(fcl.distance(a, b, fcl.DistanceRequest(), fcl.DistanceResult())))


def gripper_clearance(world: CollisionWorld, obj: str, grasp: str) -> tuple[float, str]:
    """Least distance (m) between ``obj`` held by ``grasp`` and the gripper's shapes (the
    robot's shapes on the end effector's rigid body, fingers at their fixed opening), and
    the link of the nearest shape; 0.0 when they touch or overlap."""
    model = world.model
    T_ee_frame = np.linalg.inv(model.link_frame[model.ee_link][1])
    geom, _, _ = world.object_geom[obj]
    held = placed(geom, world.T_gripper_object[(obj, grasp)])
    found = [
        (_distance(placed(link_geometry(s), T_ee_frame @ s.T_frame_shape), held), s.link)
        for s, on_gripper in zip(model.shapes, world.gripper_mask, strict=True)
        if on_gripper
    ]
    return min(found, default=(np.inf, ""))


def support_clearance(world: CollisionWorld, obj: str, location: str) -> float:
    """Least distance (m) between ``obj`` resting at ``location`` and any obstacle (inf in a
    scene without obstacles); 0.0 when it touches one."""
    body = world.object_body(obj, location)
    return min((_distance(body.obj, o.obj) for o in world.obstacles), default=np.inf)
