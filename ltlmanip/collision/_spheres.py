"""Spheres that cover a collision shape: the geometry of the conservative broad phase.

Every point of a primitive (box, cylinder, sphere: solid, as FCL treats them) and
every point of a mesh's triangles (FCL's BVH meshes are surfaces) lies inside at
least one of the shape's spheres, so a sphere that is clear of a body proves the
part of the shape it covers is clear of it. Nothing here is an approximation the
planner trusts on its own: a state the spheres cannot clear goes to FCL.
"""

from __future__ import annotations

import math

import numpy as np

MAX_SPHERES = 12
"""Most spheres fitted to one shape (a box or mesh); more cost time in every batch."""

MESH_STEP_FRACTION = 0.05
"""Triangles are subdivided until their edges are at most this fraction of the mesh extent."""

KMEANS_ROUNDS = 12
"""Lloyd iterations when grouping a mesh's surface points into spheres."""

SLACK = 1e-9
"""Added to every radius against rounding (metres)."""


def cylinder_spheres(radius: float, length: float) -> tuple[np.ndarray, np.ndarray]:
    """Spheres along the z axis covering a solid cylinder centred at the origin."""
    k = max(1, min(MAX_SPHERES, math.ceil(length / max(radius, 1e-12))))
    half_slab = length / (2 * k)
    z = -length / 2 + half_slab * (2 * np.arange(k) + 1)
    centres = np.stack([np.zeros(k), np.zeros(k), z], axis=1)
    return centres, np.full(k, math.hypot(radius, half_slab) + SLACK)


def box_spheres(size) -> tuple[np.ndarray, np.ndarray]:
    """Spheres covering a solid box of edge lengths ``size`` centred at the origin: one per
    cell of a grid of near-cubic cells (each sphere circumscribes its cell)."""
    size = np.asarray(size, dtype=float)
    cell = max(float(size.min()), 1e-12)
    n = np.maximum(1, np.ceil(size / cell - 1e-9)).astype(int)
    while int(np.prod(n)) > MAX_SPHERES:
        cell *= 1.25
        n = np.maximum(1, np.ceil(size / cell - 1e-9)).astype(int)
    step = size / n
    axes = [(-size[i] / 2 + step[i] * (np.arange(n[i]) + 0.5)) for i in range(3)]
    centres = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    r = float(np.linalg.norm(step)) / 2 + SLACK
    return centres, np.full(len(centres), r)


def surface_points(vertices: np.ndarray, faces: np.ndarray, step: float) -> np.ndarray:
    """Points on every triangle, such that every point of a triangle is within ``step``
    of one of them (a barycentric grid whose sub-triangles have edges of at most ``step``:
    no point of a triangle is farther from its vertices than its longest edge)."""
    V = np.asarray(vertices, dtype=float)
    tri = V[np.asarray(faces, dtype=int)]
    if len(tri) == 0:
        return V
    edges = np.linalg.norm(tri - np.roll(tri, 1, axis=1), axis=2).max(axis=1)
    splits = np.maximum(1, np.ceil(edges / step)).astype(int)
    out = [V]
    for n in np.unique(splits).tolist():
        if n == 1:
            continue
        i, j = np.meshgrid(np.arange(n + 1), np.arange(n + 1), indexing="ij")
        keep = i + j <= n
        w = np.stack([i[keep], j[keep], n - i[keep] - j[keep]], axis=1) / n
        sel = tri[splits == n]
        out.append(np.einsum("pk,tkd->tpd", w, sel).reshape(-1, 3))
    return np.concatenate(out)


def point_spheres(points: np.ndarray, pad: float, k: int) -> tuple[np.ndarray, np.ndarray]:
    """``k`` spheres (fewer if points are few) covering ``points`` padded by ``pad``:
    Lloyd's k-means from slices along the principal axis, radius = farthest member."""
    P = np.asarray(points, dtype=float)
    k = max(1, min(k, len(P)))
    mean = P.mean(axis=0)
    _, _, vt = np.linalg.svd(P - mean, full_matrices=False)
    order = np.argsort((P - mean) @ vt[0])
    label = np.empty(len(P), dtype=int)
    label[order] = np.arange(len(P)) * k // len(P)
    for _ in range(KMEANS_ROUNDS):
        C = np.stack([P[label == c].mean(axis=0) for c in range(k)])
        label = np.argmin(((P[:, None, :] - C[None]) ** 2).sum(axis=2), axis=1)
        used = np.unique(label)
        if len(used) < k:  # an empty cluster: drop it
            k = len(used)
            label = np.searchsorted(used, label)
    C = np.stack([P[label == c].mean(axis=0) for c in range(k)])
    r = np.array([np.linalg.norm(P[label == c] - C[c], axis=1).max() for c in range(k)])
    return C, r + pad + SLACK


def mesh_spheres(vertices: np.ndarray, faces: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Spheres covering every triangle of a mesh (in the mesh's own frame)."""
    V = np.asarray(vertices, dtype=float)
    ext = np.sort(V.max(axis=0) - V.min(axis=0))[::-1]
    scale = max(float(ext[0]), 1e-9)
    step = MESH_STEP_FRACTION * scale
    P = surface_points(V, faces, step)
    k = min(MAX_SPHERES, max(1, math.ceil(2 * ext[0] / max(float(ext[1]), scale / 10))))
    return point_spheres(P, step, k)


def fitted_spheres(kind: str, params, vertices=None, faces=None) -> tuple[np.ndarray, np.ndarray]:
    """Covering spheres of a shape in its own frame: centres (k, 3) and radii (k,).

    ``kind`` is box (params: edge lengths), cylinder (radius, length, along z),
    sphere (radius) or mesh (``vertices`` and ``faces``).
    """
    if kind == "sphere":
        return np.zeros((1, 3)), np.array([float(params[0]) + SLACK])
    if kind == "cylinder":
        return cylinder_spheres(float(params[0]), float(params[1]))
    if kind == "box":
        return box_spheres(params)
    if kind == "mesh":
        assert vertices is not None and faces is not None, "a mesh shape has its mesh"
        return mesh_spheres(vertices, faces)
    raise ValueError(f"no sphere fit for shape kind {kind!r}")


def transformed(centres: np.ndarray, T: np.ndarray) -> np.ndarray:
    """Sphere centres moved by the rigid transform ``T`` (4x4)."""
    return centres @ T[:3, :3].T + T[:3, 3]
