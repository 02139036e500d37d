"""No point of a robot travels farther than ``motion_bounds @ |dq|`` over a straight joint
motion ``dq``: revolute, prismatic and mimic joints, a tilted base, points on spheres."""

import numpy as np
import pytest
from _kin_robots import ROBOTS, kin_robot

from ltlmanip.collision._lipschitz import motion_bounds, origin_offsets
from ltlmanip.robot import frames_batch


def path_length(model, frame_of, local, q0, q1, steps: int = 400) -> np.ndarray:
    """Length of each point's world path while the joints go straight from q0 to q1."""
    t = np.linspace(0.0, 1.0, steps + 1)[:, None]
    F = frames_batch(model, q0 + t * (q1 - q0))
    Fk = F[:, frame_of]
    P = np.einsum("mkij,kj->mki", Fk[..., :3, :3], local) + Fk[..., :3, 3]
    return np.linalg.norm(np.diff(P, axis=0), axis=2).sum(axis=0)


@pytest.mark.parametrize("name", ROBOTS)
def test_no_point_moves_farther_than_the_bound(name, tmp_path):
    model = kin_robot(name, tmp_path)
    rng = np.random.default_rng(3)
    n_frames = len(model.parent)
    frame_of = np.repeat(np.arange(n_frames), 6)
    centres = rng.normal(0.0, 0.15, (len(frame_of), 3))
    radii = rng.uniform(0.0, 0.05, len(frame_of))
    L = motion_bounds(model, np.c_[centres, radii], frame_of)
    assert np.all(L > 0)
    lo, hi = model.lower, model.upper
    tight = 0.0
    for _ in range(40):
        q0 = rng.uniform(lo, hi)
        q1 = np.clip(q0 + rng.normal(0.0, 0.4, model.n_joints), lo, hi)
        direction = rng.normal(size=(len(frame_of), 3))
        on_sphere = (
            centres + radii[:, None] * direction / np.linalg.norm(direction, axis=1)[:, None]
        )
        moved = path_length(model, frame_of, on_sphere, q0, q1)
        bound = L @ np.abs(q1 - q0)
        assert moved.max() <= bound * (1 + 1e-9) + 1e-12
        tight = max(tight, moved.max() / bound)
    assert tight > 0.2  # the bound is not vacuous


def test_offsets_bound_the_distance_between_neighbouring_origins(tmp_path):
    model = kin_robot("panda_rail", tmp_path)
    rng = np.random.default_rng(4)
    F = frames_batch(model, rng.uniform(model.lower, model.upper, (500, model.n_joints)))
    parent = np.maximum(model.parent, 0)
    origins = F[..., :3, 3]
    gap = np.linalg.norm(origins - origins[:, parent], axis=2).max(axis=0)
    offsets = origin_offsets(model)
    assert np.all(gap <= offsets + 1e-12)
    assert offsets[0] == 0.0


@pytest.mark.parametrize("name", ["panda", "panda_rail", "mimicbot"])
def test_relative_to_an_ancestor_frame_only_the_joints_below_it_count(name, tmp_path):
    """A point's path in the coordinates of an ancestor frame is no longer than the bound
    ``below`` that frame, which leaves out every joint above it."""
    model = kin_robot(name, tmp_path)
    rng = np.random.default_rng(5)
    leaf = len(model.parent) - 1
    chain = [leaf]
    while chain[-1] > 0:
        chain.append(int(model.parent[chain[-1]]))
    for below in chain[1:-1]:
        local = rng.normal(0.0, 0.1, (5, 3))
        L = motion_bounds(model, np.c_[local, np.zeros(5)], np.full(5, leaf), below=below)
        above = {int(model.qindex[k]) for k in chain if k <= below and k > 0}
        below_joints = {int(model.qindex[k]) for k in chain if k > below}
        assert all(L[j] == 0 for j in above - below_joints)
        for _ in range(10):
            q0 = rng.uniform(model.lower, model.upper)
            q1 = np.clip(q0 + rng.normal(0.0, 0.4, model.n_joints), model.lower, model.upper)
            t = np.linspace(0.0, 1.0, 301)[:, None]
            F = frames_batch(model, q0 + t * (q1 - q0))
            rel = np.linalg.inv(F[:, below]) @ F[:, leaf]
            P = np.einsum("mij,kj->mki", rel[:, :3, :3], local) + rel[:, None, :3, 3]
            moved = np.linalg.norm(np.diff(P, axis=0), axis=2).sum(axis=0)
            assert moved.max() <= L @ np.abs(q1 - q0) * (1 + 1e-9) + 1e-12
