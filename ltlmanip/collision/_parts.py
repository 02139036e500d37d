"""Rigid pieces in FCL: world bodies, and the parts of a robot (its shapes, a held object).

A :class:`Body` is static: an obstacle, an object at rest, or a part of another
robot posed where that robot stands still. A :class:`RobotPart` rides on one moving
frame of a robot; :func:`posed_bodies` turns a robot's parts at one
configuration into bodies, named ``"right/panda_link3"`` and ``"right/holds snack"``.
"""

from __future__ import annotations

from dataclasses import dataclass

import fcl
import numpy as np

from ltlmanip.collision._shapes import (
    BOX,
    CYLINDER,
    SPHERE,
    link_geometry,
    placed,
    shape_spheres,
    world_half_extents,
)
from ltlmanip.collision._spheres import transformed
from ltlmanip.robot import LinkShape, RobotModel, frames


@dataclass
class Body:
    name: str
    """Obstacle name, object name, or ``robot/link`` and ``robot/holds object`` of a
    robot standing still."""
    obj: fcl.CollisionObject
    center: np.ndarray
    """World centre of the box ``center ± half`` that contains the body."""
    half: np.ndarray
    """Half extents of that world-axis-aligned box. Shape: (3,)."""
    pose: np.ndarray
    """``T_world_form``: the body's pose, or for a mesh the pose of a box around it.
    Shape: (4, 4)."""
    form: int
    """:data:`~ltlmanip.collision._shapes.BOX`, ``CYLINDER`` or ``SPHERE`` (meshes: a box)."""
    dims: np.ndarray
    """Dimensions of the form in its frame (see :func:`body_form`). Shape: (3,)."""


def scene_body(name: str, shape, form_dims, T: np.ndarray) -> Body:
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


@dataclass(frozen=True, eq=False)
class RobotPart:
    """One rigid piece of a robot: a collision shape, or the object its gripper holds."""

    label: str
    """``robot/link`` or ``robot/holds object``."""
    frame: int
    """Moving frame of the robot the part is rigidly attached to."""
    T_frame_part: np.ndarray
    """Pose of the part in that frame. Shape: (4, 4)."""
    geometry: fcl.CollisionGeometry
    radius: float
    """Bounding-sphere radius about the part's origin (m)."""
    form: int
    """Broad-phase form containing the part (BOX, CYLINDER or SPHERE; a mesh: a box)."""
    dims: np.ndarray
    """Dimensions of the form (see :func:`~ltlmanip.collision._shapes.body_form`). Shape: (3,)."""
    T_part_form: np.ndarray
    """Pose of the form in the part frame (identity but for a mesh's box). Shape: (4, 4)."""
    spheres: tuple[np.ndarray, np.ndarray]
    """Covering spheres in the moving frame: centres (k, 3) and radii (k,)."""


def link_part(robot: str, shape: LinkShape) -> RobotPart:
    """The :class:`RobotPart` of one collision shape of ``robot``."""
    T_form = np.eye(4)
    if shape.kind == "box":
        form, dims = BOX, np.asarray(shape.params, dtype=float) / 2
    elif shape.kind == "cylinder":
        r, length = shape.params
        form, dims = CYLINDER, np.array([r, r, length / 2])
    elif shape.kind == "sphere":
        form, dims = SPHERE, np.full(3, shape.params[0])
    else:
        assert shape.vertices is not None, "a mesh shape has its mesh"
        lo, hi = shape.vertices.min(axis=0), shape.vertices.max(axis=0)
        form, dims = BOX, (hi - lo) / 2
        T_form[:3, 3] = (hi + lo) / 2
    return RobotPart(
        label=f"{robot}/{shape.link}",
        frame=shape.frame,
        T_frame_part=shape.T_frame_shape,
        geometry=link_geometry(shape),
        radius=shape.radius,
        form=form,
        dims=dims,
        T_part_form=T_form,
        spheres=shape_spheres(shape),
    )


def held_part(
    robot: str, model: RobotModel, obj: str, shape, form_dims, spheres, T_gripper_object
) -> RobotPart:
    """The :class:`RobotPart` of ``obj`` held by ``robot``'s end effector: ``shape`` is its
    ``scene_geometry`` triple, ``form_dims`` its ``body_form``, ``spheres`` its covering
    spheres in its own frame, ``T_gripper_object`` its grasp."""
    frame, T_frame_ee = model.link_frame[model.ee_link]
    T = T_frame_ee @ T_gripper_object
    geom, radius, _ = shape
    form, dims = form_dims
    centres, radii = spheres
    return RobotPart(
        label=f"{robot}/holds {obj}",
        frame=int(frame),
        T_frame_part=T,
        geometry=geom,
        radius=float(radius),
        form=form,
        dims=dims,
        T_part_form=np.eye(4),
        spheres=(transformed(centres, T), radii),
    )


def posed_bodies(model: RobotModel, parts: tuple[RobotPart, ...], config) -> tuple[Body, ...]:
    """Static bodies of ``parts`` with the robot standing still at ``config``."""
    F = frames(model, config, compiled=False)  # once per parked robot: no numba
    bodies = []
    for p in parts:
        T = F[p.frame] @ p.T_frame_part
        T_form = T @ p.T_part_form
        bodies.append(
            Body(
                name=p.label,
                obj=placed(p.geometry, T),
                center=T_form[:3, 3],
                half=world_half_extents(p.dims, T_form),
                pose=T_form,
                form=p.form,
                dims=p.dims,
            )
        )
    return tuple(bodies)
