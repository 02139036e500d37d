"""Fitted spheres cover their shapes: every sampled point of the shape is inside one."""

import numpy as np
import pytest
import trimesh

from ltlmanip.collision._spheres import (
    box_spheres,
    cylinder_spheres,
    fitted_spheres,
    mesh_spheres,
    surface_points,
)


def covered(points, centres, radii) -> np.ndarray:
    d = np.linalg.norm(points[:, None] - centres[None], axis=2)
    return np.any(d <= radii[None], axis=1)


@pytest.mark.parametrize("size", [(0.14, 0.14, 0.09), (0.3, 0.05, 0.05), (1.0, 0.01, 0.2)])
def test_box_spheres_cover_the_solid_box(size):
    rng = np.random.default_rng(0)
    C, r = box_spheres(size)
    half = np.asarray(size) / 2
    inside = rng.uniform(-half, half, (20000, 3))
    corners = np.array(np.meshgrid(*[[-h, h] for h in half])).reshape(3, -1).T
    assert covered(np.vstack([inside, corners]), C, r).all()
    assert len(r) <= 12


@pytest.mark.parametrize(("radius", "length"), [(0.055, 0.24), (0.08, 0.14), (0.01, 0.5)])
def test_cylinder_spheres_cover_the_solid_cylinder(radius, length):
    rng = np.random.default_rng(1)
    C, r = cylinder_spheres(radius, length)
    a = rng.uniform(0, 2 * np.pi, 20000)
    rho = radius * np.sqrt(rng.uniform(0, 1, 20000))
    rho[:2000] = radius  # the rim
    z = rng.uniform(-length / 2, length / 2, 20000)
    z[:500], z[500:1000] = length / 2, -length / 2
    P = np.stack([rho * np.cos(a), rho * np.sin(a), z], axis=1)
    assert covered(P, C, r).all()
    # tighter than the one bounding sphere
    assert r.max() < np.hypot(radius, length / 2)


def test_mesh_spheres_cover_every_triangle():
    rng = np.random.default_rng(2)
    for mesh in (
        trimesh.creation.box((0.3, 0.05, 0.05)),
        trimesh.creation.cylinder(radius=0.05, height=0.3),
        trimesh.creation.icosphere(subdivisions=2, radius=0.07),
    ):
        C, r = mesh_spheres(mesh.vertices, mesh.faces)
        pts, _ = trimesh.sample.sample_surface(mesh, 20000, seed=3)
        assert covered(np.vstack([pts, mesh.vertices]), C, r).all()
        assert len(r) <= 12
    # a long thin triangle: its middle is far from its vertices
    V = np.array([[0, 0, 0], [1.0, 0, 0], [0.5, 0.01, 0]])
    C, r = mesh_spheres(V, np.array([[0, 1, 2]]))
    w = rng.dirichlet((1, 1, 1), 5000)
    assert covered(w @ V, C, r).all()


def test_surface_points_are_dense_on_each_triangle():
    V = np.array([[0, 0, 0], [0.1, 0, 0], [0, 0.1, 0.0]])
    P = surface_points(V, np.array([[0, 1, 2]]), 0.01)
    assert len(P) > 50
    w = np.random.default_rng(4).dirichlet((1, 1, 1), 2000)
    d = np.linalg.norm((w @ V)[:, None] - P[None], axis=2).min(axis=1)
    assert d.max() <= 0.01


def test_fitted_spheres_reject_unknown_kinds():
    with pytest.raises(ValueError, match="no sphere fit"):
        fitted_spheres("cone", ())
