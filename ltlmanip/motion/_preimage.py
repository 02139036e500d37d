"""Grasp/place controllers: pre-image, contact configuration and the straight approach.

The pre-image puts the end effector at the object's grasp pose at the
location, raised by the approach distance along world z (or backed out along
the gripper's z axis and raised by :data:`BACK_LIFT`, for a grasp with
``retreat = "back"``). The contact
configuration puts it at the grasp pose itself. The approach is a Cartesian
straight line between them, solved by IK every :data:`APPROACH_STEP` metres
(each solve seeded by the previous one). Everything is checked against the
scene's obstacles and the object itself, in both directions of use: object at
its location (the gripper may touch it: grasp descent / place retreat) and
object held (it may touch its support: place descent / grasp retreat).
Other objects are not part of the check: where they are depends on the world
state, so motion queries check pre-images against the actual world.
"""

from __future__ import annotations

import math

import numpy as np

from ltlmanip.collision import Allowance, CollisionWorld, interpolate
from ltlmanip.robot import link_poses_batch, solve_ik
from ltlmanip.world import Preimage, PreimageStatus, WorldState

BACK_LIFT = 0.02
"""Metres a ``retreat = "back"`` pre-image is raised too, so a held object clears its support."""
APPROACH_STEP = 0.01
"""Metres between IK waypoints of the approach."""
LINE_TOLERANCE = 0.001
"""Max distance (m) of the gripper from the straight Cartesian approach line."""
APPROACH_JOINT_STEP = 0.02
"""Joint step (rad) between the approach's waypoints when it is a joint-space line."""
MAX_JOINT_JUMP = 0.25
"""Largest joint change (rad) between approach waypoints before the approach is rejected."""


def _fail(obj: str, loc: str, grasp: str, reason: str, *, named: bool) -> Preimage:
    where = f"{obj} at {loc} (grasp {grasp})" if named else f"{obj} at {loc}"
    return Preimage.infeasible(obj, loc, f"{where}: {reason}", grasp)


def compute_preimage(
    world: CollisionWorld,
    obj: str,
    loc: str,
    *,
    approach: float,
    reference,
    grasp: str | None = None,
    seeds: int = 16,
) -> Preimage:
    """The controller of grasping/placing ``obj`` at ``loc`` by ``grasp`` (see module docstring).

    ``grasp`` None: the object's first grasp.
    """
    scene, model = world.scene, world.model
    g = scene.object(obj).grasp_named(grasp)
    named = len(scene.object(obj).grasps) > 1  # reasons name the grasp when there is a choice
    T_contact = scene.location(loc).pose.matrix() @ g.pose.matrix()
    T_pre = T_contact.copy()
    if g.retreat == "back":  # back out along the gripper's approach axis, a little raised
        T_pre[:3, 3] -= approach * T_contact[:3, 2]
        T_pre[2, 3] += BACK_LIFT
    else:
        T_pre[2, 3] += approach
    held = WorldState((), obj, g.name)
    # the planner's checkers: the same verdicts as the reference's (the spheres only clear,
    # FCL judges the rest), the approach's edges walked with certified steps
    check = world.fast_checker
    free = (check(WorldState(((obj, loc),), None)), check(held))
    touch = (
        check(WorldState(((obj, loc),), None), Allowance(gripper_touches=obj)),
        check(held, Allowance(held_support=loc)),
    )

    pre = solve_ik(
        model,
        T_pre,
        reference=reference,
        seeds=seeds,
        accept=lambda q: all(c.valid(q) for c in free),
    )
    if pre.config is None:
        return _fail(obj, loc, g.name, f"pre-image: {pre.reason}", named=named)
    last = "no pre-image candidate"
    for q_pre in pre.candidates[:4]:
        path, why = _approach(model, T_pre, T_contact, q_pre, seeds)
        if path is None:
            last = why
            continue
        bad = next((c.check_path(path) for c in touch if c.check_path(path)), None)
        if bad:
            last = f"approach in collision: {bad}"
            continue
        return Preimage(
            obj=obj,
            location=loc,
            status=PreimageStatus.OK,
            config=path[0],
            contact=path[-1],
            approach=path,
            grasp=g.name,
        )
    return _fail(obj, loc, g.name, last, named=named)


def _approach(model, T_pre, T_contact, q_pre, seeds):
    """Approach from ``q_pre`` to contact: a joint-space line if it stays on the Cartesian one."""
    r = solve_ik(model, T_contact, reference=q_pre, seeds=1)
    if r.config is not None:
        Q = interpolate(q_pre, r.config, APPROACH_JOINT_STEP)
        P = link_poses_batch(model, Q)[:, :3, 3]
        a, b = T_pre[:3, 3], T_contact[:3, 3]
        t = np.clip((P - a) @ (b - a) / float((b - a) @ (b - a)), 0.0, 1.0)
        off = np.linalg.norm(P - (a + t[:, None] * (b - a)), axis=1)
        if float(off.max()) <= LINE_TOLERANCE:
            return tuple(tuple(float(v) for v in q) for q in Q), ""
    return _approach_by_waypoints(model, T_pre, T_contact, q_pre)


def _approach_by_waypoints(model, T_pre, T_contact, q_pre):
    n = max(1, math.ceil(float(np.linalg.norm(T_contact[:3, 3] - T_pre[:3, 3])) / APPROACH_STEP))
    path = [tuple(q_pre)]
    for k in range(1, n + 1):
        T = T_pre.copy()
        T[:3, 3] = T_pre[:3, 3] + (T_contact[:3, 3] - T_pre[:3, 3]) * (k / n)
        r = solve_ik(model, T, reference=path[-1], seeds=1)
        if r.config is None:
            return None, f"approach waypoint {k}/{n}: {r.reason}"
        jump = float(np.max(np.abs(np.subtract(r.config, path[-1]))))
        if jump > MAX_JOINT_JUMP:
            return None, f"approach waypoint {k}/{n}: joints jump {jump:.2f} rad"
        path.append(r.config)
    return tuple(path), ""
