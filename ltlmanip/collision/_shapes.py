"""Plain shapes -> FCL geometry."""

from __future__ import annotations

import fcl
import numpy as np

from ltlmanip.collision._spheres import fitted_spheres, transformed
from ltlmanip.robot import LinkShape, read_mesh
from ltlmanip.scene import Box, Cylinder, Geometry, Mesh, Sphere


def _bvh(vertices: np.ndarray, faces: np.ndarray) -> fcl.BVHModel:
    model = fcl.BVHModel()
    model.beginModel(len(vertices), len(faces))
    model.addSubModel(
        np.ascontiguousarray(vertices, dtype=float), np.ascontiguousarray(faces, dtype=np.int32)
    )
    model.endModel()
    return model


def link_geometry(shape: LinkShape):
    """FCL geometry of a robot collision shape (in its own frame)."""
    if shape.kind == "box":
        return fcl.Box(*shape.params)
    if shape.kind == "cylinder":
        return fcl.Cylinder(*shape.params)
    if shape.kind == "sphere":
        return fcl.Sphere(*shape.params)
    assert shape.vertices is not None and shape.faces is not None, "a mesh shape has its mesh"
    return _bvh(shape.vertices, shape.faces)


def scene_geometry(geometry: Geometry):
    """FCL geometry of a scene obstacle or object, its bounding radius about its origin,
    and the half extents of a box around it in its own frame (shape (3,))."""
    if isinstance(geometry, Box):
        half = np.asarray(geometry.size, dtype=float) / 2
        return fcl.Box(*geometry.size), float(np.linalg.norm(half)), half
    if isinstance(geometry, Cylinder):
        r, h = geometry.radius, geometry.length / 2
        return (
            fcl.Cylinder(geometry.radius, geometry.length),
            float(np.hypot(r, h)),
            np.array([r, r, h]),
        )
    if isinstance(geometry, Sphere):
        return fcl.Sphere(geometry.radius), geometry.radius, np.full(3, geometry.radius)
    if isinstance(geometry, Mesh):
        verts, faces = read_mesh(geometry.path, geometry.scale)
        return _bvh(verts, faces), float(np.linalg.norm(verts, axis=1).max()), np.abs(verts).max(0)
    raise TypeError(f"unsupported geometry {geometry!r}")


BOX, CYLINDER, SPHERE = 0, 1, 2
"""Forms of a world body in the sphere broad phase (a mesh is bounded by a box)."""


def body_form(geometry: Geometry) -> tuple[int, np.ndarray]:
    """The form of a scene body in its own frame and its dimensions (shape (3,)):
    box half extents; cylinder (radius, radius, half length) along z; sphere (r, r, r);
    a mesh: the half extents of a box about its origin that contains it."""
    if isinstance(geometry, Box):
        return BOX, np.asarray(geometry.size, dtype=float) / 2
    if isinstance(geometry, Cylinder):
        r = geometry.radius
        return CYLINDER, np.array([r, r, geometry.length / 2])
    if isinstance(geometry, Sphere):
        return SPHERE, np.full(3, geometry.radius)
    if isinstance(geometry, Mesh):
        verts, _ = read_mesh(geometry.path, geometry.scale)
        return BOX, np.abs(verts).max(0)
    raise TypeError(f"unsupported geometry {geometry!r}")


def geometry_spheres(geometry: Geometry) -> tuple[np.ndarray, np.ndarray]:
    """Covering spheres (centres, radii) of a scene object's geometry, in its frame."""
    if isinstance(geometry, Box):
        return fitted_spheres("box", geometry.size)
    if isinstance(geometry, Cylinder):
        return fitted_spheres("cylinder", (geometry.radius, geometry.length))
    if isinstance(geometry, Sphere):
        return fitted_spheres("sphere", (geometry.radius,))
    if isinstance(geometry, Mesh):
        verts, faces = read_mesh(geometry.path, geometry.scale)
        return fitted_spheres("mesh", (), verts, faces)
    raise TypeError(f"unsupported geometry {geometry!r}")


def shape_spheres(shape: LinkShape) -> tuple[np.ndarray, np.ndarray]:
    """Covering spheres of a robot collision shape, in its moving frame."""
    C, r = fitted_spheres(shape.kind, shape.params, shape.vertices, shape.faces)
    return transformed(C, shape.T_frame_shape), r


def world_half_extents(half: np.ndarray, T: np.ndarray) -> np.ndarray:
    """Half extents of the world-axis-aligned box around a local box ``half`` posed at ``T``."""
    return np.abs(T[:3, :3]) @ half


def placed(geom, T: np.ndarray) -> fcl.CollisionObject:
    """A collision object at pose ``T`` (4x4)."""
    return fcl.CollisionObject(geom, fcl.Transform(T[:3, :3], T[:3, 3]))


def collide(a: fcl.CollisionObject, b: fcl.CollisionObject) -> bool:
    return fcl.collide(a, b, fcl.CollisionRequest(), fcl.CollisionResult()) > 0
